// Shortest routes between places along connections.
#ifndef HYSELAM_SERVER_MAP_ROUTING_H_
#define HYSELAM_SERVER_MAP_ROUTING_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/map/map_snapshot.h"

namespace hyselam::map {

struct RouteLeg {
  std::string place_id;
  // The connection taken to enter the place; empty for the first leg.
  std::string via_connection_id;
  // Metres from the start to this leg's door.
  double distance = 0;
};

struct Route {
  std::vector<RouteLeg> legs;
  // From the first place's centre through every door to the last place's
  // centre.
  double length = 0;
};

// The route of least metric length from `from` to `to` (place ids), where
// walking inside a place between two of its doors (or its centre) costs the
// straight distance. Doors last seen closed are left out unless
// `allow_closed`. NOT_FOUND when no route exists.
absl::StatusOr<Route> ShortestRoute(const MapSnapshot& snapshot,
                                    const std::string& from,
                                    const std::string& to, bool allow_closed);

// The point a connection is crossed at: its door's centre.
Vec2 DoorPoint(const v1::Connection& connection);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_ROUTING_H_
