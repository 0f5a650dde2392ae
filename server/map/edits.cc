#include "server/map/edits.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "server/common/status_macros.h"
#include "server/common/text.h"
#include "server/common/time_util.h"
#include "server/map/words.h"

namespace hyselam::map {

storage::MapChange ChangeOn(const MapSnapshot& snapshot, const char* cause) {
  storage::MapChange change;
  change.base_version = snapshot.version();
  change.delta.set_cause(cause);
  return change;
}

namespace {

absl::StatusOr<v1::Place> CopyPlace(const MapSnapshot& snapshot,
                                    const std::string& place_id) {
  const v1::Place* place = snapshot.FindPlace(place_id);
  if (place == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown place ", place_id));
  }
  v1::Place copy = *place;
  *copy.mutable_updated() = NowTimestamp();
  return copy;
}

absl::StatusOr<v1::Connection> CopyConnection(const MapSnapshot& snapshot,
                                              const std::string& id) {
  const v1::Connection* connection = snapshot.FindConnection(id);
  if (connection == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown connection ", id));
  }
  return *connection;
}

// Straight walls along every polygon edge, all virtual (existence 0): a
// place drawn by hand says nothing about what bounds it.
void AddPolygonWalls(const std::vector<Vec2>& polygon, v1::Place* place) {
  const bool ccw = SignedArea(polygon) > 0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 a = polygon[i], b = polygon[(i + 1) % n];
    const double length = Distance(a, b);
    v1::Wall* wall = place->add_walls();
    wall->mutable_center()->set_x((a.x + b.x) / 2);
    wall->mutable_center()->set_y((a.y + b.y) / 2);
    // The inward normal: left of the edge for a counter-clockwise polygon.
    const double sign = ccw ? 1 : -1;
    wall->mutable_normal()->set_x(-sign * (b.y - a.y) / length);
    wall->mutable_normal()->set_y(sign * (b.x - a.x) / length);
    wall->set_length(length);
    wall->set_existence(0);
    *wall->mutable_start() = ToPoint2(a);
    *wall->mutable_end() = ToPoint2(b);
  }
}

}  // namespace

bool IsEmpty(const storage::MapChange& change) {
  const v1::MapDelta& d = change.delta;
  return d.places_changed().empty() && d.places_removed().empty() &&
         d.connections_changed().empty() && d.connections_removed().empty() &&
         d.objects_changed().empty() && d.objects_removed().empty() &&
         !change.gridmap && !change.topology && !change.told;
}

absl::StatusOr<v1::Place> MakePlace(const NewPlace& spec) {
  if (!spec.name.empty()) RETURN_IF_ERROR(ValidateName(spec.name, "the place name"));
  for (const std::string& alias : spec.aliases) {
    RETURN_IF_ERROR(ValidateName(alias, "an alias"));
  }
  RETURN_IF_ERROR(ValidatePolygon(spec.polygon));
  v1::Place place;
  place.set_id(spec.id);
  place.set_kind(spec.kind == v1::PLACE_KIND_UNSPECIFIED ? v1::PLACE_KIND_ROOM
                                                         : spec.kind);
  place.set_category(spec.category);
  if (!spec.name.empty()) AddWord(&place, EditWord(spec.name, v1::WORD_ROLE_NAME));
  for (const std::string& alias : spec.aliases) {
    AddWord(&place, EditWord(alias, v1::WORD_ROLE_ALIAS));
  }
  place.set_area(std::abs(SignedArea(spec.polygon)));
  const Vec2 centre = Centroid(spec.polygon);
  place.mutable_center()->set_x(centre.x);
  place.mutable_center()->set_y(centre.y);
  *place.mutable_polygon() = ToPolygon(spec.polygon);
  AddPolygonWalls(spec.polygon, &place);
  *place.mutable_created() = NowTimestamp();
  *place.mutable_updated() = place.created();
  return place;
}

absl::StatusOr<storage::MapChange> AddPlace(const MapSnapshot& snapshot,
                                            const NewPlace& spec) {
  if (spec.name.empty()) {
    return absl::InvalidArgumentError("the place name is empty");
  }
  ASSIGN_OR_RETURN(v1::Place place, MakePlace(spec));
  storage::MapChange change = ChangeOn(snapshot, "edit");
  *change.delta.add_places_changed() = std::move(place);
  return change;
}

absl::StatusOr<storage::MapChange> RenamePlace(const MapSnapshot& snapshot,
                                               const std::string& place_id,
                                               const std::string& name) {
  RETURN_IF_ERROR(ValidateName(name, "the new name"));
  ASSIGN_OR_RETURN(v1::Place place, CopyPlace(snapshot, place_id));
  SetName(&place, EditWord(name, v1::WORD_ROLE_NAME));
  storage::MapChange change = ChangeOn(snapshot, "edit");
  *change.delta.add_places_changed() = std::move(place);
  return change;
}

absl::StatusOr<storage::MapChange> AddName(const MapSnapshot& snapshot,
                                           const std::string& place_id,
                                           const v1::Word& word) {
  RETURN_IF_ERROR(ValidateName(word.text(), "the name"));
  ASSIGN_OR_RETURN(v1::Place place, CopyPlace(snapshot, place_id));
  storage::MapChange change = ChangeOn(snapshot, "edit");
  if (AddWord(&place, word)) *change.delta.add_places_changed() = std::move(place);
  return change;
}

absl::StatusOr<storage::MapChange> RemoveName(const MapSnapshot& snapshot,
                                              const std::string& place_id,
                                              const std::string& text) {
  ASSIGN_OR_RETURN(v1::Place place, CopyPlace(snapshot, place_id));
  if (!RemoveWord(&place, text)) {
    return absl::NotFoundError(
        absl::StrCat("place ", DisplayName(place), " has no name '", text, "'"));
  }
  storage::MapChange change = ChangeOn(snapshot, "edit");
  *change.delta.add_places_changed() = std::move(place);
  return change;
}

absl::StatusOr<storage::MapChange> ConfirmName(const MapSnapshot& snapshot,
                                               const std::string& place_id,
                                               const std::string& text) {
  ASSIGN_OR_RETURN(v1::Place place, CopyPlace(snapshot, place_id));
  bool changed = false;
  bool found = text.empty();
  for (v1::Word& word : *place.mutable_words()) {
    if (!text.empty() && !SameName(word.text(), text)) continue;
    found = true;
    if (word.confirmed()) continue;
    for (const v1::Place* other : snapshot.FindPlacesByName(word.text())) {
      const v1::Word* theirs = other->id() == place.id() ? nullptr
                                                         : FindWord(*other, word.text());
      if (theirs != nullptr && theirs->confirmed()) {
        return absl::FailedPreconditionError(absl::StrCat(
            "'", word.text(), "' is already the confirmed name of place ",
            other->id()));
      }
    }
    word.set_confirmed(true);
    word.set_confidence(1);
    changed = true;
  }
  if (!found) {
    return absl::NotFoundError(
        absl::StrCat("place ", DisplayName(place), " has no name '", text, "'"));
  }
  storage::MapChange change = ChangeOn(snapshot, "confirm");
  if (changed) *change.delta.add_places_changed() = std::move(place);
  return change;
}

absl::StatusOr<storage::MapChange> DeletePlace(const MapSnapshot& snapshot,
                                               const std::string& place_id) {
  if (snapshot.FindPlace(place_id) == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown place ", place_id));
  }
  storage::MapChange change = ChangeOn(snapshot, "edit");
  for (const v1::Connection* c : snapshot.ConnectionsOf(place_id)) {
    change.delta.add_connections_removed(c->id());
  }
  for (const auto& [id, object] : snapshot.objects()) {
    v1::ObjectInstance copy = object;
    auto* relations = copy.mutable_relations();
    bool touched = false;
    for (int i = relations->size() - 1; i >= 0; --i) {
      if (relations->Get(i).place_id() == place_id) {
        relations->DeleteSubrange(i, 1);
        touched = true;
      }
    }
    if (touched) *change.delta.add_objects_changed() = std::move(copy);
  }
  change.delta.add_places_removed(place_id);
  return change;
}

absl::StatusOr<storage::MapChange> Connect(const MapSnapshot& snapshot,
                                           const NewConnection& spec) {
  const v1::Place* a = snapshot.FindPlace(spec.place_a);
  const v1::Place* b = snapshot.FindPlace(spec.place_b);
  if (a == nullptr || b == nullptr) {
    return absl::NotFoundError(absl::StrCat(
        "unknown place ", a == nullptr ? spec.place_a : spec.place_b));
  }
  if (a->id() == b->id()) {
    return absl::InvalidArgumentError("cannot connect a place to itself");
  }
  if (!(std::isfinite(spec.width) && spec.width >= 0)) {
    return absl::InvalidArgumentError("the door width must be a finite number >= 0");
  }
  Vec2 door;
  if (spec.door.has_value()) {
    RETURN_IF_ERROR(ValidateFinite({spec.door->x, spec.door->y}, "the door position"));
    door = *spec.door;
  } else {
    door = 0.5 * (ToVec2(a->center()) + ToVec2(b->center()));
  }
  v1::Connection connection;
  connection.set_id(spec.id);
  connection.set_place_a(a->id());
  connection.set_place_b(b->id());
  connection.set_topology_door(-1);
  v1::Doorway* doorway = connection.mutable_door();
  doorway->mutable_center()->set_x(door.x);
  doorway->mutable_center()->set_y(door.y);
  doorway->set_width(spec.width);
  doorway->set_existence(spec.virtual_opening ? 0 : 1);
  storage::MapChange change = ChangeOn(snapshot, "edit");
  *change.delta.add_connections_changed() = std::move(connection);
  return change;
}

absl::StatusOr<storage::MapChange> Disconnect(const MapSnapshot& snapshot,
                                              const std::string& connection_id) {
  ASSIGN_OR_RETURN(v1::Connection connection, CopyConnection(snapshot, connection_id));
  storage::MapChange change = ChangeOn(snapshot, "edit");
  change.delta.add_connections_removed(connection.id());
  return change;
}

absl::StatusOr<storage::MapChange> SetDoorState(const MapSnapshot& snapshot,
                                                const std::string& connection_id,
                                                v1::DoorState state) {
  ASSIGN_OR_RETURN(v1::Connection connection, CopyConnection(snapshot, connection_id));
  connection.mutable_door()->set_last_state(state);
  *connection.mutable_door()->mutable_state_observed() = NowTimestamp();
  storage::MapChange change = ChangeOn(snapshot, "door");
  *change.delta.add_connections_changed() = std::move(connection);
  return change;
}

}  // namespace hyselam::map
