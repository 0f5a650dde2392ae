// The Markov filter: what it does with wrong frames, connections, lost
// robots and kidnappings.

#include "server/localization/place_filter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace hyselam::localization {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;

// Round options for the examples below, rather than the tuned defaults.
FilterOptions ExampleOptions() {
  FilterOptions options;
  options.stay_probability = 0.9;
  options.jump_probability = 0.01;
  options.observation_floor = 0.1;
  options.stay_probability_away_from_doors = 0.985;
  options.door_crossing_probability = 0.4;
  options.door_radius = 0.5;
  return options;
}

// A chain of places 0 - 1 - 2 - 3.
TransitionModel Chain(const FilterOptions& options = ExampleOptions()) {
  auto model = TransitionModel::Create(4, {{0, 1}, {1, 2}, {2, 3}}, options);
  EXPECT_TRUE(model.ok()) << model.status();
  return *model;
}

// A classifier output that favours `place` with probability `p`.
std::vector<double> Sure(int place, double p = 0.85, int places = 4) {
  std::vector<double> observation(places, (1 - p) / (places - 1));
  observation[place] = p;
  return observation;
}

TEST(PlaceFilterTest, TransitionRowsSumToOneAndFollowConnections) {
  FilterOptions options = ExampleOptions();
  const TransitionModel model = Chain(options);
  for (int i = 0; i < 4; ++i) {
    double sum = 0;
    for (int j = 0; j < 4; ++j) sum += model(i, j);
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(model(i, i), options.stay_probability);
  }
  // From 1: its neighbours 0 and 2 share the moving mass but the jump.
  EXPECT_NEAR(model(1, 0), (1 - 0.9 - 0.01) / 2, 1e-12);
  EXPECT_NEAR(model(1, 3), 0.01, 1e-12);
  // A place without connections spreads all its moving mass.
  auto lonely = TransitionModel::Create(3, {{0, 1}}, options);
  ASSERT_TRUE(lonely.ok());
  EXPECT_NEAR((*lonely)(2, 0), 0.05, 1e-12);
}

// The chain's transitions for a robot at `metres` from the door between 0
// and 1, far from the others.
TransitionModel ChainAtPose(double metres,
                            const FilterOptions& options = ExampleOptions()) {
  const std::vector<DoorNearPose> doors = {
      {0, 1, metres}, {1, 2, 20}, {2, 3, 40}};
  auto model = TransitionModel::CreateAtPose(4, {{0, 1}, {1, 2}, {2, 3}}, doors,
                                             options);
  EXPECT_TRUE(model.ok()) << model.status();
  return *model;
}

TEST(PlaceFilterTest, WithAPoseOnlyTheDoorAtThePoseIsEasyToCross) {
  // ExampleOptions: away from doors stay 0.985, jump 0.01, crossing 0.4.
  const TransitionModel at_door = ChainAtPose(0), away = ChainAtPose(5);
  for (const TransitionModel* model : {&at_door, &away}) {
    for (int i = 0; i < 4; ++i) {
      double sum = 0;
      for (int j = 0; j < 4; ++j) sum += (*model)(i, j);
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
  // At the door, the pull moves from staying to crossing, both ways.
  EXPECT_NEAR(at_door(0, 0), 0.985 - 0.4, 1e-12);
  EXPECT_NEAR(at_door(0, 1), (1 - 0.985 - 0.01) + 0.4, 1e-12);
  EXPECT_NEAR(at_door(1, 0), (1 - 0.985 - 0.01) / 2 + 0.4, 1e-12);
  // Half a radius away the pull is exp(-1/8) of it; ten radii away, none.
  EXPECT_NEAR(ChainAtPose(0.25)(0, 1),
              (1 - 0.985 - 0.01) + 0.4 * std::exp(-0.125), 1e-12);
  EXPECT_NEAR(away(0, 0), 0.985, 1e-9);
  EXPECT_NEAR(away(2, 2), 0.985, 1e-12);
  EXPECT_NEAR(away(1, 3), 0.01, 1e-12);
}

TEST(PlaceFilterTest, DoorsSideBySideLeaveHalfTheStay) {
  FilterOptions options = ExampleOptions();
  options.door_crossing_probability = 0.9;
  const std::vector<DoorNearPose> doors = {{1, 0, 0}, {1, 2, 0}};
  auto model = TransitionModel::CreateAtPose(4, {{0, 1}, {1, 2}, {2, 3}}, doors,
                                             options);
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_NEAR((*model)(1, 1), 0.985 / 2, 1e-12);
  EXPECT_NEAR((*model)(1, 0), (*model)(1, 2), 1e-12);
  EXPECT_NEAR((*model)(0, 0), 0.985 / 2, 1e-12);
}

TEST(PlaceFilterTest, WithAPoseTheBeliefCrossesAtTheDoorAndHoldsAwayFromIt) {
  const FilterOptions options = ExampleOptions();
  // Frames until the belief moves from 0 to 1 once the images say 1.
  auto frames_to_cross = [&](const TransitionModel& model) {
    PlaceFilter filter(4);
    for (int frame = 0; frame < 20; ++frame) {
      EXPECT_TRUE(filter.Update(model, Sure(0), std::nullopt, options).ok());
    }
    for (int frame = 1; frame <= 30; ++frame) {
      if (filter.Update(model, Sure(1), std::nullopt, options)->place == 1)
        return frame;
    }
    return 1000;
  };
  const int without_pose = frames_to_cross(Chain());
  const int at_door = frames_to_cross(ChainAtPose(0));
  const int away = frames_to_cross(ChainAtPose(5));
  EXPECT_LT(at_door, without_pose);
  EXPECT_EQ(at_door, 1);
  // Away from every door a short burst of another place does not move it,
  // though steady evidence still does (a kidnapping, a wrong pose).
  EXPECT_GT(away, without_pose);
  EXPECT_LT(away, 30);
}

TEST(PlaceFilterTest, RecoversFromOneWrongFrame) {
  const TransitionModel model = Chain();
  PlaceFilter filter(4);
  FilterOptions options = ExampleOptions();
  for (int frame = 0; frame < 10; ++frame) {
    ASSERT_EQ(filter.Update(model, Sure(0), std::nullopt, options)->place, 0);
  }
  // One confident frame of a far place, then the right place again: the
  // belief never leaves place 0.
  auto wrong = filter.Update(model, Sure(3, 0.95), std::nullopt, options);
  ASSERT_TRUE(wrong.ok());
  EXPECT_EQ(wrong->place, 0);
  EXPECT_GT(wrong->probability, 0.5);
  EXPECT_EQ(filter.Update(model, Sure(0), std::nullopt, options)->place, 0);
  EXPECT_NEAR(
      std::accumulate(filter.belief().begin(), filter.belief().end(), 0.0), 1.0,
      1e-12);
}

TEST(PlaceFilterTest, AmbiguousFramesResolveToTheConnectedPlace) {
  // After place 1, frames that cannot tell 2 (a neighbour) from 3 (two
  // doors away) mean 2.
  const TransitionModel model = Chain();
  PlaceFilter filter(4);
  FilterOptions options = ExampleOptions();
  for (int frame = 0; frame < 10; ++frame) {
    ASSERT_TRUE(filter.Update(model, Sure(1), std::nullopt, options).ok());
  }
  const std::vector<double> two_or_three = {0.05, 0.1, 0.425, 0.425};
  FilterStep step;
  for (int frame = 0; frame < 5; ++frame) {
    step = *filter.Update(model, two_or_three, std::nullopt, options);
  }
  EXPECT_EQ(step.place, 2);
  EXPECT_GT(filter.belief()[2], 1.5 * filter.belief()[3]);
}

TEST(PlaceFilterTest, LostAfterTheConfiguredDisagreeingFrames) {
  const TransitionModel model = Chain();
  FilterOptions options = ExampleOptions();
  options.lost_after_frames = 4;
  PlaceFilter filter(4);
  // The images and the pose agree on place 0.
  for (int frame = 0; frame < 5; ++frame) {
    auto step = filter.Update(model, Sure(0), 0, options);
    EXPECT_EQ(step->disagreeing_frames, 0);
    EXPECT_FALSE(step->lost);
  }
  // The robot was carried to place 3; its pose still says 0.
  int first_lost = -1, frames_moved = -1;
  for (int frame = 0; frame < 30; ++frame) {
    auto step = filter.Update(model, Sure(3, 0.9), 0, options);
    if (step->place == 3 && frames_moved < 0) frames_moved = frame;
    if (step->lost && first_lost < 0) first_lost = frame;
    if (first_lost < 0) {
      EXPECT_LT(step->disagreeing_frames, 4);
    }
  }
  ASSERT_GE(frames_moved, 0) << "the belief never followed the kidnapping";
  EXPECT_LE(frames_moved, 8);
  EXPECT_EQ(first_lost, frames_moved + 3);
  // Frames without a pose place leave the count alone; agreement resets it.
  auto unknown = filter.Update(model, Sure(3, 0.9), std::nullopt, options);
  EXPECT_TRUE(unknown->lost);
  auto agree = filter.Update(model, Sure(3, 0.9), 3, options);
  EXPECT_FALSE(agree->lost);
  EXPECT_EQ(agree->disagreeing_frames, 0);
}

TEST(PlaceFilterTest, StateEdgesPassThroughPlacesTheClassifierDoesNotKnow) {
  // Nodes: 0 (state 0) - 1 (unknown) - 2 (state 1) - 3 (state 2), and an
  // unknown node 4 hanging off node 3.
  const std::vector<int> state_of_node = {0, -1, 1, 2, -1};
  const auto edges =
      StateEdges(state_of_node, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 4}});
  EXPECT_THAT(edges, ElementsAre(Pair(0, 1), Pair(1, 2)));
}

TEST(PlaceFilterTest, TheStayFollowsTheDistanceNotTheFrames) {
  const FilterOptions options;  // place length 2 m, 0.5 m/s without poses
  EXPECT_DOUBLE_EQ(StayProbability(std::nullopt, options),
                   options.stay_probability);
  EXPECT_NEAR(StayProbability(Motion{0, 1.0}, options), std::exp(-0.5), 1e-12);
  // Without a pose, seconds at the assumed speed: 2 s is 1 m.
  EXPECT_NEAR(StayProbability(Motion{2, std::nullopt}, options), std::exp(-0.5),
              1e-12);
  // A robot standing still keeps at most stay_probability; a long way
  // leaves at least 0.05.
  EXPECT_DOUBLE_EQ(StayProbability(Motion{0, 0.0}, options),
                   options.stay_probability);
  EXPECT_DOUBLE_EQ(StayProbability(Motion{0, 100.0}, options), 0.05);
  EXPECT_DOUBLE_EQ(StayProbability(Motion{-3, std::nullopt}, options),
                   options.stay_probability);
  // Frames further apart: a lower floor, so one frame says more.
  EXPECT_DOUBLE_EQ(ObservationFloor(std::nullopt, options),
                   options.observation_floor);
  EXPECT_LT(ObservationFloor(Motion{0, 2.0}, options),
            ObservationFloor(Motion{0, 0.1}, options));
  EXPECT_GE(ObservationFloor(Motion{0, 50.0}, options), 0.05);
}

// Rooms 1 and 2 open on corridor 0, across from each other: in one frame
// 2 m later the robot can be in the room across, which a one-step chain
// reaches only by a jump.
TEST(PlaceFilterTest, AFrameFarFromTheLastCanReachTheRoomAcrossTheCorridor) {
  const FilterOptions options;
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {0, 2}};
  auto one_step = TransitionModel::Create(3, edges, options);
  auto walked =
      TransitionModel::CreateForMotion(3, edges, Motion{0, 2.0}, options);
  ASSERT_TRUE(one_step.ok());
  ASSERT_TRUE(walked.ok());
  EXPECT_EQ(one_step->repeats(), 1);
  EXPECT_EQ(walked->repeats(), 4);  // in pieces of 0.5 m
  std::vector<double> from_room_1 = {0, 1, 0}, a, b;
  one_step->Predict(from_room_1, &a);
  walked->Predict(from_room_1, &b);
  EXPECT_LE(a[2], options.jump_probability + 1e-15);  // only by a jump
  EXPECT_GT(b[2], 0.05);
  EXPECT_NEAR(std::accumulate(b.begin(), b.end(), 0.0), 1.0, 1e-12);
  // And with the robot's frames 0.1 m apart, it stays as before.
  auto close =
      TransitionModel::CreateForMotion(3, edges, Motion{0, 0.1}, options);
  ASSERT_TRUE(close.ok());
  EXPECT_NEAR((*close)(1, 1), std::exp(-0.1 / options.place_length_m), 1e-12);
}

TEST(PlaceFilterTest, DoorsCountByTheirDistanceToThePathSinceTheLastFrame) {
  EXPECT_DOUBLE_EQ(DistanceToSegment(1, 1, 0, 0, 2, 0), 1);
  EXPECT_DOUBLE_EQ(DistanceToSegment(3, 0, 0, 0, 2, 0), 1);  // past the end
  EXPECT_DOUBLE_EQ(DistanceToSegment(0, 2, 0, 0, 0, 0), 2);  // no motion
}

TEST(PlaceFilterTest, BadInputIsRefused) {
  FilterOptions options = ExampleOptions();
  options.stay_probability = 1.0;
  EXPECT_TRUE(absl::IsInvalidArgument(
      TransitionModel::Create(3, {}, options).status()));
  options = FilterOptions();
  options.jump_probability = 0.2;  // more than 1 - stay
  EXPECT_TRUE(absl::IsInvalidArgument(
      TransitionModel::Create(3, {}, options).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(
      TransitionModel::Create(3, {{0, 5}}, FilterOptions()).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(
      TransitionModel::CreateAtPose(3, {{0, 1}}, {{0, 3, 1.0}}, FilterOptions())
          .status()));
  options = FilterOptions();
  options.door_radius = 0;
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateFilterOptions(options)));
  for (double bad : {0.0, -1.0, std::nan("")}) {
    options = FilterOptions();
    options.place_length_m = bad;
    EXPECT_TRUE(absl::IsInvalidArgument(ValidateFilterOptions(options))) << bad;
    options = FilterOptions();
    options.assumed_speed_m_s = bad;
    EXPECT_TRUE(absl::IsInvalidArgument(ValidateFilterOptions(options))) << bad;
    options = FilterOptions();
    options.independent_frames_m = bad;
    EXPECT_TRUE(absl::IsInvalidArgument(ValidateFilterOptions(options))) << bad;
  }
  options = FilterOptions();
  options.door_crossing_probability = 1;
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateFilterOptions(options)));
  options = FilterOptions();
  options.jump_probability = 0.01;  // more than 1 - stay away from doors
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateFilterOptions(options)));
  PlaceFilter filter(4);
  EXPECT_TRUE(absl::IsInvalidArgument(
      filter.Update(Chain(), {0.5, 0.5}, std::nullopt, FilterOptions())
          .status()));
  // An all-zero observation with no floor starts again from uniform.
  options = FilterOptions();
  options.observation_floor = 0;
  auto step =
      filter.Update(Chain(options), {0, 0, 0, 0}, std::nullopt, options);
  ASSERT_TRUE(step.ok());
  EXPECT_DOUBLE_EQ(filter.belief()[2], 0.25);
}

}  // namespace
}  // namespace hyselam::localization
