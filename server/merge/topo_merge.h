// TopoMerg: merging a human description (the human graph Gh) into the
// topological map Mt (thesis chapter 5).
//
// The matching h maps each human place to a connected set of Mt vertices
// (one-to-many: Gr2To over-segments) or to none (a dummy match), the sets
// disjoint, the place the human says the robot is in constrained to hold the
// vertex the robot's pose is in (the a-priori pair); every set is of one
// kind (corridor pieces or room pieces, as Gr2To classified them). Its
// fitness is eq. 5.2 with a term for the order along the robot's heading:
//
//   f = gv (1/nv) sum E(i) + ga (1/nva) sum A(i) + ge (1/Ne) sum C(i,j)
//     + gd (1/Nd) sum D(i) + go (1/No) sum O(i,j)
//
// E(i) = p(i) when human place i is matched, p(i) the prior that its words
// name a place (1 unless the language front end says less); A(i) = 1 - |Ah - Am| / max(Ah, Am)
// (eq. 5.3) for places with a stated size; C(i,j) = 1 when human edge (i,j)
// exists between the matched sets (edges: a place described from the robot
// is connected to the robot's place; explicit connections); D(i) = 1 -
// dangle / pi (eq. 5.4) between the stated direction and the direction the
// matched place lies in from the robot's place (through its door, relative
// to the heading psi); the order term is half O(i,j) = 1 when two places on
// one side are in the stated order along the heading (or, for two places
// said to face each other, 1 - |their doors' distance along it| / 6 m),
// half R(i) =
// 0.5^|rank - order|, the rank of the matched place's door
// among the robot's place's doors ahead on that side ("the second door on
// your left" has rank 2; "the last" counts from the far end). Terms with nothing to score drop out and the
// weights of the others are renormalised.
//
// The search is a branch and bound over human places, candidate vertex sets
// ordered best first, bounded by each open place's best achievable score;
// it proves the optimum unless it hits its node or time budget.
//
// Thread-safety: pure functions.
#ifndef HYSELAM_SERVER_MERGE_TOPO_MERGE_H_
#define HYSELAM_SERVER_MERGE_TOPO_MERGE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "hyselam/v1/language.pb.h"
#include "server/common/geometry.h"

namespace hyselam::merge {

struct MtVertex {
  std::string id;
  double area = 0;  // m²
  Vec2 center;
  bool corridor = false;
};

struct MtEdge {
  int a = 0;
  int b = 0;
  Vec2 door;  // where the connection is crossed
};

struct HumanVertex {
  std::string name;
  bool has_area = false;
  double area = 0;  // m²
  v1::Direction direction = v1::DIRECTION_UNSPECIFIED;
  // 1-based along the heading on its side; -1 the last, -2 the one before
  // it; 0 unknown.
  int order = 0;
  bool corridor = false;  // the human calls it a corridor or hallway
  // How much its name looks like a place's name, in (0, 1]: what matching
  // it is worth (its E(i), rank and order terms are scaled by it).
  double prior = 1;
};

struct HumanEdge {
  int a = 0;
  int b = 0;
};

struct MergeProblem {
  std::vector<MtVertex> mt;
  std::vector<MtEdge> mt_edges;
  std::vector<HumanVertex> human;
  std::vector<HumanEdge> human_edges;
  // Pairs of human places said to face each other across the corridor
  // ("room E is opposite the kitchen"); scored by the order term.
  std::vector<HumanEdge> opposite;
  // The a-priori pair: the human place the robot is in and the Mt vertex
  // its pose is in (-1 when unknown).
  int anchor_human = -1;
  int anchor_mt = -1;
  // The robot's pose when the description was given.
  bool has_pose = false;
  Vec2 robot;
  double heading = 0;
  // Per human place, an Mt vertex it must hold (a place the map already
  // knows by that name), or -1; empty means no pins. The robot's place is
  // pinned by the anchor instead.
  std::vector<int> pinned;
  // Per human place, Mt vertices it may not hold (sorted); empty means none.
  // Used to ask whether another matching is as good (an ambiguous place).
  std::vector<std::vector<int>> forbidden;
  // How many Mt vertices one human place may cover (over-segmentation).
  int max_vertices_per_place = 3;
  int max_vertices_for_anchor = 5;
};

// The terms of eq. 5.2 for one matching, each in [0, 1], with their weights
// after renormalisation (a term with nothing to score has weight 0).
struct FitnessTerms {
  double vertices = 0, area = 0, connections = 0, directions = 0, order = 0;
  double w_vertices = 0, w_area = 0, w_connections = 0, w_directions = 0, w_order = 0;
  double total = 0;
};

struct MergeSolution {
  // Per human place, the matched Mt vertex indexes (sorted; empty: none).
  std::vector<std::vector<int>> sets;
  double fitness = 0;
  FitnessTerms terms;
  bool proven_optimal = false;
  // Per human place, in [0, 1]: how well its own terms agree.
  std::vector<double> confidence;
  int64_t nodes = 0;
  double seconds = 0;
};

// Weights from the options with their defaults (see options.proto),
// normalised to sum to 1.
config::MergeOptions WithDefaults(config::MergeOptions options);

// The fitness of a matching (sets per human place).
FitnessTerms Fitness(const MergeProblem& problem, const std::vector<std::vector<int>>& sets,
                     const config::MergeOptions& options);

// True when the sets are a valid matching: disjoint, connected in Mt, within
// the size limits, and holding the anchor when there is one.
bool IsValidMatching(const MergeProblem& problem, const std::vector<std::vector<int>>& sets);

// The best matching. INVALID_ARGUMENT for an inconsistent problem (indexes
// out of range, an anchor without its pair).
// REQUIRES: options with defaults filled (WithDefaults).
absl::StatusOr<MergeSolution> SolveMerge(const MergeProblem& problem,
                                         const config::MergeOptions& options);

}  // namespace hyselam::merge

#endif  // HYSELAM_SERVER_MERGE_TOPO_MERGE_H_
