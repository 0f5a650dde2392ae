// TopoMerg's search time on large problems.
//
//   merge_speed [--runs N]
//
// Builds a long floor in code: a corridor along x cut by Gr2To-style
// over-segmentation into pieces, rooms on both sides (some split in two),
// and a human description of it from a robot at the corridor's start: the
// rooms on each side in order, some sizes, the robot in the corridor. The
// target size is a 40-place description against a 150-vertex map; the
// baseline in the same run is a 10-place description against a 40-vertex
// map. Prints the median and worst search time over N runs (default 20),
// whether the optimum was proven, and the fraction of described rooms
// matched to their true vertex.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bench/flags.h"
#include "server/merge/topo_merge.h"

namespace {

using hyselam::Vec2;
using hyselam::merge::HumanEdge;
using hyselam::merge::HumanVertex;
using hyselam::merge::MergeProblem;
using hyselam::merge::MtEdge;
using hyselam::merge::MtVertex;

struct Generated {
  MergeProblem problem;
  // Per human place, the Mt vertex it truly is (its first piece).
  std::vector<int> truth;
};

// `rooms_per_side` rooms on each side, every fifth split in two pieces; a
// corridor of `corridor_pieces`; the first `described` rooms (alternating
// sides) described.
Generated MakeProblem(int rooms_per_side, int corridor_pieces, int described, uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> width(3.5, 5.5), depth(3.5, 5.5);
  Generated out;
  MergeProblem& p = out.problem;
  const double corridor_y = 0, corridor_half = 1;
  // Rooms first, to know the corridor's length.
  struct RoomSpec {
    double x0, x1, depth;
    bool above;
  };
  std::vector<RoomSpec> rooms;
  double length = 0;
  for (int side = 0; side < 2; ++side) {
    double x = 0;
    for (int i = 0; i < rooms_per_side; ++i) {
      const double w = width(random);
      rooms.push_back({x, x + w, depth(random), side == 0});
      x += w + 0.15;
    }
    length = std::max(length, x);
  }
  // The corridor pieces, in a chain.
  for (int k = 0; k < corridor_pieces; ++k) {
    const double x0 = length * k / corridor_pieces, x1 = length * (k + 1) / corridor_pieces;
    p.mt.push_back({"c" + std::to_string(k), (x1 - x0) * 2 * corridor_half,
                    {(x0 + x1) / 2, corridor_y}, true});
    if (k > 0) p.mt_edges.push_back({k - 1, k, {x0, corridor_y}});
  }
  auto piece_at = [&](double x) {
    return std::clamp(static_cast<int>(x / length * corridor_pieces), 0, corridor_pieces - 1);
  };
  std::vector<int> room_vertex;
  for (size_t i = 0; i < rooms.size(); ++i) {
    const RoomSpec& r = rooms[i];
    const double sign = r.above ? 1 : -1;
    const double door_x = (r.x0 + r.x1) / 2;
    const Vec2 door{door_x, corridor_y + sign * corridor_half};
    const bool split = i % 5 == 3;
    const double area = (r.x1 - r.x0) * r.depth;
    const int first = static_cast<int>(p.mt.size());
    room_vertex.push_back(first);
    if (!split) {
      p.mt.push_back({"r" + std::to_string(i), area,
                      {door_x, corridor_y + sign * (corridor_half + r.depth / 2)}, false});
    } else {
      // Over-segmented: a near and a far piece.
      p.mt.push_back({"r" + std::to_string(i) + "a", area * 0.6,
                      {door_x, corridor_y + sign * (corridor_half + r.depth * 0.3)}, false});
      p.mt.push_back({"r" + std::to_string(i) + "b", area * 0.4,
                      {door_x, corridor_y + sign * (corridor_half + r.depth * 0.8)}, false});
      p.mt_edges.push_back({first, first + 1,
                            {door_x, corridor_y + sign * (corridor_half + r.depth * 0.6)}});
    }
    p.mt_edges.push_back({piece_at(door_x), first, door});
  }

  // The description: the robot at the corridor's start looking along +x
  // (rooms above are on its left).
  p.has_pose = true;
  p.robot = {0.3, corridor_y};
  p.heading = 0;
  HumanVertex corridor;
  corridor.name = "corridor";
  corridor.corridor = true;
  p.human.push_back(corridor);
  out.truth.push_back(0);
  p.anchor_human = 0;
  p.anchor_mt = 0;
  int order[2] = {0, 0};
  for (int k = 0; k < described; ++k) {
    const int side = k % 2;
    const int index = side * rooms_per_side + order[side];
    ++order[side];
    const RoomSpec& r = rooms[index];
    HumanVertex human;
    human.name = "room " + std::to_string(k);
    human.direction = r.above ? hyselam::v1::DIRECTION_LEFT : hyselam::v1::DIRECTION_RIGHT;
    human.order = order[side];
    if (k % 4 == 0) {
      human.has_area = true;
      human.area = std::round(r.x1 - r.x0) * std::round(r.depth);
    }
    p.human_edges.push_back({0, static_cast<int>(p.human.size())});
    p.human.push_back(human);
    out.truth.push_back(room_vertex[index]);
  }
  return out;
}

struct Timing {
  double median_ms = 0, worst_ms = 0;
  int proven = 0, runs = 0;
  double right = 0;
  long long nodes = 0;
};

Timing Measure(int rooms_per_side, int corridor_pieces, int described, int runs) {
  const hyselam::config::MergeOptions options =
      hyselam::merge::WithDefaults(hyselam::config::MergeOptions());
  std::vector<double> millis;
  Timing timing;
  int matched_right = 0, total = 0;
  for (int run = 0; run < runs; ++run) {
    const Generated generated = MakeProblem(rooms_per_side, corridor_pieces, described, 1 + run);
    const auto start = std::chrono::steady_clock::now();
    auto solution = hyselam::merge::SolveMerge(generated.problem, options);
    millis.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    if (!solution.ok()) {
      std::fprintf(stderr, "merge failed: %s\n", std::string(solution.status().message()).c_str());
      std::exit(1);
    }
    timing.proven += solution->proven_optimal ? 1 : 0;
    timing.nodes += solution->nodes;
    for (size_t i = 1; i < generated.truth.size(); ++i) {
      const auto& set = solution->sets[i];
      ++total;
      matched_right += std::find(set.begin(), set.end(), generated.truth[i]) != set.end();
    }
  }
  std::sort(millis.begin(), millis.end());
  timing.median_ms = millis[millis.size() / 2];
  timing.worst_ms = millis.back();
  timing.runs = runs;
  timing.right = total == 0 ? 0 : static_cast<double>(matched_right) / total;
  timing.nodes /= runs;
  return timing;
}

void Print(const char* label, int vertices, int places, const Timing& t) {
  std::printf("%-10s %4d vertices %3d places: median %7.2f ms, worst %7.2f ms, proven %d/%d, "
              "%lld nodes, rooms right %.3f\n",
              label, vertices, places, t.median_ms, t.worst_ms, t.proven, t.runs, t.nodes,
              t.right);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 20;
  if (!hyselam::bench::CheckFlags(argc, argv, {"--runs"},
                                   "merge_speed [--runs N]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
  }
  // Baseline: 30 rooms (6 split) + 4 corridor pieces = 40 vertices, 10
  // places. Target: 122 rooms (24 split) + 4 pieces = 150 vertices, 40.
  const Generated small = MakeProblem(15, 4, 9, 1);
  const Generated large = MakeProblem(61, 4, 39, 1);
  const Timing baseline = Measure(15, 4, 9, runs);
  const Timing target = Measure(61, 4, 39, runs);
  Print("baseline", static_cast<int>(small.problem.mt.size()),
        static_cast<int>(small.problem.human.size()), baseline);
  Print("target", static_cast<int>(large.problem.mt.size()),
        static_cast<int>(large.problem.human.size()), target);
  std::printf("median time ratio target/baseline: %.1f\n",
              baseline.median_ms > 0 ? target.median_ms / baseline.median_ms : 0.0);
  return 0;
}
