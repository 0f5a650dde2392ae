// TopoMerg against brute force on small random problems, and on a floor
// whose answer is known.

#include "server/merge/topo_merge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hyselam::merge {
namespace {

config::MergeOptions Options() { return WithDefaults(config::MergeOptions()); }

// A random connected Mt graph and a random description of it.
MergeProblem RandomProblem(std::mt19937& random, int n, int m, bool sizes, bool directions,
                           bool pins = false) {
  std::uniform_real_distribution<double> unit(0, 1);
  MergeProblem problem;
  for (int v = 0; v < n; ++v) {
    MtVertex vertex;
    vertex.id = "v" + std::to_string(v);
    vertex.area = 5 + 30 * unit(random);
    vertex.center = {20 * unit(random), 20 * unit(random)};
    vertex.corridor = unit(random) < 0.3;
    problem.mt.push_back(vertex);
  }
  for (int v = 1; v < n; ++v) {
    const int u = static_cast<int>(random() % v);
    const Vec2 a = problem.mt[u].center, b = problem.mt[v].center;
    problem.mt_edges.push_back({u, v, 0.5 * (a + b)});
  }
  for (int extra = 0; extra < n / 3; ++extra) {
    const int u = static_cast<int>(random() % n), v = static_cast<int>(random() % n);
    if (u != v) problem.mt_edges.push_back({u, v, 0.5 * (problem.mt[u].center + problem.mt[v].center)});
  }
  const v1::Direction sides[] = {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT, v1::DIRECTION_FRONT};
  for (int i = 0; i < m; ++i) {
    HumanVertex human;
    human.name = "h" + std::to_string(i);
    if (sizes && unit(random) < 0.6) {
      human.has_area = true;
      human.area = 5 + 40 * unit(random);
    }
    // Some names look less like a place's name (the bound must hold).
    if (unit(random) < 0.3) human.prior = 0.15 + 0.85 * unit(random);
    if (directions && i > 0 && unit(random) < 0.8) {
      human.direction = sides[random() % 3];
      // 1, 2, 3 from the robot; -1, -2 from the far end.
      const int k = static_cast<int>(random() % 5);
      human.order = k < 3 ? k + 1 : 2 - k;
    }
    problem.human.push_back(human);
  }
  for (int i = 1; i < m; ++i) {
    if (unit(random) < 0.7) problem.human_edges.push_back({0, i});
  }
  if (m > 2 && unit(random) < 0.5) problem.human_edges.push_back({1, 2});
  // Places said to face each other: the order term's graded pairs.
  if (m > 3 && unit(random) < 0.5) problem.opposite.push_back({2, 3});
  if (unit(random) < 0.8) {
    problem.anchor_human = 0;
    problem.anchor_mt = static_cast<int>(random() % n);
  }
  problem.has_pose = directions;
  problem.robot = {20 * unit(random), 20 * unit(random)};
  problem.heading = 2 * M_PI * unit(random) - M_PI;
  problem.max_vertices_per_place = 2;
  problem.max_vertices_for_anchor = 3;
  if (pins) {
    // The last human place is one the map already knows by name.
    problem.pinned.assign(m, -1);
    int pin = static_cast<int>(random() % n);
    if (pin == problem.anchor_mt) pin = (pin + 1) % n;
    problem.pinned[m - 1] = pin;
  }
  return problem;
}

// Every assignment of Mt vertices to a human place or none.
double BruteForce(const MergeProblem& problem) {
  const int n = static_cast<int>(problem.mt.size());
  const int m = static_cast<int>(problem.human.size());
  std::vector<int> owner(n, -1);
  double best = -1;
  const config::MergeOptions options = Options();
  std::function<void(int)> visit = [&](int v) {
    if (v == n) {
      std::vector<std::vector<int>> sets(m);
      for (int u = 0; u < n; ++u) {
        if (owner[u] >= 0) sets[owner[u]].push_back(u);
      }
      if (!IsValidMatching(problem, sets)) return;
      best = std::max(best, Fitness(problem, sets, options).total);
      return;
    }
    for (int h = -1; h < m; ++h) {
      owner[v] = h;
      visit(v + 1);
    }
  };
  visit(0);
  return best;
}

struct Variant {
  const char* name;
  bool sizes;
  bool directions;
  bool pins;
};

TEST(TopoMergeTest, SearchFindsTheBruteForceOptimum) {
  std::mt19937 random(2024);
  const Variant variants[] = {{"plain", false, false, false},
                              {"sizes", true, false, false},
                              {"directions", false, true, false},
                              {"both", true, true, false},
                              {"pinned", true, true, true}};
  for (const Variant& variant : variants) {
    for (int round = 0; round < 40; ++round) {
      const int n = 4 + static_cast<int>(random() % 4);  // 4..7 Mt vertices
      const int m = 2 + static_cast<int>(random() % 2);  // 2..3 human places
      const MergeProblem problem =
          RandomProblem(random, n, m, variant.sizes, variant.directions, variant.pins);
      auto solution = SolveMerge(problem, Options());
      ASSERT_TRUE(solution.ok()) << solution.status();
      const double expected = BruteForce(problem);
      SCOPED_TRACE(std::string(variant.name) + " round " + std::to_string(round));
      EXPECT_TRUE(solution->proven_optimal);
      EXPECT_TRUE(IsValidMatching(problem, solution->sets));
      EXPECT_NEAR(solution->fitness, expected, 1e-9);
      EXPECT_NEAR(Fitness(problem, solution->sets, Options()).total, solution->fitness, 1e-12);
    }
  }
}

// A corridor (split in two by Gr2To) with three rooms on its left and two
// on its right; the robot at its west end looking east (+x).
MergeProblem CorridorFloor() {
  MergeProblem problem;
  problem.mt = {
      {"c1", 20, {5, 0}, true},    {"c2", 20, {15, 0}, true},
      {"l1", 16, {2, 4}, false},   {"l2", 30, {9, 4}, false},  {"l3", 16, {16, 4}, false},
      {"r1", 24, {4, -4}, false},  {"r2", 12, {14, -4}, false},
  };
  problem.mt_edges = {{0, 1, {10, 0}},  {0, 2, {2, 1}},   {0, 3, {8, 1}},
                      {1, 4, {16, 1}},  {0, 5, {4, -1}},  {1, 6, {14, -1}}};
  auto place = [](const char* name, v1::Direction side, int order, double area = 0) {
    HumanVertex h;
    h.name = name;
    h.direction = side;
    h.order = order;
    h.has_area = area > 0;
    h.area = area;
    return h;
  };
  problem.human = {place("corridor", v1::DIRECTION_UNSPECIFIED, 0),
                   place("kitchen", v1::DIRECTION_LEFT, 1),
                   place("lab", v1::DIRECTION_LEFT, 2, 30),
                   place("office", v1::DIRECTION_LEFT, 3),
                   place("room A", v1::DIRECTION_RIGHT, 1),
                   place("room B", v1::DIRECTION_RIGHT, 2)};
  problem.human[0].corridor = true;
  for (int i = 1; i < 6; ++i) problem.human_edges.push_back({0, i});
  problem.anchor_human = 0;
  problem.anchor_mt = 0;
  problem.has_pose = true;
  problem.robot = {1, 0};
  problem.heading = 0;
  return problem;
}

TEST(TopoMergeTest, NamesGoToTheRoomsInOrderAndTheCorridorCoversItsPieces) {
  const MergeProblem problem = CorridorFloor();
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok()) << solution.status();
  EXPECT_TRUE(solution->proven_optimal);
  EXPECT_EQ(solution->sets[0], (std::vector<int>{0, 1}));  // both corridor pieces
  EXPECT_EQ(solution->sets[1], (std::vector<int>{2}));
  EXPECT_EQ(solution->sets[2], (std::vector<int>{3}));
  EXPECT_EQ(solution->sets[3], (std::vector<int>{4}));
  EXPECT_EQ(solution->sets[4], (std::vector<int>{5}));
  EXPECT_EQ(solution->sets[5], (std::vector<int>{6}));
  EXPECT_GT(solution->fitness, 0.98);
  for (double confidence : solution->confidence) EXPECT_GT(confidence, 0.9);
}

// Only part of the floor described, from the middle of the corridor: "the
// first room on your left" is the first door ahead, not one behind.
TEST(TopoMergeTest, OrdersCountTheDoorsAheadOfTheRobot) {
  MergeProblem problem = CorridorFloor();
  problem.robot = {6, 0};  // past l1's door (x 2), before l2's (x 8)
  auto place = [](const char* name, int order) {
    HumanVertex h;
    h.name = name;
    h.direction = v1::DIRECTION_LEFT;
    h.order = order;
    return h;
  };
  problem.human = {problem.human[0], place("lab", 1), place("office", 2)};
  problem.human_edges = {{0, 1}, {0, 2}};
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok()) << solution.status();
  EXPECT_EQ(solution->sets[1], (std::vector<int>{3})) << "l2, the first door ahead";
  EXPECT_EQ(solution->sets[2], (std::vector<int>{4}));
}

// "Room A is on your right, opposite the office; room B is on your
// right too": without an order on the right, facing the office (door at x
// 16) decides: r2 (door at x 14), not r1 (x 4).
TEST(TopoMergeTest, PlacesSaidOppositeFaceEachOther) {
  MergeProblem problem = CorridorFloor();
  problem.human[4].order = 0;  // room A
  problem.human[5].order = 0;  // room B
  problem.opposite = {{4, 3}};
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok()) << solution.status();
  EXPECT_TRUE(solution->proven_optimal);
  EXPECT_EQ(solution->sets[4], (std::vector<int>{6})) << "room A faces the office";
  EXPECT_EQ(solution->sets[5], (std::vector<int>{5}));
  problem.opposite = {{4, 1}};  // opposite the kitchen (door at x 2) instead
  solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok()) << solution.status();
  EXPECT_EQ(solution->sets[4], (std::vector<int>{5}));
  EXPECT_EQ(solution->sets[5], (std::vector<int>{6}));
}

// "The last door on your left is the office; the one before it is the
// lab": counted from the far end, with nothing said about the first door.
TEST(TopoMergeTest, NegativeOrdersCountFromTheFarEnd) {
  MergeProblem problem = CorridorFloor();
  auto place = [](const char* name, v1::Direction side, int order) {
    HumanVertex h;
    h.name = name;
    h.direction = side;
    h.order = order;
    return h;
  };
  problem.human = {problem.human[0], place("office", v1::DIRECTION_LEFT, -1),
                   place("lab", v1::DIRECTION_LEFT, -2), place("room B", v1::DIRECTION_RIGHT, -1)};
  problem.human_edges = {{0, 1}, {0, 2}, {0, 3}};
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok()) << solution.status();
  EXPECT_EQ(solution->sets[1], (std::vector<int>{4})) << "l3, the last door on the left";
  EXPECT_EQ(solution->sets[2], (std::vector<int>{3})) << "l2, the one before it";
  EXPECT_EQ(solution->sets[3], (std::vector<int>{6})) << "r2, the last on the right";
}

// "Behind you there are the lab and then the kitchen": behind the robot
// the first is the nearest.
TEST(TopoMergeTest, BehindTheRobotTheFirstIsTheNearest) {
  MergeProblem problem;
  problem.mt = {{"c", 20, {10, 0}, true}, {"far", 16, {2, 4}, false}, {"near", 16, {7, 4}, false}};
  problem.mt_edges = {{0, 1, {2, 1}}, {0, 2, {7, 1}}};
  HumanVertex corridor, lab, kitchen;
  corridor.name = "corridor";
  corridor.corridor = true;
  lab.name = "lab";
  lab.direction = v1::DIRECTION_BEHIND;
  lab.order = 1;
  kitchen.name = "kitchen";
  kitchen.direction = v1::DIRECTION_BEHIND;
  kitchen.order = 2;
  problem.human = {corridor, lab, kitchen};
  problem.human_edges = {{0, 1}, {0, 2}};
  problem.anchor_human = 0;
  problem.anchor_mt = 0;
  problem.has_pose = true;
  problem.robot = {9, 0};
  problem.heading = 0;
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok()) << solution.status();
  EXPECT_EQ(solution->sets[1], (std::vector<int>{2})) << "the lab, said first, is the nearer";
  EXPECT_EQ(solution->sets[2], (std::vector<int>{1}));
}

TEST(TopoMergeTest, WithoutAPoseSizesAndConnectionsStillDecide) {
  MergeProblem problem = CorridorFloor();
  problem.has_pose = false;
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok());
  EXPECT_EQ(solution->sets[2], (std::vector<int>{3})) << "the lab is the 30 m2 room";
  EXPECT_EQ(solution->terms.w_directions, 0);
  EXPECT_EQ(solution->terms.w_order, 0);
}

// Two furnished rooms side by side measure 14 and 17 m² of free floor; the
// first is "4 by 4 meters". A size that close is no reason to break the
// order; without the tolerance it is.
TEST(TopoMergeTest, ASizeWithinTheToleranceDoesNotOverruleTheOrder) {
  MergeProblem problem = CorridorFloor();
  problem.mt[2].area = 25;  // l1
  problem.mt[3].area = 14;  // l2
  problem.mt[4].area = 17;  // l3
  problem.human[2].area = 16;  // the lab, second on the left
  problem.human[3].has_area = false;
  auto solution = SolveMerge(problem, Options());
  ASSERT_TRUE(solution.ok());
  EXPECT_EQ(solution->sets[2], (std::vector<int>{3})) << "the lab behind the second door";
  EXPECT_EQ(solution->sets[3], (std::vector<int>{4}));

  config::MergeOptions exact = Options();
  exact.set_area_tolerance(0);
  exact.set_gamma_a(0.6);  // sizes weigh more than the order here
  solution = SolveMerge(problem, exact);
  ASSERT_TRUE(solution.ok());
  EXPECT_EQ(solution->sets[2], (std::vector<int>{4})) << "17 m² is closer to 16 than 14 is";
}

TEST(TopoMergeTest, WeightsAreRenormalisedOverTheTermsPresent) {
  MergeProblem problem = CorridorFloor();
  FitnessTerms terms = Fitness(problem, std::vector<std::vector<int>>(6), Options());
  EXPECT_NEAR(terms.w_vertices + terms.w_area + terms.w_connections + terms.w_directions +
                  terms.w_order,
              1.0, 1e-12);
  EXPECT_EQ(terms.total, 0) << "nothing matched";
}

// Two names said for the third door on the left: the one whose words look
// like a place's name gets it ("the office", not "better heating").
TEST(TopoMergeTest, TheLikelierNameTakesAPositionTwoWereGiven) {
  for (bool junk_first : {true, false}) {
    MergeProblem problem = CorridorFloor();
    HumanVertex junk = problem.human[3];
    junk.name = "better heating";
    junk.prior = 0.65;
    problem.human.insert(problem.human.begin() + (junk_first ? 3 : 4), junk);
    const int office = junk_first ? 4 : 3;
    const int heating = junk_first ? 3 : 4;
    problem.human_edges.clear();
    for (int i = 1; i < static_cast<int>(problem.human.size()); ++i) {
      problem.human_edges.push_back({0, i});
    }
    auto solution = SolveMerge(problem, Options());
    ASSERT_TRUE(solution.ok()) << solution.status();
    EXPECT_EQ(solution->sets[office], (std::vector<int>{4})) << junk_first;
    EXPECT_TRUE(solution->sets[heating].empty()) << junk_first;
    // With the same prior, the same reading is worth more.
    problem.human[heating].prior = 1;
    auto even = SolveMerge(problem, Options());
    ASSERT_TRUE(even.ok());
    EXPECT_GT(even->fitness, solution->fitness);
  }
}

TEST(TopoMergeTest, BadProblemsAreRefused) {
  MergeProblem problem = CorridorFloor();
  problem.human_edges.push_back({0, 9});
  EXPECT_EQ(SolveMerge(problem, Options()).status().code(), absl::StatusCode::kInvalidArgument);
  problem = CorridorFloor();
  problem.anchor_mt = -1;
  EXPECT_EQ(SolveMerge(problem, Options()).status().code(), absl::StatusCode::kInvalidArgument);
  for (double prior : {0.0, -0.5, 1.5, std::nan("")}) {
    problem = CorridorFloor();
    problem.human[2].prior = prior;
    EXPECT_EQ(SolveMerge(problem, Options()).status().code(), absl::StatusCode::kInvalidArgument)
        << prior;
  }
}

}  // namespace
}  // namespace hyselam::merge
