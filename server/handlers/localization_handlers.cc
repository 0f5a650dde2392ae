#include "server/handlers/localization_handlers.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/common/geometry.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/common/time_util.h"
#include "server/imaging/image_decode.h"
#include "server/localization/options.h"

namespace hyselam::handlers {
namespace {

using core::ClassifierPtr;
using core::SnapshotPtr;

// FNV-1a over what a signature holds: the same signatures split the same way
// into training and hold-out on every run (their ids are random).
uint64_t StableHash(absl::string_view text) {
  uint64_t hash = 1469598103934665603ull;
  for (char c : text) {
    hash ^= static_cast<uint8_t>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

uint64_t SampleKey(const std::vector<float>& features) {
  return StableHash(absl::string_view(reinterpret_cast<const char*>(features.data()),
                                      features.size() * sizeof(float)));
}

std::string PlaceName(const v1::Place& place) {
  return place.words().empty() ? std::string() : map::DisplayName(place);
}

std::string PlaceLabel(const map::MapSnapshot& snapshot, const std::string& place_id) {
  const v1::Place* place = snapshot.FindPlace(place_id);
  if (place == nullptr) return place_id;
  const std::string name = PlaceName(*place);
  return name.empty() ? place_id : absl::StrCat(name, " (", place_id, ")");
}

absl::StatusOr<cv::Mat> DecodeImage(ServerContext& context, const std::string& bytes) {
  return imaging::DecodeColourImage(bytes, context.localization->options().max_pixels());
}

absl::Status NoClassifier(const map::MapSnapshot& snapshot) {
  const std::string& name = snapshot.info().name();
  return absl::FailedPreconditionError(absl::StrCat(
      "map ", name, " has no trained classifier: add signatures and run `hyselam train ",
      name, "` first"));
}

v1::TrainProgress Progress(const std::string& stage, double percent) {
  v1::TrainProgress progress;
  progress.set_stage(stage);
  progress.set_percent(percent);
  return progress;
}

}  // namespace

absl::StatusOr<v1::AddSignatureResponse> HandleAddSignature(
    ServerContext& context, const v1::AddSignatureRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  const v1::Pose2D& pose = request.pose();
  RETURN_IF_ERROR(ValidateFinite({pose.x(), pose.y(), pose.yaw()}, "the pose (x, y, yaw)"));
  std::string robot_id;
  if (!request.robot().empty()) {
    ASSIGN_OR_RETURN(v1::Robot robot, context.robots->Resolve(request.robot()));
    robot_id = robot.id();
  }
  const v1::Place* place = snapshot->PlaceAt({pose.x(), pose.y()});
  if (place == nullptr) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the pose (", pose.x(), ", ", pose.y(), ") is in no place of map ",
        snapshot->info().name(), ": a signature is stored on the place it was taken in"));
  }
  ASSIGN_OR_RETURN(cv::Mat image, DecodeImage(context, request.image()));
  const localization::DescriptorExtractor& extractor = context.localization->extractor();
  ASSIGN_OR_RETURN(std::vector<float> features,
                   extractor.Compute(image, NormalizeAngle(pose.yaw())));

  v1::VisualSignature signature;
  signature.set_id(NewId(kSignatureIdPrefix));
  signature.set_place_id(place->id());
  *signature.mutable_pose() = pose;
  signature.mutable_pose()->set_yaw(NormalizeAngle(pose.yaw()));
  *signature.mutable_taken() = NowTimestamp();
  signature.set_robot_id(robot_id);
  signature.set_descriptor_kind(localization::DescriptorName(extractor.options()));
  signature.mutable_features()->Assign(features.begin(), features.end());
  if (request.keep_image()) {
    signature.set_has_image(true);
    signature.set_image(request.image());
  }
  RETURN_IF_ERROR(context.localization->AddSignature(snapshot->id(), signature));
  v1::AddSignatureResponse response;
  signature.clear_image();
  *response.mutable_signature() = std::move(signature);
  return response;
}

absl::StatusOr<v1::ClassifierInfo> HandleTrain(ServerContext& context,
                                               const v1::TrainRequest& request,
                                               const TrainProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  core::LocalizationRegistry& registry = *context.localization;
  localization::TrainOptions options = registry.train_options();
  if (!request.kernel().empty()) {
    ASSIGN_OR_RETURN(options.kernel, localization::ParseKernel(request.kernel()));
  }
  const std::string& map_id = snapshot->id();
  std::unique_lock<std::mutex> training = registry.LockTraining(map_id);

  progress(Progress("loading signatures", 1));
  ASSIGN_OR_RETURN(std::vector<v1::VisualSignature> signatures,
                   registry.ListSignatures(map_id, /*with_images=*/false));
  const localization::DescriptorExtractor& extractor = registry.extractor();
  const std::string kind = localization::DescriptorName(extractor.options());
  std::vector<localization::Sample> samples;
  std::set<std::string> stale;  // another descriptor: recomputed from the image
  int unusable = 0;
  for (v1::VisualSignature& signature : signatures) {
    if (snapshot->FindPlace(signature.place_id()) == nullptr) {
      ++unusable;
    } else if (signature.descriptor_kind() != kind ||
               signature.features_size() != extractor.size()) {
      if (signature.has_image()) stale.insert(signature.id());
      else ++unusable;
    } else {
      std::vector<float> features(signature.features().begin(), signature.features().end());
      const uint64_t key = SampleKey(features);
      samples.push_back({signature.place_id(), std::move(features), key});
    }
  }
  if (!stale.empty()) {
    progress(Progress("recomputing descriptors", 3));
    ASSIGN_OR_RETURN(signatures, registry.ListSignatures(map_id, /*with_images=*/true));
    for (const v1::VisualSignature& signature : signatures) {
      if (stale.count(signature.id()) == 0) continue;
      absl::StatusOr<cv::Mat> image =
          imaging::DecodeColourImage(signature.image(), registry.options().max_pixels());
      absl::StatusOr<std::vector<float>> features =
          image.ok() ? extractor.Compute(*image, signature.pose().yaw())
                     : absl::StatusOr<std::vector<float>>(image.status());
      if (!features.ok()) {
        ++unusable;
        continue;
      }
      const uint64_t key = SampleKey(*features);
      samples.push_back({signature.place_id(), *std::move(features), key});
    }
  }
  signatures.clear();

  localization::TrainReport report;
  absl::StatusOr<localization::PlaceClassifier> classifier = localization::PlaceClassifier::Train(
      samples, extractor.options(), options,
      [&](const std::string& stage, double fraction) {
        progress(Progress(stage, 5 + 85 * fraction));
      },
      &report);
  if (absl::IsFailedPrecondition(classifier.status())) {
    // Say which places have how many, so the user knows what to add.
    std::map<std::string, int> counts;
    for (const localization::Sample& sample : samples) ++counts[sample.label];
    std::vector<std::string> parts;
    for (const auto& [place_id, count] : counts) {
      parts.push_back(absl::StrCat(PlaceLabel(*snapshot, place_id), ": ", count));
    }
    return absl::FailedPreconditionError(absl::StrCat(
        classifier.status().message(), " (signatures per place: ",
        parts.empty() ? "none" : absl::StrJoin(parts, ", "), ")"));
  }
  RETURN_IF_ERROR(classifier.status());

  v1::ClassifierInfo info;
  info.set_map_id(map_id);
  info.set_descriptor_kind(kind);
  info.set_kernel(localization::KernelName(options.kernel));
  info.set_classes(static_cast<int>(report.classes.size()));
  info.set_samples(report.samples);
  info.set_holdout_accuracy(report.holdout_accuracy);
  info.set_brier_score(report.brier_score);
  info.set_expected_calibration_error(report.expected_calibration_error);
  info.set_trained_at_version(snapshot->version());
  for (const localization::ClassReport& c : report.classes) {
    v1::ClassifierPlace* place = info.add_places();
    place->set_place_id(c.label);
    if (const v1::Place* p = snapshot->FindPlace(c.label)) place->set_name(PlaceName(*p));
    place->set_signatures(c.samples);
    place->set_holdout(c.holdout);
    place->set_holdout_accuracy(c.holdout_accuracy);
  }
  for (const auto& [label, count] : report.skipped) {
    info.add_skipped_places(label);
    v1::ClassifierPlace* place = info.add_places();
    place->set_place_id(label);
    if (const v1::Place* p = snapshot->FindPlace(label)) place->set_name(PlaceName(*p));
    place->set_signatures(count);
    place->set_skipped(true);
  }
  info.set_unusable_signatures(unusable);
  info.set_holdout_samples(report.holdout_samples);
  info.set_cross_validation_accuracy(report.cross_validation_accuracy);
  info.set_svm_c(report.c);
  info.set_rbf_gamma(report.gamma);
  info.set_support_vectors(classifier->support_vectors());
  *info.mutable_trained() = NowTimestamp();

  progress(Progress("storing", 95));
  info.set_training_seconds(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  RETURN_IF_ERROR(registry.StoreAndPublish(map_id, info, *std::move(classifier)).status());
  progress(Progress("done", 100));
  return info;
}

absl::StatusOr<v1::ClassifyResponse> HandleClassify(ServerContext& context,
                                                    const v1::ClassifyRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  std::optional<v1::Robot> robot;
  if (!request.robot().empty()) {
    ASSIGN_OR_RETURN(robot, context.robots->Resolve(request.robot()));
  }
  if (request.has_taken() &&
      (request.taken().nanos() < 0 || request.taken().nanos() >= 1'000'000'000 ||
       request.taken().seconds() < 0 || request.taken().seconds() > 253'402'300'799)) {
    return absl::InvalidArgumentError(
        "taken must be a valid timestamp (seconds since 1970 up to year 9999, nanos in "
        "[0, 1e9))");
  }
  // Bad bytes are INVALID_ARGUMENT whatever the map's state.
  RETURN_IF_ERROR(imaging::CheckImageHeader(request.image(),
                                            context.localization->options().max_pixels())
                      .status());
  absl::StatusOr<ClassifierPtr> loaded = context.localization->Classifier(snapshot->id());
  if (absl::IsNotFound(loaded.status())) return NoClassifier(*snapshot);
  RETURN_IF_ERROR(loaded.status());
  const core::LoadedClassifier& model = **loaded;
  ASSIGN_OR_RETURN(cv::Mat image, DecodeImage(context, request.image()));

  std::optional<v1::RobotPose> pose;
  if (robot.has_value()) pose = context.robots->LastPose(robot->id(), *snapshot);
  std::optional<double> yaw;
  if (request.has_yaw()) {
    RETURN_IF_ERROR(ValidateFinite({request.yaw()}, "the yaw"));
    yaw = request.yaw();
  } else if (pose.has_value()) {
    yaw = pose->pose().yaw();
  }
  if (model.extractor.options().heading_weight > 0 && !yaw.has_value()) {
    return absl::InvalidArgumentError(
        "this map's classifier uses the camera's heading: give the yaw (or a robot with "
        "a pose)");
  }
  ASSIGN_OR_RETURN(std::vector<float> features, model.extractor.Compute(image, yaw));
  ASSIGN_OR_RETURN(std::vector<double> probabilities,
                   model.classifier.Probabilities(features));

  // Classes whose place is still on the map are the filter's states.
  const std::vector<std::string>& labels = model.classifier.labels();
  std::vector<int> classes;
  double total = 0;
  for (size_t k = 0; k < labels.size(); ++k) {
    if (snapshot->FindPlace(labels[k]) == nullptr) continue;
    classes.push_back(static_cast<int>(k));
    total += probabilities[k];
  }
  if (classes.empty() || !(total > 0)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "none of the places map ", snapshot->info().name(),
        "'s classifier knows are on the map any more: run `hyselam train ",
        snapshot->info().name(), "` again"));
  }
  std::vector<double> observation;
  for (int k : classes) observation.push_back(probabilities[k] / total);

  v1::ClassifyResponse response;
  std::vector<int> order(classes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return observation[a] > observation[b]; });
  for (int i : order) {
    const v1::Place& place = *snapshot->FindPlace(labels[classes[i]]);
    v1::PlaceProbability* ranked = response.add_ranked();
    ranked->set_place_id(place.id());
    ranked->set_name(PlaceName(place));
    ranked->set_probability(observation[i]);
  }
  if (!robot.has_value()) return response;

  // The filter's graph: every place of the map, the states among them.
  std::map<std::string, int> node_of_place;
  for (const auto& [id, place] : snapshot->places()) {
    node_of_place.emplace(id, static_cast<int>(node_of_place.size()));
  }
  std::vector<int> state_of_node(node_of_place.size(), -1);
  for (size_t s = 0; s < classes.size(); ++s) {
    state_of_node[node_of_place.at(labels[classes[s]])] = static_cast<int>(s);
  }
  std::vector<std::pair<int, int>> node_edges;
  // With a pose, the doors between two known places.
  struct Door {
    int state_a, state_b;
    Vec2 center;
  };
  std::vector<Door> doors;
  for (const auto& [id, connection] : snapshot->connections()) {
    auto a = node_of_place.find(connection.place_a());
    auto b = node_of_place.find(connection.place_b());
    if (a == node_of_place.end() || b == node_of_place.end()) continue;
    node_edges.emplace_back(a->second, b->second);
    const int state_a = state_of_node[a->second], state_b = state_of_node[b->second];
    if (pose.has_value() && connection.has_door() && state_a >= 0 && state_b >= 0) {
      const v1::Point3& center = connection.door().center();
      doors.push_back({state_a, state_b, {center.x(), center.y()}});
    }
  }
  const std::vector<std::pair<int, int>> edges =
      localization::StateEdges(state_of_node, node_edges);
  const int states = static_cast<int>(classes.size());
  const localization::FilterOptions& filter_options = context.localization->filter_options();
  std::optional<Vec2> position;
  if (pose.has_value()) position = Vec2{pose->pose().x(), pose->pose().y()};
  // Without a pose the filter moves by the time since the robot's previous
  // frame; with one, a door counts by its distance to the path walked since.
  auto transitions_for = [&](const std::optional<localization::Motion>& motion,
                             const std::optional<Vec2>& previous)
      -> absl::StatusOr<localization::TransitionModel> {
    if (!position.has_value()) {
      return localization::TransitionModel::CreateForMotion(states, edges, motion,
                                                            filter_options);
    }
    const Vec2 from = previous.value_or(*position);
    std::vector<localization::DoorNearPose> near;
    for (const Door& door : doors) {
      near.push_back({door.state_a, door.state_b,
                      localization::DistanceToSegment(door.center.x, door.center.y, from.x, from.y,
                                                      position->x, position->y)});
    }
    return localization::TransitionModel::CreateAtPose(states, edges, near, filter_options,
                                                       motion);
  };
  const double taken_seconds =
      1e-9 * static_cast<double>(request.has_taken() ? TimestampToNanos(request.taken())
                                                     : NowNanos());
  std::optional<int> pose_state;
  std::string pose_place;
  if (pose.has_value() && !pose->place_id().empty()) {
    pose_place = pose->place_id();
    auto node = node_of_place.find(pose_place);
    if (node != node_of_place.end() && state_of_node[node->second] >= 0) {
      pose_state = state_of_node[node->second];
    }
  }
  ASSIGN_OR_RETURN(localization::FilterStep step,
                   context.localization->StepFilter(
                       robot->id(), snapshot->id(), model.generation,
                       taken_seconds, position,
                       transitions_for, observation, pose_state));
  const v1::Place& believed = *snapshot->FindPlace(labels[classes[step.place]]);
  v1::Belief* belief = response.mutable_belief();
  belief->set_place_id(believed.id());
  belief->set_name(PlaceName(believed));
  belief->set_probability(step.probability);
  belief->set_pose_place_id(pose_place);
  belief->set_lost(step.lost);
  belief->set_disagreeing_frames(step.disagreeing_frames);
  return response;
}

absl::StatusOr<v1::GetClassifierResponse> HandleGetClassifier(
    ServerContext& context, const v1::GetClassifierRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  absl::StatusOr<ClassifierPtr> loaded = context.localization->Classifier(snapshot->id());
  if (absl::IsNotFound(loaded.status())) {
    return absl::NotFoundError(absl::StrCat(
        "map ", snapshot->info().name(), " has no trained classifier: run `hyselam train ",
        snapshot->info().name(), "`"));
  }
  RETURN_IF_ERROR(loaded.status());
  v1::GetClassifierResponse response;
  *response.mutable_info() = (*loaded)->info;
  return response;
}

}  // namespace hyselam::handlers
