#include "server/localization/place_filter.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"

namespace hyselam::localization {

absl::Status ValidateFilterOptions(const FilterOptions& options) {
  const double stay = options.stay_probability, jump = options.jump_probability;
  if (!(stay > 0 && stay < 1)) {
    return absl::InvalidArgumentError("stay_probability must be in (0, 1)");
  }
  if (!(jump >= 0 && jump < 1 - stay)) {
    return absl::InvalidArgumentError(
        "jump_probability must be in [0, 1 - stay_probability)");
  }
  const double away = options.stay_probability_away_from_doors;
  if (!(away > 0 && away < 1 && jump < 1 - away)) {
    return absl::InvalidArgumentError(
        "stay_probability_away_from_doors must be in (0, 1 - "
        "jump_probability)");
  }
  if (!(options.place_length_m > 0 && std::isfinite(options.place_length_m))) {
    return absl::InvalidArgumentError(
        "place_length_m must be a positive number of metres");
  }
  if (!(options.independent_frames_m > 0 &&
        std::isfinite(options.independent_frames_m))) {
    return absl::InvalidArgumentError(
        "independent_frames_m must be a positive number of metres");
  }
  if (!(options.assumed_speed_m_s > 0 &&
        std::isfinite(options.assumed_speed_m_s))) {
    return absl::InvalidArgumentError(
        "assumed_speed_m_s must be a positive speed");
  }
  if (!(options.door_crossing_probability >= 0 &&
        options.door_crossing_probability < 1)) {
    return absl::InvalidArgumentError(
        "door_crossing_probability must be in [0, 1)");
  }
  if (!(options.door_radius > 0 && std::isfinite(options.door_radius))) {
    return absl::InvalidArgumentError(
        "door_radius must be a positive number of metres");
  }
  if (!(options.observation_floor >= 0 && options.observation_floor < 1)) {
    return absl::InvalidArgumentError("observation_floor must be in [0, 1)");
  }
  if (options.lost_after_frames < 1) {
    return absl::InvalidArgumentError("lost_after_frames must be at least 1");
  }
  return absl::OkStatus();
}

std::vector<std::pair<int, int>> StateEdges(
    const std::vector<int>& state_of_node,
    const std::vector<std::pair<int, int>>& node_edges) {
  const int nodes = static_cast<int>(state_of_node.size());
  std::vector<std::vector<int>> adjacent(nodes);
  for (auto [a, b] : node_edges) {
    if (a < 0 || b < 0 || a >= nodes || b >= nodes || a == b) continue;
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::set<std::pair<int, int>> edges;
  for (int start = 0; start < nodes; ++start) {
    const int from = state_of_node[start];
    if (from < 0) continue;
    // Search through unknown places only; stop at the first state.
    std::vector<bool> seen(nodes, false);
    std::vector<int> stack = {start};
    seen[start] = true;
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      for (int next : adjacent[node]) {
        if (seen[next]) continue;
        seen[next] = true;
        const int to = state_of_node[next];
        if (to >= 0) {
          if (to != from)
            edges.insert({std::min(from, to), std::max(from, to)});
        } else {
          stack.push_back(next);
        }
      }
    }
  }
  return {edges.begin(), edges.end()};
}

namespace {

double MotionMetres(const Motion& motion, const FilterOptions& options) {
  const double metres = motion.metres.has_value()
                            ? *motion.metres
                            : motion.seconds * options.assumed_speed_m_s;
  return std::isfinite(metres) && metres > 0 ? metres : 0;
}

}  // namespace

double ObservationFloor(const std::optional<Motion>& motion,
                        const FilterOptions& options) {
  if (!motion.has_value()) return options.observation_floor;
  // Frames close together see nearly the same view, so their errors come
  // together: each is worth less (a higher floor). A metre or more apart
  // they are independent evidence, and the floor falls.
  constexpr double kLeastFloor = 0.05;
  return std::min(
      options.observation_floor,
      std::max(kLeastFloor, options.observation_floor *
                                std::exp(-MotionMetres(*motion, options) /
                                         options.independent_frames_m)));
}

double StayProbability(const std::optional<Motion>& motion,
                       const FilterOptions& options) {
  if (!motion.has_value()) return options.stay_probability;
  const double metres = MotionMetres(*motion, options);
  constexpr double kLeastStay = 0.05;
  return std::clamp(std::exp(-metres / options.place_length_m), kLeastStay,
                    options.stay_probability);
}

double DistanceToSegment(double px, double py, double ax, double ay, double bx,
                         double by) {
  const double dx = bx - ax, dy = by - ay;
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / length2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (ax + t * dx), py - (ay + t * dy));
}

absl::StatusOr<TransitionModel> TransitionModel::Create(
    int states, const std::vector<std::pair<int, int>>& edges,
    const FilterOptions& options) {
  return WithStay(states, edges, options.stay_probability, options);
}

absl::StatusOr<TransitionModel> TransitionModel::CreateForMotion(
    int states, const std::vector<std::pair<int, int>>& edges,
    const std::optional<Motion>& motion, const FilterOptions& options) {
  if (!motion.has_value()) return Create(states, edges, options);
  // A long way is walked in short pieces, so that the belief can go through
  // the corridor to the room across it in one frame (a one-step chain only
  // reaches neighbours).
  constexpr double kPieceMetres = 0.5;
  constexpr int kMostPieces = 16;
  const double metres = MotionMetres(*motion, options);
  const int pieces = std::clamp(
      static_cast<int>(std::ceil(metres / kPieceMetres)), 1, kMostPieces);
  Motion piece;
  piece.metres = metres / pieces;
  absl::StatusOr<TransitionModel> model =
      WithStay(states, edges, StayProbability(piece, options), options);
  if (model.ok()) {
    model->repeats_ = pieces;
    model->observation_floor_ = ObservationFloor(motion, options);
  }
  return model;
}

absl::StatusOr<TransitionModel> TransitionModel::CreateAtPose(
    int states, const std::vector<std::pair<int, int>>& edges,
    absl::Span<const DoorNearPose> doors, const FilterOptions& options,
    const std::optional<Motion>& motion) {
  absl::StatusOr<TransitionModel> model = WithStay(
      states, edges, options.stay_probability_away_from_doors, options);
  if (!model.ok()) return model;
  model->observation_floor_ = ObservationFloor(motion, options);
  if (states == 1) return model;
  // Each row gives at most half of its self-transition to the doors near
  // the pose, so that two doors side by side cannot empty it.
  std::vector<std::vector<std::pair<int, double>>> pulls(states);
  for (const DoorNearPose& door : doors) {
    if (door.state_a < 0 || door.state_b < 0 || door.state_a >= states ||
        door.state_b >= states) {
      return absl::InvalidArgumentError(
          absl::StrCat("door (", door.state_a, ", ", door.state_b,
                       ") names a place out of range"));
    }
    if (door.state_a == door.state_b || !std::isfinite(door.distance)) continue;
    const double z = door.distance / options.door_radius;
    const double pull =
        options.door_crossing_probability * std::exp(-0.5 * z * z);
    pulls[door.state_a].push_back({door.state_b, pull});
    pulls[door.state_b].push_back({door.state_a, pull});
  }
  for (int i = 0; i < states; ++i) {
    double* row = &model->matrix_[static_cast<size_t>(i) * states];
    double total = 0;
    for (auto [j, pull] : pulls[i]) total += pull;
    if (total <= 0) continue;
    const double scale = std::min(1.0, 0.5 * row[i] / total);
    for (auto [j, pull] : pulls[i]) {
      row[j] += scale * pull;
      row[i] -= scale * pull;
    }
  }
  return model;
}

absl::StatusOr<TransitionModel> TransitionModel::WithStay(
    int states, const std::vector<std::pair<int, int>>& edges, double stay,
    const FilterOptions& options) {
  if (absl::Status s = ValidateFilterOptions(options); !s.ok()) return s;
  if (states < 1)
    return absl::InvalidArgumentError("a filter needs at least one place");
  std::vector<std::set<int>> neighbours(states);
  for (auto [a, b] : edges) {
    if (a < 0 || b < 0 || a >= states || b >= states) {
      return absl::InvalidArgumentError(
          absl::StrCat("edge (", a, ", ", b, ") names a place out of range"));
    }
    if (a == b) continue;
    neighbours[a].insert(b);
    neighbours[b].insert(a);
  }
  TransitionModel model;
  model.states_ = states;
  model.observation_floor_ = options.observation_floor;
  model.matrix_.assign(static_cast<size_t>(states) * states, 0.0);
  if (states == 1) {
    model.matrix_[0] = 1;
    return model;
  }
  for (int i = 0; i < states; ++i) {
    double* row = &model.matrix_[static_cast<size_t>(i) * states];
    const int degree = static_cast<int>(neighbours[i].size());
    const int others = states - 1 - degree;
    const double jump =
        degree == 0 ? 1 - stay : (others > 0 ? options.jump_probability : 0.0);
    for (int j = 0; j < states; ++j) {
      if (j == i)
        row[j] = stay;
      else if (neighbours[i].count(j) > 0)
        row[j] = (1 - stay - jump) / degree;
      else
        row[j] = jump / others;
    }
  }
  return model;
}

void TransitionModel::Predict(absl::Span<const double> belief,
                              std::vector<double>* out) const {
  std::vector<double> from(belief.begin(), belief.end());
  for (int repeat = 0; repeat < repeats_; ++repeat) {
    out->assign(states_, 0.0);
    for (int i = 0; i < states_; ++i) {
      const double b = from[i];
      if (b == 0) continue;
      const double* row = &matrix_[static_cast<size_t>(i) * states_];
      for (int j = 0; j < states_; ++j) (*out)[j] += b * row[j];
    }
    if (repeat + 1 < repeats_) from = *out;
  }
}

PlaceFilter::PlaceFilter(int states)
    : belief_(std::max(states, 1), 1.0 / std::max(states, 1)) {}

absl::StatusOr<FilterStep> PlaceFilter::Update(
    const TransitionModel& transitions, absl::Span<const double> observation,
    std::optional<int> pose_state, const FilterOptions& options) {
  const int n = static_cast<int>(belief_.size());
  if (transitions.states() != n || static_cast<int>(observation.size()) != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the filter has ", n, " places; the transitions have ",
        transitions.states(), " and the observation ", observation.size()));
  }
  transitions.Predict(belief_, &predicted_);
  double total = 0;
  for (int j = 0; j < n; ++j) {
    const double o = observation[j];
    const double weight =
        std::isfinite(o) ? std::max(o, transitions.observation_floor()) : 0.0;
    predicted_[j] *= weight;
    total += predicted_[j];
  }
  if (total > 0 && std::isfinite(total)) {
    for (int j = 0; j < n; ++j) belief_[j] = predicted_[j] / total;
  } else {
    // Nothing left to believe (an all-zero observation with no floor):
    // start again from a uniform belief.
    std::fill(belief_.begin(), belief_.end(), 1.0 / n);
  }
  FilterStep step;
  step.place = static_cast<int>(
      std::max_element(belief_.begin(), belief_.end()) - belief_.begin());
  step.probability = belief_[step.place];
  if (pose_state.has_value() && *pose_state >= 0 && *pose_state < n) {
    disagreeing_ = *pose_state == step.place ? 0 : disagreeing_ + 1;
  }
  step.disagreeing_frames = disagreeing_;
  step.lost = disagreeing_ >= options.lost_after_frames;
  return step;
}

}  // namespace hyselam::localization
