#include "server/conversation/statements.h"

#include <cmath>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "server/common/text.h"
#include "server/common/time_util.h"
#include "server/map/edits.h"
#include "server/map/words.h"

namespace hyselam::conversation {
namespace {

Vec2 PoseXY(const v1::Pose2D& pose) { return {pose.x(), pose.y()}; }

using map::ChangeOn;
using map::MapSnapshot;
using map::PlaceInWords;

constexpr double kPi = 3.14159265358979323846;
// Corners of the polygon drawn for a virtual place.
constexpr int kVirtualPlaceCorners = 16;
constexpr double kMaxVirtualRadius = 25;

std::string Capitalise(std::string text) {
  if (!text.empty() && text[0] >= 'a' && text[0] <= 'z') text[0] = static_cast<char>(text[0] - 'a' + 'A');
  return text;
}

v1::Effect MakeEffect(v1::Effect::Kind kind, std::string message) {
  v1::Effect effect;
  effect.set_kind(kind);
  effect.set_message(std::move(message));
  return effect;
}

StatementResult Conflict(std::string message) {
  StatementResult result;
  result.effect = MakeEffect(v1::Effect::KIND_CONFLICT, std::move(message));
  return result;
}

v1::Word HumanWord(const std::string& text, v1::WordRole role, const Speaker& speaker) {
  v1::Word word;
  word.set_text(text);
  word.set_role(role);
  word.set_source(v1::WORD_SOURCE_HUMAN);
  word.set_confirmed(true);
  word.set_confidence(1);
  word.set_speaker(speaker.who);
  *word.mutable_created() = NowTimestamp();
  return word;
}

// The place the speaking robot stands in, or a conflict saying why there
// is none.
const v1::Place* RobotPlace(const MapSnapshot& snapshot, const Speaker& speaker,
                            std::string* why) {
  if (!speaker.pose.has_value()) {
    *why = speaker.robot_id.empty()
               ? "no robot heard this, so I cannot tell which place \"here\" is: "
                 "say it through the robot that stands there"
               : "I have no pose on this map yet, so I cannot tell which place I am in";
    return nullptr;
  }
  const v1::Place* place = snapshot.PlaceAt(PoseXY(speaker.pose->pose()));
  if (place == nullptr) *why = "my pose is outside every place of this map";
  return place;
}

// Adds human words to `place` (a copy), taking unconfirmed guesses of the
// same words off other places; a word confirmed on another place is
// reported in `conflicts` and skipped.
void GiveWords(const MapSnapshot& snapshot, v1::Place* place,
               const std::vector<v1::Word>& words, std::map<std::string, v1::Place>* others,
               std::vector<std::string>* conflicts, std::vector<std::string>* demoted) {
  for (v1::Word word : words) {
    bool taken = false;
    for (const v1::Place* other : snapshot.FindPlacesByName(word.text())) {
      if (other->id() == place->id()) continue;
      const v1::Word* theirs = map::FindWord(*other, word.text());
      if (theirs == nullptr) continue;
      if (theirs->confirmed()) {
        conflicts->push_back(absl::StrCat("'", word.text(), "' is already the confirmed name of ",
                                          PlaceInWords(*other), " (", other->id(),
                                          "), so I did not give it to this place"));
        taken = true;
      } else {
        auto it = others->find(other->id());
        if (it == others->end()) it = others->emplace(other->id(), *other).first;
        map::RemoveWord(&it->second, word.text());
      }
    }
    if (taken) continue;
    const v1::Word* name = map::NameWord(*place);
    if (word.role() == v1::WORD_ROLE_NAME && name != nullptr && name->confirmed() &&
        !SameName(name->text(), word.text())) {
      demoted->push_back(name->text());
      word.set_role(v1::WORD_ROLE_ALIAS);
    }
    map::AddWord(place, word);
  }
}

void AddPlacesTo(storage::MapChange* change, v1::Place place,
                 std::map<std::string, v1::Place>& others) {
  *place.mutable_updated() = NowTimestamp();
  *change->delta.add_places_changed() = std::move(place);
  for (auto& [id, other] : others) {
    *other.mutable_updated() = NowTimestamp();
    *change->delta.add_places_changed() = std::move(other);
  }
}

}  // namespace

double BearingOf(v1::Direction direction, double yaw) {
  switch (direction) {
    case v1::DIRECTION_LEFT: return NormalizeAngle(yaw + kPi / 2);
    case v1::DIRECTION_RIGHT: return NormalizeAngle(yaw - kPi / 2);
    case v1::DIRECTION_BEHIND: return NormalizeAngle(yaw + kPi);
    default: return NormalizeAngle(yaw);
  }
}

StatementResult NameHere(const MapSnapshot& snapshot, const v1::Naming& naming,
                         const Speaker& speaker) {
  std::string why;
  const v1::Place* here = RobotPlace(snapshot, speaker, &why);
  if (here == nullptr) {
    return Conflict(absl::StrCat("I could not name this place ", naming.name(), ": ", why, "."));
  }
  return NamePlace(snapshot, *here, naming, speaker, "this place");
}

StatementResult NamePlace(const MapSnapshot& snapshot, const v1::Place& target,
                          const v1::Naming& naming, const Speaker& speaker,
                          const std::string& what) {
  const v1::Place* here = &target;
  v1::Place place = *here;
  const v1::Word* existing = map::FindWord(place, naming.name());
  const bool already = existing != nullptr && existing->confirmed();
  std::vector<v1::Word> words{HumanWord(naming.name(), v1::WORD_ROLE_NAME, speaker)};
  for (const std::string& alias : naming.aliases()) {
    words.push_back(HumanWord(alias, v1::WORD_ROLE_ALIAS, speaker));
  }
  std::map<std::string, v1::Place> others;
  std::vector<std::string> conflicts, demoted;
  GiveWords(snapshot, &place, words, &others, &conflicts, &demoted);
  if (place.category().empty() && !naming.kind().empty()) place.set_category(naming.kind());
  if (naming.kind() == "corridor" || naming.kind() == "hallway") {
    place.set_kind(v1::PLACE_KIND_CORRIDOR);
  }

  StatementResult result;
  result.change = ChangeOn(snapshot, "naming");
  std::string message;
  if (!conflicts.empty() && map::FindWord(place, naming.name()) == nullptr) {
    result.effect = MakeEffect(v1::Effect::KIND_CONFLICT, Capitalise(conflicts.front()) + ".");
    result.effect.add_place_ids(here->id());
    return result;
  }
  if (already && naming.aliases().empty()) {
    message = absl::StrCat("I know: ", what == "this place" ? "this" : what, " is ",
                           naming.name(), ".");
  } else if (!demoted.empty()) {
    message = absl::StrCat(Capitalise(what), " is already called ", demoted.front(), "; I keep ",
                           naming.name(), " as another name for it.");
  } else {
    message = absl::StrCat("Thank you: ", what, " is ", naming.name(), ".");
  }
  for (const std::string& conflict : conflicts) absl::StrAppend(&message, " But ", conflict, ".");
  for (const auto& [id, other] : others) result.effect.add_place_ids(id);
  result.effect.set_kind(v1::Effect::KIND_STORED);
  result.effect.set_message(message);
  result.effect.add_place_ids(here->id());
  AddPlacesTo(&result.change, std::move(place), others);
  return result;
}

StatementResult AddVirtualPlace(const MapSnapshot& snapshot,
                                const v1::VirtualPlaceStatement& statement,
                                const Speaker& speaker, const std::string& new_id) {
  if (!speaker.pose.has_value()) {
    return Conflict(
        "I cannot add a virtual place: I do not know where I am on this map (report my pose "
        "first).");
  }
  const double radius = statement.radius_m();
  if (!(radius > 0 && radius <= kMaxVirtualRadius)) {
    return Conflict(absl::StrFormat(
        "A virtual place needs a radius above 0 and up to %.0f m; you said %g m.",
        kMaxVirtualRadius, radius));
  }
  const Vec2 centre = PoseXY(speaker.pose->pose());
  map::NewPlace spec;
  spec.id = new_id;
  spec.kind = v1::PLACE_KIND_VIRTUAL;
  for (int i = 0; i < kVirtualPlaceCorners; ++i) {
    const double angle = 2 * kPi * i / kVirtualPlaceCorners;
    spec.polygon.push_back({centre.x + radius * std::cos(angle),
                            centre.y + radius * std::sin(angle)});
  }
  absl::StatusOr<v1::Place> made = map::MakePlace(spec);
  if (!made.ok()) return Conflict(std::string(made.status().message()));
  v1::Place place = *std::move(made);
  std::map<std::string, v1::Place> others;
  std::vector<std::string> conflicts, demoted;
  if (!statement.name().empty()) {
    GiveWords(snapshot, &place, {HumanWord(statement.name(), v1::WORD_ROLE_NAME, speaker)},
              &others, &conflicts, &demoted);
  }
  StatementResult result;
  result.change = ChangeOn(snapshot, "virtual place");
  std::string message = absl::StrFormat(
      "I added a virtual place%s of %g m radius around me, at (%.1f, %.1f).",
      statement.name().empty() ? "" : " called " + statement.name(), radius, centre.x,
      centre.y);
  for (const std::string& conflict : conflicts) absl::StrAppend(&message, " But ", conflict, ".");
  result.effect = MakeEffect(v1::Effect::KIND_STORED, message);
  result.effect.add_place_ids(new_id);
  AddPlacesTo(&result.change, std::move(place), others);
  return result;
}

StatementResult AddGlassWall(const MapSnapshot& snapshot, const std::string& place_id,
                             const gr2to::GlassWall& found) {
  const v1::Place* here = snapshot.FindPlace(place_id);
  if (here == nullptr) return Conflict("The place for the glass wall is gone.");
  v1::Place place = *here;
  v1::Wall* wall = place.add_walls();
  wall->mutable_center()->set_x(found.center.x);
  wall->mutable_center()->set_y(found.center.y);
  wall->mutable_normal()->set_x(found.normal.x);
  wall->mutable_normal()->set_y(found.normal.y);
  wall->set_length(found.length);
  // Half believed: a person said it is there, no sensor has seen it.
  wall->set_existence(0.5);
  *wall->mutable_start() = map::ToPoint2(found.start);
  *wall->mutable_end() = map::ToPoint2(found.end);
  StatementResult result;
  result.change = ChangeOn(snapshot, "glass wall");
  result.effect = MakeEffect(
      v1::Effect::KIND_STORED,
      absl::StrFormat("I added a glass wall %.1f m long to %s, from (%.1f, %.1f) to (%.1f, %.1f).",
                      found.length, PlaceInWords(*here), found.start.x, found.start.y,
                      found.end.x, found.end.y));
  result.effect.add_place_ids(place_id);
  std::map<std::string, v1::Place> none;
  AddPlacesTo(&result.change, std::move(place), none);
  return result;
}

std::optional<StatementResult> DescribeKnownPlaces(const MapSnapshot& snapshot,
                                                   const v1::HumanGraph& graph,
                                                   const Speaker& speaker) {
  if (graph.places().empty()) return std::nullopt;
  std::vector<const v1::Place*> targets;
  for (const v1::HumanPlace& said : graph.places()) {
    std::vector<const v1::Place*> found = snapshot.FindPlacesByName(said.name());
    if (found.size() != 1) return std::nullopt;
    targets.push_back(found.front());
  }
  StatementResult result;
  result.change = ChangeOn(snapshot, "description");
  std::map<std::string, v1::Place> edited;
  std::vector<std::string> notes, conflicts;
  for (int i = 0; i < graph.places_size(); ++i) {
    const v1::HumanPlace& said = graph.places(i);
    auto it = edited.find(targets[i]->id());
    if (it == edited.end()) it = edited.emplace(targets[i]->id(), *targets[i]).first;
    v1::Place& place = it->second;
    std::vector<v1::Word> words;
    for (const std::string& alias : said.aliases()) {
      if (map::FindWord(place, alias) == nullptr) {
        words.push_back(HumanWord(alias, v1::WORD_ROLE_ALIAS, speaker));
      }
    }
    std::map<std::string, v1::Place> others;
    std::vector<std::string> demoted;
    GiveWords(snapshot, &place, words, &others, &conflicts, &demoted);
    for (auto& [id, other] : others) edited.emplace(id, std::move(other));
    if (place.category().empty() && !said.kind().empty()) place.set_category(said.kind());
    if (!said.aliases().empty()) {
      notes.push_back(absl::StrCat(PlaceInWords(*targets[i]), " is also ",
                                   said.aliases(0)));
    }
    const double area = said.area_m2() > 0 ? said.area_m2() : said.width_m() * said.length_m();
    if (said.has_size() && area > 0 &&
        std::abs(area - place.area()) / std::max(area, place.area()) > 0.4) {
      conflicts.push_back(absl::StrFormat("you said %s is %.0f m2, but I measure %.0f m2",
                                          said.name(), area, place.area()));
    }
  }
  std::string message =
      notes.empty() ? "I know these places already." : "Noted: " + absl::StrJoin(notes, "; ") + ".";
  for (const std::string& conflict : conflicts) absl::StrAppend(&message, " But ", conflict, ".");
  result.effect = MakeEffect(v1::Effect::KIND_STORED, message);
  for (auto& [id, place] : edited) {
    result.effect.add_place_ids(id);
    const v1::Place* before = snapshot.FindPlace(id);
    if (before != nullptr && before->SerializeAsString() == place.SerializeAsString()) continue;
    *place.mutable_updated() = NowTimestamp();
    *result.change.delta.add_places_changed() = std::move(place);
  }
  return result;
}

int64_t LatestUnconfirmedMerge(const MapSnapshot& snapshot) {
  int64_t latest = 0;
  for (const auto& [id, place] : snapshot.places()) {
    for (const v1::Word& word : place.words()) {
      if (!word.confirmed() && word.source() == v1::WORD_SOURCE_MERGE) {
        latest = std::max(latest, word.merge_version());
      }
    }
  }
  return latest;
}

StatementResult ConfirmMerge(const MapSnapshot& snapshot, int64_t version) {
  StatementResult result;
  result.change = ChangeOn(snapshot, "confirm");
  std::vector<std::string> confirmed, skipped;
  for (const auto& [id, original] : snapshot.places()) {
    v1::Place place = original;
    bool changed = false;
    for (v1::Word& word : *place.mutable_words()) {
      if (word.confirmed() || word.source() != v1::WORD_SOURCE_MERGE ||
          word.merge_version() != version) {
        continue;
      }
      bool taken = false;
      for (const v1::Place* other : snapshot.FindPlacesByName(word.text())) {
        const v1::Word* theirs = other->id() == id ? nullptr : map::FindWord(*other, word.text());
        taken |= theirs != nullptr && theirs->confirmed();
      }
      if (taken) {
        skipped.push_back(word.text());
        continue;
      }
      word.set_confirmed(true);
      word.set_confidence(1);
      confirmed.push_back(word.text());
      changed = true;
    }
    if (!changed) continue;
    *place.mutable_updated() = NowTimestamp();
    result.effect.add_place_ids(id);
    *result.change.delta.add_places_changed() = std::move(place);
  }
  std::vector<std::string> quoted;
  for (const std::string& text : confirmed) quoted.push_back(text);
  std::string message =
      confirmed.empty() ? "There was nothing left to confirm."
                        : absl::StrCat("Thank you: I confirmed ", absl::StrJoin(quoted, ", "), ".");
  if (!skipped.empty()) {
    absl::StrAppend(&message, " ", absl::StrJoin(skipped, ", "),
                    " became confirmed on another place meanwhile; I left them unconfirmed.");
  }
  result.effect.set_kind(v1::Effect::KIND_STORED);
  result.effect.set_message(message);
  return result;
}

}  // namespace hyselam::conversation
