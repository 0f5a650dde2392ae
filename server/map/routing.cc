#include "server/map/routing.h"

#include <limits>
#include <queue>
#include <unordered_map>

#include "absl/strings/str_cat.h"

namespace hyselam::map {

Vec2 DoorPoint(const v1::Connection& connection) {
  return ToVec2(connection.door().center());
}

absl::StatusOr<Route> ShortestRoute(const MapSnapshot& snapshot,
                                    const std::string& from,
                                    const std::string& to, bool allow_closed) {
  const v1::Place* start = snapshot.FindPlace(from);
  const v1::Place* goal = snapshot.FindPlace(to);
  if (start == nullptr || goal == nullptr) {
    return absl::NotFoundError("unknown place in route");
  }
  Route route;
  if (from == to) {
    route.legs.push_back({from, "", 0});
    return route;
  }
  // Dijkstra over states "standing at the door of connection c, inside place
  // p" (having just crossed c into p). The start state is the start centre.
  struct State {
    std::string place;
    std::string via;  // connection just crossed; empty at the start
  };
  auto key = [](const std::string& place, const std::string& via) {
    return absl::StrCat(place, "|", via);
  };
  std::unordered_map<std::string, double> best;
  std::unordered_map<std::string, std::string> parent;  // state key -> key
  std::unordered_map<std::string, State> states;
  using Item = std::pair<double, std::string>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  const std::string start_key = key(from, "");
  best[start_key] = 0;
  states[start_key] = {from, ""};
  queue.push({0, start_key});
  double best_total = std::numeric_limits<double>::infinity();
  std::string best_end;
  const Vec2 goal_centre = ToVec2(goal->center());
  while (!queue.empty()) {
    auto [cost, k] = queue.top();
    queue.pop();
    if (cost > best[k] || cost >= best_total) continue;
    const State state = states[k];
    const v1::Place* here = snapshot.FindPlace(state.place);
    const Vec2 position = state.via.empty()
                              ? ToVec2(here->center())
                              : DoorPoint(*snapshot.FindConnection(state.via));
    if (state.place == to) {
      const double total = cost + Distance(position, goal_centre);
      if (total < best_total) {
        best_total = total;
        best_end = k;
      }
      continue;
    }
    for (const v1::Connection* c : snapshot.ConnectionsOf(state.place)) {
      if (c->id() == state.via) continue;
      if (!allow_closed && c->door().last_state() == v1::DOOR_STATE_CLOSED) {
        continue;
      }
      const std::string& next =
          c->place_a() == state.place ? c->place_b() : c->place_a();
      if (snapshot.FindPlace(next) == nullptr) continue;
      const double next_cost = cost + Distance(position, DoorPoint(*c));
      const std::string next_key = key(next, c->id());
      auto it = best.find(next_key);
      if (it != best.end() && it->second <= next_cost) continue;
      best[next_key] = next_cost;
      parent[next_key] = k;
      states[next_key] = {next, c->id()};
      queue.push({next_cost, next_key});
    }
  }
  if (best_end.empty()) {
    return absl::NotFoundError(absl::StrCat(
        "no route from ", DisplayName(*start), " to ", DisplayName(*goal),
        allow_closed ? "" : " through open doors"));
  }
  std::vector<RouteLeg> reversed;
  for (std::string k = best_end;; k = parent[k]) {
    reversed.push_back({states[k].place, states[k].via, best[k]});
    if (k == start_key) break;
  }
  route.legs.assign(reversed.rbegin(), reversed.rend());
  route.length = best_total;
  return route;
}

}  // namespace hyselam::map
