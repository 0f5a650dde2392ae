// SeLoViS state of the server: the trained classifier of each map (loaded
// from the store once, replaced when the map is retrained) and the Markov
// filter of each robot on each map.
//
// Thread-safety: all methods are thread-safe. Classifiers are immutable and
// shared; frames of one robot on one map are serialised by that filter's
// lock, different robots update in parallel.
#ifndef HYSELAM_SERVER_CORE_LOCALIZATION_REGISTRY_H_
#define HYSELAM_SERVER_CORE_LOCALIZATION_REGISTRY_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "hyselam/config/options.pb.h"
#include "hyselam/v1/localization_service.pb.h"
#include "server/common/geometry.h"
#include "server/localization/classifier.h"
#include "server/localization/descriptor.h"
#include "server/localization/place_filter.h"
#include "storage/store.h"

namespace hyselam::core {

struct LoadedClassifier {
  LoadedClassifier(v1::ClassifierInfo info,
                   localization::PlaceClassifier classifier,
                   uint64_t generation);

  v1::ClassifierInfo info;
  localization::PlaceClassifier classifier;
  // The descriptor the classifier was trained on.
  localization::DescriptorExtractor extractor;
  // Distinct for every classifier the registry holds: a filter made for
  // another generation starts again.
  uint64_t generation;
};
using ClassifierPtr = std::shared_ptr<const LoadedClassifier>;

class LocalizationRegistry {
 public:
  // INVALID_ARGUMENT for options the engine refuses. REQUIRES: `store`
  // outlives the registry; `options` has its defaults.
  static absl::StatusOr<std::unique_ptr<LocalizationRegistry>> Create(
      storage::Store* store, const config::LocalizationOptions& options);

  const config::LocalizationOptions& options() const { return options_; }
  // The configured descriptor, for new signatures.
  const localization::DescriptorExtractor& extractor() const {
    return extractor_;
  }
  const localization::TrainOptions& train_options() const {
    return train_options_;
  }
  const localization::FilterOptions& filter_options() const {
    return filter_options_;
  }

  // The map's classifier, loaded from the store the first time. NOT_FOUND
  // when the map has none; INVALID_ARGUMENT when the stored model cannot be
  // read.
  absl::StatusOr<ClassifierPtr> Classifier(const std::string& map_id);
  // Stores a trained classifier and makes it the map's current one; on a
  // store error the one in use stays.
  absl::StatusOr<ClassifierPtr> StoreAndPublish(const std::string& map_id,
                                                v1::ClassifierInfo info,
                                                localization::PlaceClassifier classifier);
  // A new camera view of a place, and the map's views (without their
  // images unless `with_images`), in the store.
  absl::Status AddSignature(const std::string& map_id, const v1::VisualSignature& signature);
  absl::StatusOr<std::vector<v1::VisualSignature>> ListSignatures(const std::string& map_id,
                                                                  bool with_images) const;
  // Drops what the registry holds for a deleted map.
  void ForgetMap(const std::string& map_id);

  // Held while a map trains: one training per map at a time.
  std::unique_lock<std::mutex> LockTraining(const std::string& map_id);

  // One frame of the robot's filter on the map: `observation` over
  // `transitions.states()` places, `pose_state` the state of the place its
  // pose is in, when known. The filter starts from a uniform belief when
  // the robot has none yet, or one made for another generation or number
  // of places.
  //
  // The transitions depend on what the robot did since its previous frame
  // on this map: `transitions_for` gets the motion (seconds between the
  // frames' times, and metres between their positions when both are known;
  // none on the first frame) and the previous position, and returns the
  // model for this frame. `seconds` is the frame's time, `position` the
  // robot's pose when known.
  using TransitionsFor =
      std::function<absl::StatusOr<localization::TransitionModel>(
          const std::optional<localization::Motion>& motion,
          const std::optional<Vec2>& previous)>;
  absl::StatusOr<localization::FilterStep> StepFilter(
      const std::string& robot_id, const std::string& map_id,
      uint64_t generation, double seconds, const std::optional<Vec2>& position,
      const TransitionsFor& transitions_for,
      absl::Span<const double> observation, std::optional<int> pose_state);

 private:
  struct FilterEntry {
    absl::Mutex mutex;
    uint64_t generation ABSL_GUARDED_BY(mutex) = 0;
    std::optional<localization::PlaceFilter> filter ABSL_GUARDED_BY(mutex);
    // The previous frame's time and the robot's position then.
    std::optional<double> seconds ABSL_GUARDED_BY(mutex);
    std::optional<Vec2> position ABSL_GUARDED_BY(mutex);
  };

  LocalizationRegistry(storage::Store* store,
                       config::LocalizationOptions options,
                       const localization::DescriptorOptions& descriptor);

  // Makes a classifier just stored the map's current one.
  ClassifierPtr Publish(const std::string& map_id, v1::ClassifierInfo info,
                        localization::PlaceClassifier classifier);

  storage::Store* const store_;
  const config::LocalizationOptions options_;
  const localization::DescriptorExtractor extractor_;
  localization::TrainOptions train_options_;
  localization::FilterOptions filter_options_;

  absl::Mutex mutex_;
  uint64_t next_generation_ ABSL_GUARDED_BY(mutex_) = 1;
  std::map<std::string, ClassifierPtr> classifiers_ ABSL_GUARDED_BY(mutex_);
  // One lock per map, handed to the trainer as a std::unique_lock (a lock
  // that leaves the registry is beyond the analysis: kept a std::mutex).
  std::map<std::string, std::shared_ptr<std::mutex>> training_ ABSL_GUARDED_BY(mutex_);
  // Key: robot id, '\n', map id.
  std::map<std::string, std::shared_ptr<FilterEntry>> filters_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_LOCALIZATION_REGISTRY_H_
