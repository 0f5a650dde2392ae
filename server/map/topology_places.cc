#include "server/map/topology_places.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "server/common/ids.h"
#include "server/common/time_util.h"

namespace hyselam::map {
namespace {

// Cells of each new vertex, and how many of them lie on each old place.
struct Overlaps {
  std::vector<int64_t> cells;  // by new vertex index
  std::vector<std::map<std::string, int64_t>> on_place;
};

Overlaps Measure(const MapSnapshot& snapshot, const TopologyData& decoded, int vertices) {
  Overlaps overlaps;
  overlaps.cells.assign(vertices + 1, 0);
  overlaps.on_place.resize(vertices + 1);
  const TopologyData* old = snapshot.topology();
  const GridFrame& frame = decoded.frame;
  const bool same_frame =
      old != nullptr && old->frame.width == frame.width && old->frame.height == frame.height &&
      old->frame.resolution == frame.resolution && old->frame.origin_x == frame.origin_x &&
      old->frame.origin_y == frame.origin_y && old->frame.origin_yaw == frame.origin_yaw;
  for (int r = 0; r < frame.height; ++r) {
    for (int c = 0; c < frame.width; ++c) {
      const int k = decoded.labels[static_cast<size_t>(r) * frame.width + c];
      if (k <= 0 || k > vertices) continue;
      ++overlaps.cells[k];
      if (old == nullptr) continue;
      const int old_vertex = same_frame ? old->labels[static_cast<size_t>(r) * frame.width + c]
                                        : old->VertexAt(frame.CellCenter({c, r}));
      if (const v1::Place* place = snapshot.PlaceOfVertex(old_vertex)) {
        ++overlaps.on_place[k][place->id()];
      }
    }
  }
  return overlaps;
}

Vec2 Point(const v1::Point2& p) { return {p.x(), p.y()}; }

// The connection a Gr2To door makes between two places.
v1::Connection ConnectionFromDoor(const v1::TopologyDoor& door, const std::string& id,
                                  const std::string& place_a, const std::string& place_b) {
  v1::Connection connection;
  connection.set_id(id);
  connection.set_place_a(place_a);
  connection.set_place_b(place_b);
  connection.set_topology_door(door.index());
  v1::Doorway* doorway = connection.mutable_door();
  doorway->mutable_center()->set_x(door.center().x());
  doorway->mutable_center()->set_y(door.center().y());
  doorway->set_width(door.width());
  doorway->set_existence(door.existence());
  *doorway->mutable_jamb_a() = door.jamb_a();
  *doorway->mutable_jamb_b() = door.jamb_b();
  return connection;
}


}  // namespace

absl::StatusOr<TopologyReplacement> ReplaceTopology(
    const MapSnapshot& snapshot, const v1::Topology& topology, const TopologyData& decoded,
    storage::GridmapBlob gridmap, const std::function<std::string(absl::string_view)>& new_id) {
  TopologyReplacement out;
  const int vertices = topology.vertices_size();
  std::vector<const v1::TopologyVertex*> vertex(vertices + 1, nullptr);
  for (const v1::TopologyVertex& v : topology.vertices()) {
    if (v.index() < 1 || v.index() > vertices || vertex[v.index()] != nullptr) {
      return absl::InternalError("the topology's vertices are not numbered 1..K");
    }
    vertex[v.index()] = &v;
  }
  const Overlaps overlaps = Measure(snapshot, decoded, vertices);

  // Which old place each new vertex lies mostly on.
  std::vector<std::string> owner(vertices + 1);
  for (int k = 1; k <= vertices; ++k) {
    int64_t best = 0;
    for (const auto& [id, count] : overlaps.on_place[k]) {
      if (count > best) {
        best = count;
        owner[k] = id;
      }
    }
    if (2 * best <= overlaps.cells[k]) owner[k].clear();
  }
  // Groups of new vertices that become one place: all the vertices of a
  // named old place together; an unnamed old place's id goes to the vertex
  // overlapping it most; every other vertex alone with a fresh id.
  struct Group {
    std::string id;
    const v1::Place* old = nullptr;
    std::vector<int> vertices;
  };
  std::vector<Group> groups;
  std::map<std::string, size_t> group_of_place;
  std::map<std::string, std::pair<int64_t, int>> unnamed_best;  // id -> (overlap, k)
  for (int k = 1; k <= vertices; ++k) {
    if (owner[k].empty()) continue;
    const v1::Place* old = snapshot.FindPlace(owner[k]);
    if (!old->words().empty()) {
      auto [it, added] = group_of_place.emplace(old->id(), groups.size());
      if (added) groups.push_back({old->id(), old, {}});
      groups[it->second].vertices.push_back(k);
    } else {
      const int64_t count = overlaps.on_place[k].at(owner[k]);
      auto it = unnamed_best.find(old->id());
      if (it == unnamed_best.end() || count > it->second.first) {
        unnamed_best[old->id()] = {count, k};
      }
    }
  }
  std::vector<bool> placed(vertices + 1, false);
  for (const Group& group : groups) {
    for (int k : group.vertices) placed[k] = true;
  }
  for (const auto& [id, best] : unnamed_best) {
    groups.push_back({id, snapshot.FindPlace(id), {best.second}});
    placed[best.second] = true;
  }
  for (int k = 1; k <= vertices; ++k) {
    if (!placed[k]) groups.push_back({new_id(kPlaceIdPrefix), nullptr, {k}});
  }

  storage::MapChange& change = out.change;
  change.base_version = snapshot.version();
  change.delta.set_cause("upload");
  const auto now = NowTimestamp();
  std::vector<std::string> place_of_vertex(vertices + 1);
  std::set<std::string> kept;
  for (Group& group : groups) {
    std::sort(group.vertices.begin(), group.vertices.end());
    v1::Place place;
    place.set_id(group.id);
    if (group.old != nullptr) {
      *place.mutable_words() = group.old->words();
      place.set_category(group.old->category());
      place.set_signature_count(group.old->signature_count());
      *place.mutable_created() = group.old->created();
      if (!group.old->words().empty()) ++out.names_kept;
    } else {
      *place.mutable_created() = now;
    }
    *place.mutable_updated() = now;
    double area = 0, corridor_area = 0, cx = 0, cy = 0;
    std::vector<Vec2> outline;
    for (int k : group.vertices) {
      const v1::TopologyVertex& v = *vertex[k];
      place.add_vertices(k);
      area += v.area();
      if (v.kind() == v1::PLACE_KIND_CORRIDOR) corridor_area += v.area();
      cx += v.area() * v.center().x();
      cy += v.area() * v.center().y();
      for (const v1::Point2& p : v.polygon().points()) outline.push_back(Point(p));
      for (const v1::Wall& wall : v.walls()) *place.add_walls() = wall;
      place_of_vertex[k] = group.id;
    }
    place.set_kind(2 * corridor_area > area ? v1::PLACE_KIND_CORRIDOR : v1::PLACE_KIND_ROOM);
    place.set_area(area);
    if (area > 0) {
      place.mutable_center()->set_x(cx / area);
      place.mutable_center()->set_y(cy / area);
    }
    *place.mutable_polygon() =
        ToPolygon(group.vertices.size() == 1 ? outline : ConvexHull(outline));
    kept.insert(group.id);
    *change.delta.add_places_changed() = std::move(place);
  }

  // Old topology places not carried over.
  std::set<std::string> removed;
  for (const auto& [id, place] : snapshot.places()) {
    if (place.vertices().empty() || kept.count(id) > 0) continue;
    removed.insert(id);
    change.delta.add_places_removed(id);
    for (const v1::Word& word : place.words()) out.names_dropped.push_back(word.text());
  }
  for (const auto& [id, connection] : snapshot.connections()) {
    if (connection.topology_door() >= 0 || removed.count(connection.place_a()) > 0 ||
        removed.count(connection.place_b()) > 0) {
      change.delta.add_connections_removed(id);
    }
  }
  for (const v1::TopologyDoor& door : topology.doors()) {
    if (door.vertex_a() < 1 || door.vertex_a() > vertices || door.vertex_b() < 1 ||
        door.vertex_b() > vertices) {
      continue;
    }
    const std::string& a = place_of_vertex[door.vertex_a()];
    const std::string& b = place_of_vertex[door.vertex_b()];
    if (a == b) continue;  // a door inside one (merged) place
    *change.delta.add_connections_changed() =
        ConnectionFromDoor(door, new_id(kConnectionIdPrefix), a, b);
    ++out.connections;
  }
  for (const auto& [id, object] : snapshot.objects()) {
    v1::ObjectInstance copy = object;
    auto* relations = copy.mutable_relations();
    bool touched = false;
    for (int i = relations->size() - 1; i >= 0; --i) {
      if (removed.count(relations->Get(i).place_id()) > 0) {
        relations->DeleteSubrange(i, 1);
        touched = true;
      }
    }
    if (touched) *change.delta.add_objects_changed() = std::move(copy);
  }
  out.places = static_cast<int>(groups.size());
  change.topology = topology;
  change.gridmap = std::move(gridmap);
  return out;
}

absl::StatusOr<storage::MapChange> SplitPlace(
    const MapSnapshot& snapshot, const std::string& place_id,
    const std::function<std::string(absl::string_view)>& new_id) {
  const v1::Place* place = snapshot.FindPlace(place_id);
  if (place == nullptr) return absl::NotFoundError(absl::StrCat("unknown place ", place_id));
  const TopologyData* topology = snapshot.topology();
  if (topology == nullptr || place->vertices_size() < 2) {
    return absl::FailedPreconditionError(absl::StrCat(
        DisplayName(*place), " is one Gr2To vertex: there is nothing to split"));
  }
  std::map<int, const v1::TopologyVertex*> vertex;
  for (const v1::TopologyVertex& v : topology->topology.vertices()) vertex[v.index()] = &v;
  // The largest vertex keeps the place.
  int largest = -1;
  for (int k : place->vertices()) {
    auto it = vertex.find(k);
    if (it == vertex.end()) {
      return absl::FailedPreconditionError(
          absl::StrCat("vertex ", k, " of ", DisplayName(*place), " is not in the topology"));
    }
    if (largest < 0 || it->second->area() > vertex[largest]->area()) largest = k;
  }
  storage::MapChange change;
  change.base_version = snapshot.version();
  change.delta.set_cause("split");
  const auto now = NowTimestamp();
  std::map<int, std::string> piece_of;
  for (int k : place->vertices()) {
    const v1::TopologyVertex& v = *vertex[k];
    v1::Place piece;
    if (k == largest) {
      piece = *place;
      piece.clear_vertices();
      piece.clear_walls();
    } else {
      piece.set_id(new_id(kPlaceIdPrefix));
      piece.set_map_id(place->map_id());
      *piece.mutable_created() = now;
    }
    piece.add_vertices(k);
    piece.set_kind(v.kind() == v1::PLACE_KIND_CORRIDOR ? v1::PLACE_KIND_CORRIDOR
                                                       : v1::PLACE_KIND_ROOM);
    piece.set_area(v.area());
    piece.mutable_center()->set_x(v.center().x());
    piece.mutable_center()->set_y(v.center().y());
    *piece.mutable_polygon() = v.polygon();
    for (const v1::Wall& wall : v.walls()) *piece.add_walls() = wall;
    *piece.mutable_updated() = now;
    piece_of[k] = piece.id();
    *change.delta.add_places_changed() = std::move(piece);
  }
  // Connections to the place go to the piece their door is on.
  for (const v1::Connection* connection : snapshot.ConnectionsOf(place_id)) {
    const Vec2 door = ToVec2(connection->door().center());
    int k = topology->VertexNear(door, 0.5);
    if (piece_of.count(k) == 0) {
      // The door is off every piece's cells: the piece with the nearest centre.
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [piece, id] : piece_of) {
        const double d = Distance(ToVec2(vertex[piece]->center()), door);
        if (d < best) {
          best = d;
          k = piece;
        }
      }
    }
    v1::Connection copy = *connection;
    if (copy.place_a() == place_id) copy.set_place_a(piece_of[k]);
    if (copy.place_b() == place_id) copy.set_place_b(piece_of[k]);
    *change.delta.add_connections_changed() = std::move(copy);
  }
  for (const v1::TopologyDoor& door : topology->topology.doors()) {
    auto a = piece_of.find(door.vertex_a()), b = piece_of.find(door.vertex_b());
    if (a == piece_of.end() || b == piece_of.end() || a->second == b->second) continue;
    *change.delta.add_connections_changed() =
        ConnectionFromDoor(door, new_id(kConnectionIdPrefix), a->second, b->second);
  }
  return change;
}

}  // namespace hyselam::map
