// The Markov filter: what it does with wrong frames, connections, lost
// robots and kidnappings.

#include "server/localization/place_filter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  EXPECT_NEAR(std::accumulate(filter.belief().begin(), filter.belief().end(), 0.0), 1.0, 1e-12);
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
  const auto edges = StateEdges(state_of_node, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 4}});
  EXPECT_THAT(edges, ElementsAre(Pair(0, 1), Pair(1, 2)));
}

TEST(PlaceFilterTest, BadInputIsRefused) {
  FilterOptions options = ExampleOptions();
  options.stay_probability = 1.0;
  EXPECT_TRUE(absl::IsInvalidArgument(TransitionModel::Create(3, {}, options).status()));
  options = FilterOptions();
  options.jump_probability = 0.2;  // more than 1 - stay
  EXPECT_TRUE(absl::IsInvalidArgument(TransitionModel::Create(3, {}, options).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(
      TransitionModel::Create(3, {{0, 5}}, FilterOptions()).status()));
  PlaceFilter filter(4);
  EXPECT_TRUE(absl::IsInvalidArgument(
      filter.Update(Chain(), {0.5, 0.5}, std::nullopt, FilterOptions()).status()));
  // An all-zero observation with no floor starts again from uniform.
  options = FilterOptions();
  options.observation_floor = 0;
  auto step = filter.Update(Chain(options), {0, 0, 0, 0}, std::nullopt, options);
  ASSERT_TRUE(step.ok());
  EXPECT_DOUBLE_EQ(filter.belief()[2], 0.25);
}

}  // namespace
}  // namespace hyselam::localization
