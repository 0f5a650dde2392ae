#include "server/merge/topo_merge.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <set>

#include "absl/strings/str_cat.h"

namespace hyselam::merge {
namespace {

using Clock = std::chrono::steady_clock;

double ExpectedAngle(v1::Direction direction) {
  switch (direction) {
    case v1::DIRECTION_LEFT: return M_PI / 2;
    case v1::DIRECTION_RIGHT: return -M_PI / 2;
    case v1::DIRECTION_BEHIND: return M_PI;
    default: return 0;
  }
}

// What the fitness needs of the problem, precomputed.
struct OrderPair {
  int first = 0;
  int second = 0;
  bool across = false;
};

struct Model {
  const MergeProblem* problem = nullptr;
  int n_mt = 0;
  int n_human = 0;
  std::vector<std::vector<std::pair<int, int>>> adjacency;  // mt -> (mt, edge)
  // Renormalised per-item weights: a matched place is worth `per_vertex`, a
  // perfect area `per_area`...
  double per_vertex = 0, per_area = 0, per_edge = 0, per_direction = 0, per_order = 0;
  // Each place with an order along the heading is also worth `per_rank`
  // times how close its matched place's rank among the doors on its side
  // comes to the order said ("the second door on your left").
  double per_rank = 0;
  int ranked = 0;
  // Relative area differences up to this count as agreement (see AreaScore).
  double area_tolerance = 0;
  FitnessTerms weights;
  bool use_directions = false;
  // (earlier, later) on one side, or two places said to face each other
  // across the corridor.
  std::vector<OrderPair> order_pairs;
  std::vector<std::vector<int>> pairs_of;        // human -> indexes of edges/order pairs
};

int PinOf(const MergeProblem& problem, int human) {
  if (human == problem.anchor_human || human >= static_cast<int>(problem.pinned.size())) return -1;
  return problem.pinned[human];
}

bool IsRanked(const Model& model, const HumanVertex& human) {
  return model.use_directions && human.order != 0 &&
         (human.direction == v1::DIRECTION_LEFT || human.direction == v1::DIRECTION_RIGHT);
}

// Orders along the heading: 1, 2, ... from the robot, -1 the last, -2 the
// one before it. Positions from the robot come before those from the far
// end.
bool ComesBefore(int a, int b) {
  if (a == 0 || b == 0) return false;
  if ((a > 0) != (b > 0)) return a > 0;
  return a < b;
}

Model MakeModel(const MergeProblem& problem, const config::MergeOptions& options) {
  Model model;
  model.problem = &problem;
  model.area_tolerance = options.area_tolerance();
  model.n_mt = static_cast<int>(problem.mt.size());
  model.n_human = static_cast<int>(problem.human.size());
  model.adjacency.resize(model.n_mt);
  for (size_t e = 0; e < problem.mt_edges.size(); ++e) {
    const MtEdge& edge = problem.mt_edges[e];
    if (edge.a == edge.b) continue;
    model.adjacency[edge.a].push_back({edge.b, static_cast<int>(e)});
    model.adjacency[edge.b].push_back({edge.a, static_cast<int>(e)});
  }
  model.use_directions = problem.has_pose;
  int with_area = 0, with_direction = 0;
  for (const HumanVertex& h : problem.human) {
    with_area += h.has_area;
    with_direction += model.use_directions && h.direction != v1::DIRECTION_UNSPECIFIED;
    model.ranked += IsRanked(model, h);
  }
  if (model.use_directions) {
    for (int i = 0; i < model.n_human; ++i) {
      for (int j = 0; j < model.n_human; ++j) {
        const HumanVertex &a = problem.human[i], &b = problem.human[j];
        if (i != j && a.direction != v1::DIRECTION_UNSPECIFIED && a.direction == b.direction &&
            ComesBefore(a.order, b.order)) {
          model.order_pairs.push_back({i, j, false});
        }
      }
    }
    for (const HumanEdge& e : problem.opposite) {
      if (e.a != e.b) model.order_pairs.push_back({e.a, e.b, true});
    }
  }
  FitnessTerms& w = model.weights;
  w.w_vertices = model.n_human > 0 ? options.gamma_v() : 0;
  w.w_area = with_area > 0 ? options.gamma_a() : 0;
  w.w_connections = !problem.human_edges.empty() ? options.gamma_e() : 0;
  w.w_directions = with_direction > 0 ? options.gamma_d() : 0;
  w.w_order = model.ranked > 0 || !model.order_pairs.empty() ? options.gamma_o() : 0;
  const double sum = w.w_vertices + w.w_area + w.w_connections + w.w_directions + w.w_order;
  if (sum > 0) {
    w.w_vertices /= sum;
    w.w_area /= sum;
    w.w_connections /= sum;
    w.w_directions /= sum;
    w.w_order /= sum;
  }
  model.per_vertex = model.n_human ? w.w_vertices / model.n_human : 0;
  model.per_area = with_area ? w.w_area / with_area : 0;
  model.per_edge = problem.human_edges.empty() ? 0 : w.w_connections / problem.human_edges.size();
  model.per_direction = with_direction ? w.w_directions / with_direction : 0;
  // The order term: half for pairs in the right order, half for ranks
  // (all for ranks when no side has two places, all for pairs when no
  // place has a rank: "behind you there are A and B").
  const double pair_share = model.order_pairs.empty() ? 0 : model.ranked == 0 ? 1 : 0.5;
  model.per_order =
      model.order_pairs.empty() ? 0 : w.w_order * pair_share / model.order_pairs.size();
  model.per_rank = model.ranked == 0 ? 0 : w.w_order * (1 - pair_share) / model.ranked;
  model.pairs_of.assign(model.n_human, {});
  const int edges = static_cast<int>(problem.human_edges.size());
  for (int e = 0; e < edges; ++e) {
    model.pairs_of[problem.human_edges[e].a].push_back(e);
    model.pairs_of[problem.human_edges[e].b].push_back(e);
  }
  for (size_t p = 0; p < model.order_pairs.size(); ++p) {
    model.pairs_of[model.order_pairs[p].first].push_back(edges + static_cast<int>(p));
    model.pairs_of[model.order_pairs[p].second].push_back(edges + static_cast<int>(p));
  }
  return model;
}

// A candidate set of Mt vertices with what it says about its place.
struct Candidate {
  std::vector<int> vertices;  // sorted
  double area = 0;
  Vec2 centroid;
  // Relative to the robot's place (filled per anchor set): the door to it,
  // the direction score and the position along the heading.
  bool touches_anchor = false;
  double direction = 0;
  double along = 0;
  double rank = 0;   // the rank score, in [0, 1]
  double unary = 0;  // weighted E + A + D + rank
};

// A door of the robot's place: where a neighbour opens onto it.
struct AnchorDoor {
  int vertex = 0;
  double along = 0;  // along the heading from the robot
  bool left = false;
};

// The doors of the robot's place set, for ranks along the heading.
std::vector<AnchorDoor> AnchorDoors(const Model& model, const std::vector<int>& anchor) {
  const MergeProblem& problem = *model.problem;
  const Vec2 heading{std::cos(problem.heading), std::sin(problem.heading)};
  std::vector<AnchorDoor> doors;
  std::set<int> seen;
  for (int a : anchor) {
    for (const auto& [v, e] : model.adjacency[a]) {
      if (std::binary_search(anchor.begin(), anchor.end(), v) || !seen.insert(v).second) continue;
      const Vec2 door = problem.mt_edges[e].door;
      const Vec2 inward = problem.mt[v].center - door;
      doors.push_back({v,
                       (door.x - problem.robot.x) * heading.x + (door.y - problem.robot.y) * heading.y,
                       Cross(heading, inward) > 0});
    }
  }
  return doors;
}

bool Adjacent(const Model& model, const std::vector<int>& a, const std::vector<int>& b,
              Vec2* door) {
  for (int u : a) {
    for (const auto& [v, e] : model.adjacency[u]) {
      if (std::binary_search(b.begin(), b.end(), v)) {
        if (door != nullptr) *door = model.problem->mt_edges[e].door;
        return true;
      }
    }
  }
  return false;
}

bool Intersects(const std::vector<int>& a, const std::vector<int>& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j]) return true;
    if (a[i] < b[j]) ++i;
    else ++j;
  }
  return false;
}

void Describe(const Model& model, Candidate* c) {
  c->area = 0;
  double x = 0, y = 0;
  for (int v : c->vertices) {
    const MtVertex& m = model.problem->mt[v];
    c->area += m.area;
    x += m.area * m.center.x;
    y += m.area * m.center.y;
  }
  if (c->area > 0) {
    c->centroid = {x / c->area, y / c->area};
  } else if (!c->vertices.empty()) {
    c->centroid = model.problem->mt[c->vertices.front()].center;
  }
}

// Direction and position along the heading of a candidate, seen from the
// robot's place: through the door between them when there is one (a room
// on the left of a long corridor is on the left however far ahead its door
// is), else from the robot to the candidate's centre.
void Relate(const Model& model, const std::vector<int>& anchor,
            const std::vector<AnchorDoor>& doors, const HumanVertex& human, Candidate* c) {
  const MergeProblem& problem = *model.problem;
  Vec2 door;
  c->touches_anchor = !anchor.empty() && Adjacent(model, c->vertices, anchor, &door);
  const Vec2 heading{std::cos(problem.heading), std::sin(problem.heading)};
  Vec2 from = problem.robot, to = c->centroid, mark = c->centroid;
  // A door behind the robot: the place is behind it too, whichever side of
  // the corridor it opens on, so its direction is seen from the robot.
  constexpr double kAhead = -0.5;
  if (c->touches_anchor) mark = door;
  c->along = (mark.x - problem.robot.x) * heading.x + (mark.y - problem.robot.y) * heading.y;
  if (c->touches_anchor && c->along >= kAhead) from = door;
  c->direction = 0;
  if (model.use_directions && human.direction != v1::DIRECTION_UNSPECIFIED) {
    const double angle = std::atan2(to.y - from.y, to.x - from.x) - problem.heading;
    const double difference = std::abs(NormalizeAngle(angle - ExpectedAngle(human.direction)));
    c->direction = 1 - difference / M_PI;  // eq. 5.4
    // Through a door of the robot's corridor ahead, "on your left" is a
    // side, not an angle: every room whose door opens on that side fits
    // as well (where its door sits in its wall says nothing), and the
    // order, when said, tells them apart.
    if (c->touches_anchor && c->along >= kAhead &&
        (human.direction == v1::DIRECTION_LEFT || human.direction == v1::DIRECTION_RIGHT)) {
      // Only for a place that lies beside the corridor: one straight ahead
      // through the door (the corridor's next piece) has no side.
      const Vec2 inward = c->centroid - door;
      const double lateral = Cross(heading, inward);
      const bool beside = std::abs(lateral) > 0.5 * std::hypot(inward.x, inward.y);
      if (beside && (lateral > 0) == (human.direction == v1::DIRECTION_LEFT)) c->direction = 1;
    }
  }
  // The rank among the doors ahead on the same side: 1 for the first.
  c->rank = 0;
  if (IsRanked(model, human) && c->touches_anchor) {
    const Vec2 inward = c->centroid - door;
    const bool left = Cross(heading, inward) > 0;
    // Doors are counted ahead of the robot: one behind it has no rank.
    if (left == (human.direction == v1::DIRECTION_LEFT) && c->along >= kAhead) {
      constexpr double kSameDoor = 0.3;
      // Counted from the robot for a positive order, from the far end for
      // a negative one ("the last door on your left").
      const bool from_end = human.order < 0;
      int rank = 1;
      for (const AnchorDoor& d : doors) {
        if (d.left != left || d.along < kAhead) continue;
        if (from_end ? d.along <= c->along + kSameDoor : d.along >= c->along - kSameDoor) continue;
        if (std::binary_search(c->vertices.begin(), c->vertices.end(), d.vertex)) continue;
        ++rank;
      }
      c->rank = std::pow(0.5, std::abs(rank - std::abs(human.order)));
    }
  }
}

// Eq. 5.3, 1 - |Ah - Am| / max(Ah, Am), with a dead zone: a size people
// give is "about" right and Gr2To's area misses furniture against walls,
// so differences up to `tolerance` of the larger area are full agreement
// and the rest is scaled to [0, 1].
double AreaScore(const Model& model, const HumanVertex& human, double area) {
  if (!human.has_area) return 0;
  const double largest = std::max(human.area, area);
  if (!(largest > 0)) return 0;
  const double difference = std::abs(human.area - area) / largest;
  const double tolerance = model.area_tolerance;
  return 1 - std::max(0.0, difference - tolerance) / (1 - tolerance);
}

// A place's own terms. Being matched and its rank are scaled by how much
// its words name a place, so a junk name loses its position to a likely
// one; its side and size are not, so a likely name does not take a room
// on the other side from it.
double Unary(const Model& model, const HumanVertex& human, const Candidate& c) {
  double score = model.per_vertex * human.prior;
  if (human.has_area) score += model.per_area * AreaScore(model, human, c.area);
  if (model.use_directions && human.direction != v1::DIRECTION_UNSPECIFIED) {
    score += model.per_direction * c.direction;
  }
  if (IsRanked(model, human)) score += model.per_rank * human.prior * c.rank;
  return score;
}

// Every connected set of at most `limit` Mt vertices within `allowed`, each
// once, grown vertex by vertex from single vertices (from `must` alone when
// it is given: every connected set holding it grows from it).
std::vector<std::vector<int>> ConnectedSets(const Model& model, int limit, int must,
                                            const std::vector<bool>& allowed, size_t cap) {
  std::set<std::vector<int>> seen;
  std::vector<std::vector<int>> queue;
  for (int v = 0; v < model.n_mt; ++v) {
    if ((must < 0 && allowed[v]) || v == must) {
      queue.push_back({v});
      seen.insert({v});
    }
  }
  for (size_t q = 0; q < queue.size() && seen.size() < cap; ++q) {
    const std::vector<int> set = queue[q];
    if (static_cast<int>(set.size()) >= limit) continue;
    for (int s : set) {
      for (const auto& [u, e] : model.adjacency[s]) {
        if (!allowed[u] || std::binary_search(set.begin(), set.end(), u)) continue;
        // One place is one kind: corridor pieces, or pieces of a room.
        if (model.problem->mt[u].corridor != model.problem->mt[set.front()].corridor) continue;
        std::vector<int> grown = set;
        grown.insert(std::upper_bound(grown.begin(), grown.end(), u), u);
        if (seen.insert(grown).second) queue.push_back(std::move(grown));
      }
    }
  }
  return queue;
}

bool Connected(const Model& model, const std::vector<int>& set) {
  if (set.size() <= 1) return true;
  std::vector<int> stack{set.front()};
  std::set<int> seen{set.front()};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (const auto& [u, e] : model.adjacency[v]) {
      if (std::binary_search(set.begin(), set.end(), u) && seen.insert(u).second) {
        stack.push_back(u);
      }
    }
  }
  return seen.size() == set.size();
}

// Whether two matched places lie in the order said. Behind the robot the
// first is the nearest, the one least far back along the heading.
bool InStatedOrder(const Model& model, int earlier, int later,
                   const std::vector<Candidate>& chosen) {
  if (model.problem->human[earlier].direction == v1::DIRECTION_BEHIND) {
    return chosen[earlier].along > chosen[later].along;
  }
  return chosen[earlier].along < chosen[later].along;
}

// How well two matched places keep what was said of them, in [0, 1]: in
// the order said, or facing each other (their doors at about the same
// place along the heading; rooms across from each other overlap, their
// doors need not line up, so the agreement fades over a room's width).
double PairAgreement(const Model& model, const OrderPair& pair,
                     const std::vector<Candidate>& chosen) {
  if (!pair.across) return InStatedOrder(model, pair.first, pair.second, chosen) ? 1 : 0;
  constexpr double kFadeM = 6.0;
  const double apart = std::abs(chosen[pair.first].along - chosen[pair.second].along);
  return std::max(0.0, 1 - apart / kFadeM);
}

// A pair is worth as much as the less likely of its two names.
// The two human places of a pair: an edge, then an order pair.
std::pair<int, int> PairEnds(const Model& model, int pair) {
  const int edges = static_cast<int>(model.problem->human_edges.size());
  if (pair < edges) return {model.problem->human_edges[pair].a, model.problem->human_edges[pair].b};
  return {model.order_pairs[pair - edges].first, model.order_pairs[pair - edges].second};
}

double PairPrior(const Model& model, int pair) {
  const auto [a, b] = PairEnds(model, pair);
  return std::min(model.problem->human[a].prior, model.problem->human[b].prior);
}

// The pairwise terms between two matched sets.
double PairScore(const Model& model, int pair, const std::vector<Candidate>& chosen) {
  const MergeProblem& problem = *model.problem;
  const int edges = static_cast<int>(problem.human_edges.size());
  if (pair < edges) {
    const HumanEdge& e = problem.human_edges[pair];
    if (chosen[e.a].vertices.empty() || chosen[e.b].vertices.empty()) return 0;
    return Adjacent(model, chosen[e.a].vertices, chosen[e.b].vertices, nullptr)
               ? model.per_edge * PairPrior(model, pair)
               : 0;
  }
  const OrderPair& order = model.order_pairs[pair - edges];
  if (chosen[order.first].vertices.empty() || chosen[order.second].vertices.empty()) return 0;
  return model.per_order * PairPrior(model, pair) * PairAgreement(model, order, chosen);
}

int OtherEnd(const Model& model, int pair, int human) {
  const auto [a, b] = PairEnds(model, pair);
  return a == human ? b : a;
}

double PairWeight(const Model& model, int pair) {
  return PairPrior(model, pair) *
         (pair < static_cast<int>(model.problem->human_edges.size()) ? model.per_edge
                                                                     : model.per_order);
}

// Branch and bound over the human places, for one set of the robot's place.
class Search {
 public:
  Search(const Model& model, const std::vector<std::vector<Candidate>>& candidates,
         std::vector<int> order, int64_t max_nodes, Clock::time_point deadline,
         bool first_leaf_only = false)
      : model_(model),
        first_leaf_only_(first_leaf_only),
        candidates_(candidates),
        order_(std::move(order)),
        max_nodes_(max_nodes),
        deadline_(deadline) {
    chosen_.assign(model.n_human, Candidate());
    assigned_.assign(model.n_human, false);
    used_.assign(model.n_mt, false);
    best_unary_.assign(model.n_human, 0);
    for (int i = 0; i < model.n_human; ++i) {
      for (const Candidate& c : candidates_[i]) best_unary_[i] = std::max(best_unary_[i], c.unary);
    }
    // What the pairs with an end among the places from `level` on can still
    // add (a pair counts at the later of its ends; places fixed before the
    // search, the robot's, come first).
    std::vector<int> position(model.n_human, -1);
    for (size_t k = 0; k < order_.size(); ++k) position[order_[k]] = static_cast<int>(k);
    std::vector<double> at(order_.size() + 1, 0);
    const int pairs = static_cast<int>(model.problem->human_edges.size() + model.order_pairs.size());
    for (int pair = 0; pair < pairs; ++pair) {
      const auto [a, b] = PairEnds(model, pair);
      const int later = std::max(position[a], position[b]);
      if (later >= 0) at[later] += PairWeight(model, pair);
    }
    suffix_pairs_.assign(order_.size() + 1, 0);
    for (int k = static_cast<int>(order_.size()) - 1; k >= 0; --k) {
      suffix_pairs_[k] = suffix_pairs_[k + 1] + at[k];
    }
  }

  // Fixes a place before the search (the robot's place).
  void Fix(int human, const Candidate& c) {
    chosen_[human] = c;
    assigned_[human] = true;
    for (int v : c.vertices) used_[v] = true;
    score_ += c.unary;
  }

  // Runs the search; returns false when it ran out of budget.
  bool Run(double* best, std::vector<Candidate>* best_chosen) {
    best_ = best;
    best_chosen_ = best_chosen;
    Step(0);
    return !stopped_;
  }

  int64_t nodes() const { return nodes_; }

 private:
  // The most that the open places can still add: each its best candidate
  // among those still free (candidates are sorted best first), and every
  // pair they are part of.
  double Bound(size_t level) const {
    double bound = suffix_pairs_[level];
    for (size_t k = level; k < order_.size(); ++k) {
      for (const Candidate& c : candidates_[order_[k]]) {
        bool free = true;
        for (int v : c.vertices) free &= !used_[v];
        if (free) {
          bound += std::max(0.0, c.unary);
          break;
        }
      }
    }
    return bound;
  }

  void Step(size_t level) {
    if (stopped_) return;
    if (++nodes_ % 4096 == 0 && (nodes_ > max_nodes_ || Clock::now() > deadline_)) {
      stopped_ = true;
      return;
    }
    if (level == order_.size()) {
      if (score_ > *best_ + 1e-12) {
        *best_ = score_;
        *best_chosen_ = chosen_;
      }
      if (first_leaf_only_) stopped_ = true;
      return;
    }
    if (score_ + Bound(level) <= *best_ + 1e-12) return;
    const int i = order_[level];
    assigned_[i] = true;
    auto try_candidate = [&](const Candidate& c) {
      double delta = c.unary;
      chosen_[i] = c;
      for (int pair : model_.pairs_of[i]) {
        if (assigned_[OtherEnd(model_, pair, i)]) delta += PairScore(model_, pair, chosen_);
      }
      for (int v : c.vertices) used_[v] = true;
      score_ += delta;
      Step(level + 1);
      score_ -= delta;
      for (int v : c.vertices) used_[v] = false;
    };
    for (const Candidate& c : candidates_[i]) {
      bool free = true;
      for (int v : c.vertices) free &= !used_[v];
      if (!free) continue;
      try_candidate(c);
      if (stopped_) break;
    }
    // The dummy (unmatched), unless the place is pinned to a vertex.
    if (!stopped_ && PinOf(*model_.problem, i) < 0) try_candidate(Candidate());
    chosen_[i] = Candidate();
    assigned_[i] = false;
  }

  const Model& model_;
  // Only the first descent (best candidates first): a quick incumbent.
  const bool first_leaf_only_;
  const std::vector<std::vector<Candidate>>& candidates_;
  const std::vector<int> order_;
  const int64_t max_nodes_;
  const Clock::time_point deadline_;
  std::vector<Candidate> chosen_;
  std::vector<bool> assigned_;
  std::vector<bool> used_;
  std::vector<double> best_unary_;
  std::vector<double> suffix_pairs_;
  double score_ = 0;
  double* best_ = nullptr;
  std::vector<Candidate>* best_chosen_ = nullptr;
  int64_t nodes_ = 0;
  bool stopped_ = false;
};

absl::Status Check(const MergeProblem& problem) {
  const int n = static_cast<int>(problem.mt.size());
  const int m = static_cast<int>(problem.human.size());
  for (const MtEdge& e : problem.mt_edges) {
    if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n) {
      return absl::InvalidArgumentError("an Mt edge refers to a missing vertex");
    }
  }
  for (const HumanEdge& e : problem.human_edges) {
    if (e.a < 0 || e.b < 0 || e.a >= m || e.b >= m || e.a == e.b) {
      return absl::InvalidArgumentError("a human edge refers to a missing place");
    }
  }
  if ((problem.anchor_human >= 0) != (problem.anchor_mt >= 0) || problem.anchor_human >= m ||
      problem.anchor_mt >= n) {
    return absl::InvalidArgumentError("the a-priori pair is incomplete");
  }
  for (const HumanVertex& human : problem.human) {
    if (!(human.prior > 0 && human.prior <= 1)) {
      return absl::InvalidArgumentError("a human place's prior must be in (0, 1]");
    }
  }
  if (!problem.pinned.empty() && static_cast<int>(problem.pinned.size()) != m) {
    return absl::InvalidArgumentError("pins must be given for every human place or none");
  }
  std::set<int> pins;
  for (int i = 0; i < static_cast<int>(problem.pinned.size()); ++i) {
    const int v = PinOf(problem, i);
    if (v >= n) return absl::InvalidArgumentError("a pin refers to a missing vertex");
    if (v >= 0 && (!pins.insert(v).second || v == problem.anchor_mt)) {
      return absl::InvalidArgumentError("two places are pinned to one vertex");
    }
  }
  return absl::OkStatus();
}

}  // namespace

config::MergeOptions WithDefaults(config::MergeOptions o) {
  if (o.gamma_v() == 0 && o.gamma_a() == 0 && o.gamma_e() == 0 && o.gamma_d() == 0 &&
      o.gamma_o() == 0) {
    o.set_gamma_v(0.3);
    o.set_gamma_a(0.05);
    o.set_gamma_e(0.15);
    o.set_gamma_d(0.25);
    o.set_gamma_o(0.15);
  }
  const double sum = o.gamma_v() + o.gamma_a() + o.gamma_e() + o.gamma_d() + o.gamma_o();
  if (sum > 0) {
    o.set_gamma_v(o.gamma_v() / sum);
    o.set_gamma_a(o.gamma_a() / sum);
    o.set_gamma_e(o.gamma_e() / sum);
    o.set_gamma_d(o.gamma_d() / sum);
    o.set_gamma_o(o.gamma_o() / sum);
  }
  if (o.max_nodes() == 0) o.set_max_nodes(2'000'000);
  if (o.max_millis() == 0) o.set_max_millis(200);
  if (!o.has_area_tolerance()) o.set_area_tolerance(0.2);
  if (!o.has_ambiguity_margin()) o.set_ambiguity_margin(0.004);
  if (!o.has_min_name_likelihood()) o.set_min_name_likelihood(0.7);
  return o;
}

bool IsValidMatching(const MergeProblem& problem, const std::vector<std::vector<int>>& sets) {
  if (sets.size() != problem.human.size()) return false;
  config::MergeOptions options = WithDefaults(config::MergeOptions());
  const Model model = MakeModel(problem, options);
  std::vector<bool> used(problem.mt.size(), false);
  for (size_t i = 0; i < sets.size(); ++i) {
    const std::vector<int>& set = sets[i];
    const int limit = static_cast<int>(i) == problem.anchor_human ? problem.max_vertices_for_anchor
                                                                  : problem.max_vertices_per_place;
    if (static_cast<int>(set.size()) > limit) return false;
    for (int v : set) {
      if (v < 0 || v >= static_cast<int>(problem.mt.size()) || used[v]) return false;
      used[v] = true;
    }
    if (!std::is_sorted(set.begin(), set.end()) || !Connected(model, set)) return false;
    for (int v : set) {
      if (problem.mt[v].corridor != problem.mt[set.front()].corridor) return false;
    }
  }
  for (size_t i = 0; i < sets.size(); ++i) {
    const int pin = PinOf(problem, static_cast<int>(i));
    if (pin >= 0 && !std::binary_search(sets[i].begin(), sets[i].end(), pin)) return false;
  }
  if (problem.anchor_human >= 0) {
    const std::vector<int>& anchor = sets[problem.anchor_human];
    if (!std::binary_search(anchor.begin(), anchor.end(), problem.anchor_mt)) return false;
    for (int v : anchor) {
      if (problem.mt[v].corridor != problem.mt[problem.anchor_mt].corridor) return false;
    }
  }
  return true;
}

FitnessTerms Fitness(const MergeProblem& problem, const std::vector<std::vector<int>>& sets,
                     const config::MergeOptions& options) {
  const Model model = MakeModel(problem, options);
  FitnessTerms terms = model.weights;
  std::vector<Candidate> chosen(problem.human.size());
  const std::vector<int> empty;
  const std::vector<int>& anchor = problem.anchor_human >= 0 ? sets[problem.anchor_human] : empty;
  const std::vector<AnchorDoor> doors = AnchorDoors(model, anchor);
  int with_area = 0, with_direction = 0;
  double matched = 0, area = 0, direction = 0, rank = 0;
  for (size_t i = 0; i < sets.size(); ++i) {
    const HumanVertex& human = problem.human[i];
    with_area += human.has_area;
    const bool directional = model.use_directions && human.direction != v1::DIRECTION_UNSPECIFIED;
    with_direction += directional;
    if (sets[i].empty()) continue;
    chosen[i].vertices = sets[i];
    Describe(model, &chosen[i]);
    Relate(model, static_cast<int>(i) == problem.anchor_human ? empty : anchor, doors, human,
           &chosen[i]);
    matched += human.prior;
    area += AreaScore(model, human, chosen[i].area);
    if (directional) direction += chosen[i].direction;
    if (IsRanked(model, human)) rank += human.prior * chosen[i].rank;
  }
  double connections = 0;
  for (const HumanEdge& e : problem.human_edges) {
    if (!chosen[e.a].vertices.empty() && !chosen[e.b].vertices.empty() &&
        Adjacent(model, chosen[e.a].vertices, chosen[e.b].vertices, nullptr)) {
      connections += std::min(problem.human[e.a].prior, problem.human[e.b].prior);
    }
  }
  double ordered = 0;
  for (const OrderPair& pair : model.order_pairs) {
    if (chosen[pair.first].vertices.empty() || chosen[pair.second].vertices.empty()) continue;
    ordered += std::min(problem.human[pair.first].prior, problem.human[pair.second].prior) *
               PairAgreement(model, pair, chosen);
  }
  terms.vertices = problem.human.empty() ? 0 : matched / problem.human.size();
  terms.area = with_area ? area / with_area : 0;
  terms.connections = problem.human_edges.empty() ? 0 : connections / problem.human_edges.size();
  terms.directions = with_direction ? direction / with_direction : 0;
  const double pairs_in_order =
      model.order_pairs.empty() ? 0 : ordered / model.order_pairs.size();
  const double ranks = model.ranked == 0 ? 0 : rank / model.ranked;
  terms.order = model.order_pairs.empty() ? ranks : 0.5 * pairs_in_order + 0.5 * ranks;
  terms.total = terms.w_vertices * terms.vertices + terms.w_area * terms.area +
                terms.w_connections * terms.connections + terms.w_directions * terms.directions +
                terms.w_order * terms.order;
  return terms;
}

absl::StatusOr<MergeSolution> SolveMerge(const MergeProblem& problem,
                                         const config::MergeOptions& options) {
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::milliseconds(options.max_millis());
  absl::Status valid = Check(problem);
  if (!valid.ok()) return valid;
  const Model model = MakeModel(problem, options);
  MergeSolution solution;
  solution.sets.assign(model.n_human, {});
  solution.confidence.assign(model.n_human, 0);
  if (model.n_human == 0 || model.n_mt == 0) {
    solution.proven_optimal = true;
    solution.terms = Fitness(problem, solution.sets, options);
    solution.fitness = solution.terms.total;
    return solution;
  }

  // Vertices a place described from the robot can be: near the robot's.
  std::vector<bool> everywhere(model.n_mt, true), near(model.n_mt, true);
  if (problem.anchor_mt >= 0) {
    std::vector<int> hops(model.n_mt, -1);
    std::vector<int> queue{problem.anchor_mt};
    hops[problem.anchor_mt] = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      for (const auto& [u, e] : model.adjacency[queue[q]]) {
        if (hops[u] < 0) {
          hops[u] = hops[queue[q]] + 1;
          queue.push_back(u);
        }
      }
    }
    const int reach = problem.max_vertices_for_anchor + problem.max_vertices_per_place;
    for (int v = 0; v < model.n_mt; ++v) near[v] = hops[v] >= 0 && hops[v] <= reach;
  }
  constexpr size_t kCap = 20000;
  const std::vector<std::vector<int>> ordinary =
      ConnectedSets(model, problem.max_vertices_per_place, -1, everywhere, kCap);
  const std::vector<std::vector<int>> nearby =
      problem.anchor_mt >= 0
          ? ConnectedSets(model, problem.max_vertices_per_place, -1, near, kCap)
          : ordinary;
  std::vector<std::vector<int>> anchor_sets{{}};
  if (problem.anchor_mt >= 0) {
    // The robot's place grows only through vertices of its own kind: a
    // corridor Gr2To cut in pieces, or a room it cut in pieces.
    std::vector<bool> same_kind(model.n_mt);
    for (int v = 0; v < model.n_mt; ++v) {
      same_kind[v] = problem.mt[v].corridor == problem.mt[problem.anchor_mt].corridor;
    }
    anchor_sets = ConnectedSets(model, problem.max_vertices_for_anchor, problem.anchor_mt,
                                same_kind, kCap);
  }

  // Human places in the order the search fixes them: the most informative
  // first, so that the bound bites early.
  std::vector<int> order;
  for (int i = 0; i < model.n_human; ++i) {
    if (i != problem.anchor_human) order.push_back(i);
  }
  // Places with a size go first: their area term rarely matches exactly,
  // and once their loss is in the score the bound for the rest is tight, so
  // ties among the rest (a room and the room with its far piece) are pruned.
  auto weight_of = [&](int i) {
    const HumanVertex& h = problem.human[i];
    return 1000 * h.has_area + model.pairs_of[i].size() +
           2 * (h.direction != v1::DIRECTION_UNSPECIFIED);
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return weight_of(a) > weight_of(b); });

  double best = -1;
  std::vector<Candidate> best_chosen;
  bool complete = true;
  // The robot's place sets, the anchor vertex alone first.
  std::stable_sort(anchor_sets.begin(), anchor_sets.end(),
                   [](const auto& a, const auto& b) { return a.size() < b.size(); });
  struct AnchorChoice {
    Candidate anchor;
    std::vector<std::vector<Candidate>> candidates;
    std::vector<int> order;
    double greedy = -1;
  };
  std::vector<AnchorChoice> choices;
  // Per human place, the vertices pinned to the others (sorted).
  std::vector<std::vector<int>> other_pins(model.n_human);
  for (int i = 0; i < model.n_human; ++i) {
    for (int j = 0; j < model.n_human; ++j) {
      if (j != i && PinOf(problem, j) >= 0) other_pins[i].push_back(PinOf(problem, j));
    }
    std::sort(other_pins[i].begin(), other_pins[i].end());
  }
  for (const std::vector<int>& anchor : anchor_sets) {
    // The robot's place may not swallow another place's pin.
    bool takes_pin = false;
    for (int i = 0; i < model.n_human; ++i) {
      const int pin = PinOf(problem, i);
      takes_pin |= pin >= 0 && std::binary_search(anchor.begin(), anchor.end(), pin);
    }
    if (takes_pin) continue;
    const std::vector<AnchorDoor> doors = AnchorDoors(model, anchor);
    AnchorChoice choice;
    choice.candidates.resize(model.n_human);
    for (int i : order) {
      const HumanVertex& human = problem.human[i];
      const bool directional = human.direction != v1::DIRECTION_UNSPECIFIED;
      const int pin = PinOf(problem, i);
      for (const std::vector<int>& set : directional && pin < 0 ? nearby : ordinary) {
        if (Intersects(set, anchor)) continue;
        // A pinned place holds its vertex; nobody else may take a pin.
        if (pin >= 0 && !std::binary_search(set.begin(), set.end(), pin)) continue;
        if (Intersects(set, other_pins[i])) continue;
        if (static_cast<size_t>(i) < problem.forbidden.size() &&
            Intersects(set, problem.forbidden[i])) {
          continue;
        }
        Candidate c;
        c.vertices = set;
        Describe(model, &c);
        Relate(model, anchor, doors, human, &c);
        c.unary = Unary(model, human, c);
        choice.candidates[i].push_back(std::move(c));
      }
      std::stable_sort(choice.candidates[i].begin(), choice.candidates[i].end(),
                       [](const Candidate& a, const Candidate& b) { return a.unary > b.unary; });
    }
    choice.order = order;
    if (problem.anchor_human >= 0) {
      choice.anchor.vertices = anchor;
      Describe(model, &choice.anchor);
      Relate(model, {}, {}, problem.human[problem.anchor_human], &choice.anchor);
      choice.anchor.unary = Unary(model, problem.human[problem.anchor_human], choice.anchor);
    }
    choices.push_back(std::move(choice));
    if (Clock::now() > deadline) break;
  }
  size_t usable_anchor_sets = 0;
  for (const std::vector<int>& anchor : anchor_sets) {
    bool takes_pin = false;
    for (int i = 0; i < model.n_human; ++i) {
      const int pin = PinOf(problem, i);
      takes_pin |= pin >= 0 && std::binary_search(anchor.begin(), anchor.end(), pin);
    }
    usable_anchor_sets += takes_pin ? 0 : 1;
  }
  const bool every_anchor_set = choices.size() == usable_anchor_sets;
  // A first descent on each set of the robot's place gives an incumbent;
  // the full search then visits the most promising sets first, and the
  // incumbent prunes the others early.
  for (AnchorChoice& choice : choices) {
    Search greedy(model, choice.candidates, choice.order, options.max_nodes(), deadline,
                  /*first_leaf_only=*/true);
    if (problem.anchor_human >= 0) greedy.Fix(problem.anchor_human, choice.anchor);
    std::vector<Candidate> chosen;
    greedy.Run(&choice.greedy, &chosen);
    solution.nodes += greedy.nodes();
    if (choice.greedy > best) {
      best = choice.greedy;
      best_chosen = std::move(chosen);
    }
  }
  std::stable_sort(choices.begin(), choices.end(),
                   [](const AnchorChoice& a, const AnchorChoice& b) { return a.greedy > b.greedy; });
  for (const AnchorChoice& choice : choices) {
    Search search(model, choice.candidates, choice.order, options.max_nodes() - solution.nodes,
                  deadline);
    if (problem.anchor_human >= 0) search.Fix(problem.anchor_human, choice.anchor);
    complete &= search.Run(&best, &best_chosen);
    solution.nodes += search.nodes();
    if (!complete) break;
  }
  complete &= every_anchor_set;
  solution.proven_optimal = complete;
  for (int i = 0; i < model.n_human; ++i) {
    if (!best_chosen.empty()) solution.sets[i] = best_chosen[i].vertices;
  }
  solution.terms = Fitness(problem, solution.sets, options);
  solution.fitness = solution.terms.total;

  // Confidence: how well each place's own terms agree.
  for (int i = 0; i < model.n_human; ++i) {
    if (solution.sets[i].empty() || best_chosen.empty()) continue;
    const HumanVertex& human = problem.human[i];
    double sum = 1, count = 1;
    if (human.has_area) {
      sum += AreaScore(model, human, best_chosen[i].area);
      ++count;
    }
    if (model.use_directions && human.direction != v1::DIRECTION_UNSPECIFIED) {
      sum += best_chosen[i].direction;
      ++count;
    }
    if (IsRanked(model, human)) {
      sum += best_chosen[i].rank;
      ++count;
    }
    for (int pair : model.pairs_of[i]) {
      const double weight = PairWeight(model, pair);
      if (weight > 0) {
        sum += PairScore(model, pair, best_chosen) / weight;
        ++count;
      }
    }
    solution.confidence[i] = human.prior * sum / count;
  }
  solution.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return solution;
}

}  // namespace hyselam::merge
