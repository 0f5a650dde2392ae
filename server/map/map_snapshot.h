// An immutable, indexed copy of one map at one version: what every query
// reads. Writers build a new snapshot from the old one and a committed delta;
// readers holding the old one are never disturbed and never see half a
// change.
//
// Thread-safety: immutable after construction; share freely.
#ifndef HYSELAM_SERVER_MAP_MAP_SNAPSHOT_H_
#define HYSELAM_SERVER_MAP_MAP_SNAPSHOT_H_

#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "hyselam/v1/semantic_map.pb.h"
#include "server/common/geometry.h"
#include "server/common/grid_frame.h"

namespace hyselam::map {

// The stored Topology with its label image decoded.
struct TopologyData {
  v1::Topology topology;  // labels_png cleared: the raster below holds it
  GridFrame frame;
  // Row-major, row 0 at the top: 0 no place, k vertex k.
  std::vector<uint16_t> labels;

  // The vertex at a point of the map frame, 0 when none.
  int VertexAt(Vec2 p) const;
  // The vertex at p or, when p is on no vertex, the nearest one within
  // `radius` metres; 0 when none.
  int VertexNear(Vec2 p, double radius) const;
};

// Decodes a Topology's label image. INVALID_ARGUMENT when it is corrupt or
// does not match the topology's size.
absl::StatusOr<std::shared_ptr<const TopologyData>> DecodeTopology(
    v1::Topology topology);

Vec2 ToVec2(const v1::Point2& p);
Vec2 ToVec2(const v1::Point3& p);
v1::Point2 ToPoint2(Vec2 p);
std::vector<Vec2> ToVecs(const v1::Polygon& polygon);
v1::Polygon ToPolygon(const std::vector<Vec2>& points);

class MapSnapshot {
 public:
  MapSnapshot(v1::MapInfo info, std::vector<v1::Place> places,
              std::vector<v1::Connection> connections,
              std::vector<v1::ObjectInstance> objects,
              std::shared_ptr<const TopologyData> topology);

  // A new snapshot: this one with `delta` applied (delta.version becomes
  // the version). `topology` and `gridmap` replace the topology and the
  // gridmap's info when given.
  std::shared_ptr<const MapSnapshot> Apply(
      const v1::MapDelta& delta, std::shared_ptr<const TopologyData> topology,
      const v1::GridmapInfo* gridmap = nullptr) const;

  // The info with up-to-date version and counts.
  const v1::MapInfo& info() const { return info_; }
  const std::string& id() const { return info_.id(); }
  int64_t version() const { return info_.version(); }

  const std::map<std::string, v1::Place>& places() const { return places_; }
  const std::map<std::string, v1::Connection>& connections() const {
    return connections_;
  }
  const std::map<std::string, v1::ObjectInstance>& objects() const {
    return objects_;
  }
  // Null until a gridmap was segmented.
  const TopologyData* topology() const { return topology_.get(); }
  const std::shared_ptr<const TopologyData>& shared_topology() const {
    return topology_;
  }

  const v1::Place* FindPlace(absl::string_view id) const;
  const v1::Connection* FindConnection(absl::string_view id) const;
  const v1::ObjectInstance* FindObject(absl::string_view id) const;

  // Places with a name or alias equal to `name` under NameKeys, in id
  // order.
  std::vector<const v1::Place*> FindPlacesByName(absl::string_view name) const;

  // An id, or a name that matches exactly one place. NOT_FOUND when nothing
  // matches; INVALID_ARGUMENT listing the candidates when several do.
  absl::StatusOr<const v1::Place*> ResolvePlace(absl::string_view ref) const;

  // The place containing p: a virtual place first (they sit inside rooms),
  // then the place holding the topology vertex under p (or, for a point on
  // a wall or an obstacle, the nearest within 0.3 m: poses and clicks are
  // never that precise), then a hand-drawn polygon (the smallest when
  // several contain p). Null when none.
  const v1::Place* PlaceAt(Vec2 p) const;

  // The place holding topology vertex k, or null.
  const v1::Place* PlaceOfVertex(int k) const;

  // Connections touching a place, in id order.
  std::vector<const v1::Connection*> ConnectionsOf(absl::string_view place_id) const;

  // Places without any word.
  std::vector<const v1::Place*> Unnamed() const;

 private:
  void BuildIndexes();

  v1::MapInfo info_;
  std::map<std::string, v1::Place> places_;
  std::map<std::string, v1::Connection> connections_;
  std::map<std::string, v1::ObjectInstance> objects_;
  std::shared_ptr<const TopologyData> topology_;

  std::unordered_multimap<std::string, std::string> name_index_;
  std::vector<const v1::Place*> vertex_places_;  // index k
  std::vector<const v1::Place*> virtual_places_;
  std::vector<const v1::Place*> drawn_places_;
  std::unordered_multimap<std::string, std::string> place_connections_;
};

// Display name of a place: its confirmed name, else its first word, else
// its id.
std::string DisplayName(const v1::Place& place);

// A place as a sentence names it: "John's office", "room 204", "the
// kitchen"; an unnamed place by its kind and id ("the unnamed room
// pl_3f2a...").
std::string PlaceInWords(const v1::Place& place);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_MAP_SNAPSHOT_H_
