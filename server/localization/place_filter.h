// The Markov chain filter of SeLoViS: a robot's belief over the places of a
// topological map, moved by the map's connections and weighed by the place
// classifier's probabilities; and the lost-robot check against the place
// the robot's pose is in.
//
// Each frame: predicted(j) = sum_i belief(i) T(i, j), then
// belief(j) ~ predicted(j) * max(observation(j), floor). The floor keeps a
// confidently wrong frame from wiping out the belief in the true place.
//
// Transitions from place i: `stay` to itself; the rest of the mass to its
// neighbours along connections, except `jump`, spread over the places that
// are not neighbours (so a kidnapped robot's belief can follow it). A place
// without neighbours spreads all of 1 - stay over the others.
//
// How much the belief may move depends on how far the robot went since its
// previous frame, not on how many frames it sent: moving d metres, a robot
// stays in its place with probability exp(-d / place_length_m), at most
// stay_probability; d is the path between the two poses when they are
// known, else the seconds between the frames times assumed_speed_m_s. So a
// filter fed a frame every 2 m follows a door crossing as readily as one
// fed every 0.1 m holds its place between them.
//
// When the robot's pose is known, a robot changes place only through a
// door: away from doors it stays with the higher
// `stay_probability_away_from_doors`, and a door near the pose adds
// door_crossing_probability * exp(-d^2 / 2 door_radius^2) to crossing it,
// d being the distance from the door's centre to the robot's path since its
// previous frame (so a door passed between two frames far apart counts). Which
// way it crosses is still the observations' to say.
//
// Thread-safety: TransitionModel is immutable; a PlaceFilter is not
// thread-safe (one per robot, behind its lock).
#ifndef HYSELAM_SERVER_LOCALIZATION_PLACE_FILTER_H_
#define HYSELAM_SERVER_LOCALIZATION_PLACE_FILTER_H_

#include <optional>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace hyselam::localization {

struct FilterOptions {
  // The most a frame keeps the robot in its place; and the stay of a frame
  // whose motion is unknown.
  double stay_probability = 0.98;
  // Metres a robot walks in one place, on average, before it leaves it; and
  // the speed that turns seconds into metres when there are no poses.
  double place_length_m = 2;
  double assumed_speed_m_s = 0.5;
  // The observation floor below falls as frames get further apart: times
  // exp(-d / independent_frames_m), at least 0.05.
  double independent_frames_m = 1;
  double jump_probability = 0.001;
  double observation_floor = 0.3;
  // With a pose (see above). Metres for the radius.
  double stay_probability_away_from_doors = 0.998;
  double door_crossing_probability = 0.3;
  double door_radius = 0.25;
  // Consecutive frames the filtered place must disagree with the pose's
  // place before the robot is flagged as lost.
  int lost_after_frames = 5;
};

// INVALID_ARGUMENT unless 0 < stay < 1 and 0 <= jump < 1 - stay (for both
// stays), place length > 0, speed > 0, 0 <= floor < 1, 0 <= crossing < 1,
// radius > 0 and lost_after_frames >= 1.
absl::Status ValidateFilterOptions(const FilterOptions& options);

// Edges between states of a graph whose nodes are places, only some of
// which are states (`state_of_node[n]` is the state of node n, or -1 for a
// place the classifier does not know): two states are neighbours when a
// path of unknown places joins them. Each edge once, (a, b) with a < b.
std::vector<std::pair<int, int>> StateEdges(
    const std::vector<int>& state_of_node,
    const std::vector<std::pair<int, int>>& node_edges);

// A door between two states, and how far the robot's pose is from its
// centre.
struct DoorNearPose {
  int state_a = 0;
  int state_b = 0;
  double distance = 0;  // metres
};

// What the robot did between its previous frame and this one.
struct Motion {
  double seconds = 0;
  // The length of its path, when its poses are known.
  std::optional<double> metres;
};

// exp(-d / place_length_m), at most stay_probability and at least 0.05; d
// from `motion` as above. Without a motion (a robot's first frame, or a
// caller that does not know) stay_probability. A long motion is applied in
// pieces of at most 0.5 m (CreateForMotion), so the belief can cross the
// corridor to the room opposite within one frame.
double StayProbability(const std::optional<Motion>& motion,
                       const FilterOptions& options);

// The observation floor after `motion`: observation_floor times
// exp(-d / independent_frames_m), at least 0.05; observation_floor without
// a motion.
double ObservationFloor(const std::optional<Motion>& motion,
                        const FilterOptions& options);

// The distance from `point` to the segment from `a` to `b`.
double DistanceToSegment(double px, double py, double ax, double ay, double bx,
                         double by);

class TransitionModel {
 public:
  // INVALID_ARGUMENT for an edge with a state out of range or bad
  // probabilities. Self-edges and repeated edges are ignored.
  static absl::StatusOr<TransitionModel> Create(
      int states, const std::vector<std::pair<int, int>>& edges,
      const FilterOptions& options);
  // The same for a robot that moved as `motion` says since its last frame.
  static absl::StatusOr<TransitionModel> CreateForMotion(
      int states, const std::vector<std::pair<int, int>>& edges,
      const std::optional<Motion>& motion, const FilterOptions& options);
  // The transitions of a robot whose pose is known: as Create, with
  // `stay_probability_away_from_doors`, plus each door's pull towards
  // crossing it. A door naming a state out of range is INVALID_ARGUMENT.
  // `motion`, when known, sets the observation floor (ObservationFloor);
  // the doors' distances are the caller's to measure along the path.
  static absl::StatusOr<TransitionModel> CreateAtPose(
      int states, const std::vector<std::pair<int, int>>& edges,
      absl::Span<const DoorNearPose> doors, const FilterOptions& options,
      const std::optional<Motion>& motion = std::nullopt);

  int states() const { return states_; }
  // P(next place = j | place = i) over one piece of the motion.
  double operator()(int i, int j) const { return matrix_[i * states_ + j]; }
  // How many pieces the motion was cut into (T applies this many times).
  int repeats() const { return repeats_; }
  // The smallest weight an observation gives a place after this motion.
  double observation_floor() const { return observation_floor_; }
  // out(j) = sum_i belief(i) T^repeats(i, j).
  void Predict(absl::Span<const double> belief, std::vector<double>* out) const;

 private:
  static absl::StatusOr<TransitionModel> WithStay(
      int states, const std::vector<std::pair<int, int>>& edges, double stay,
      const FilterOptions& options);

  int states_ = 0;
  int repeats_ = 1;
  double observation_floor_ = 0;
  std::vector<double> matrix_;  // row-major
};

struct FilterStep {
  int place = -1;  // the filtered state
  double probability = 0;
  int disagreeing_frames = 0;
  bool lost = false;
};

class PlaceFilter {
 public:
  // A uniform belief over `states` places.
  explicit PlaceFilter(int states);

  // One frame. `observation` is the classifier's distribution over the
  // states; `pose_state` the state of the place the pose is in, when
  // known. A frame with no known pose place leaves the count of
  // disagreeing frames as it is. INVALID_ARGUMENT when the sizes differ.
  absl::StatusOr<FilterStep> Update(const TransitionModel& transitions,
                                    absl::Span<const double> observation,
                                    std::optional<int> pose_state,
                                    const FilterOptions& options);

  const std::vector<double>& belief() const { return belief_; }
  int disagreeing_frames() const { return disagreeing_; }

 private:
  std::vector<double> belief_;
  std::vector<double> predicted_;
  int disagreeing_ = 0;
};

}  // namespace hyselam::localization

#endif  // HYSELAM_SERVER_LOCALIZATION_PLACE_FILTER_H_
