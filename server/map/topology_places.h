// From a new topological map (Gr2To's vertices and doors) to the map's
// places and connections, keeping what people said about the old ones.
#ifndef HYSELAM_SERVER_MAP_TOPOLOGY_PLACES_H_
#define HYSELAM_SERVER_MAP_TOPOLOGY_PLACES_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/map/map_snapshot.h"
#include "storage/store.h"

namespace hyselam::map {

struct TopologyReplacement {
  storage::MapChange change;
  int places = 0;
  int connections = 0;
  // Places whose human words moved onto the new topology.
  int names_kept = 0;
  // Words of places that no longer overlap any new vertex.
  std::vector<std::string> names_dropped;
};

// Replaces the places made from the previous topology (those holding
// vertices) with places made from `topology`: one per new vertex, except
// that new vertices lying mostly (over half of their cells) on an old named
// place become that place again (its id, words and category kept, all its
// new vertices in one place), and an unnamed old place's id passes to the
// new vertex that overlaps it most. Hand-drawn and virtual places stay.
// Connections made from the old topology's doors are replaced by the new
// doors between different places; objects lose relations to places that
// are gone. The change also carries `topology` and `gridmap`.
// REQUIRES: `decoded` is `topology` decoded (DecodeTopology).
// `new_id` makes fresh ids for a prefix.
absl::StatusOr<TopologyReplacement> ReplaceTopology(
    const MapSnapshot& snapshot, const v1::Topology& topology, const TopologyData& decoded,
    storage::GridmapBlob gridmap, const std::function<std::string(absl::string_view)>& new_id);

// Splits a place that holds several Gr2To vertices (a merge made it one)
// into one place per vertex: the largest keeps the id, the words and the
// objects; the others are new and unnamed. Its connections go to the piece
// their door lies on, and the topology's doors between the pieces become
// connections again. FAILED_PRECONDITION when the place holds fewer than
// two vertices or the map has no topology.
absl::StatusOr<storage::MapChange> SplitPlace(
    const MapSnapshot& snapshot, const std::string& place_id,
    const std::function<std::string(absl::string_view)>& new_id);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_TOPOLOGY_PLACES_H_
