#include "server/core/localization_registry.h"

#include "absl/strings/str_cat.h"
#include "server/common/status_macros.h"
#include "server/localization/options.h"

namespace hyselam::core {

LoadedClassifier::LoadedClassifier(v1::ClassifierInfo info_in,
                                   localization::PlaceClassifier classifier_in,
                                   uint64_t generation_in)
    : info(std::move(info_in)),
      classifier(std::move(classifier_in)),
      extractor(classifier.descriptor()),
      generation(generation_in) {}

absl::StatusOr<std::unique_ptr<LocalizationRegistry>>
LocalizationRegistry::Create(storage::Store* store,
                             const config::LocalizationOptions& options) {
  RETURN_IF_ERROR(localization::ValidateLocalizationOptions(options));
  ASSIGN_OR_RETURN(localization::DescriptorOptions descriptor,
                   localization::DescriptorOptionsFrom(options));
  std::unique_ptr<LocalizationRegistry> registry(
      new LocalizationRegistry(store, options, descriptor));
  ASSIGN_OR_RETURN(registry->train_options_,
                   localization::TrainOptionsFrom(options));
  ASSIGN_OR_RETURN(registry->filter_options_,
                   localization::FilterOptionsFrom(options));
  return registry;
}

LocalizationRegistry::LocalizationRegistry(
    storage::Store* store, config::LocalizationOptions options,
    const localization::DescriptorOptions& descriptor)
    : store_(store), options_(std::move(options)), extractor_(descriptor) {}

absl::StatusOr<ClassifierPtr> LocalizationRegistry::Classifier(
    const std::string& map_id) {
  {
    absl::MutexLock lock(&mutex_);
    auto it = classifiers_.find(map_id);
    if (it != classifiers_.end()) return it->second;
  }
  // Loaded outside the lock: reading a large model takes a while. Two
  // callers may both load it; the first to finish is kept.
  ASSIGN_OR_RETURN(auto stored, store_->LoadClassifier(map_id));
  ASSIGN_OR_RETURN(localization::PlaceClassifier classifier,
                   localization::PlaceClassifier::Deserialize(stored.second));
  absl::MutexLock lock(&mutex_);
  auto [it, inserted] = classifiers_.emplace(map_id, nullptr);
  if (inserted) {
    it->second = std::make_shared<const LoadedClassifier>(
        std::move(stored.first), std::move(classifier), next_generation_++);
  }
  return it->second;
}

absl::StatusOr<ClassifierPtr> LocalizationRegistry::StoreAndPublish(
    const std::string& map_id, v1::ClassifierInfo info,
    localization::PlaceClassifier classifier) {
  RETURN_IF_ERROR(store_->PutClassifier(map_id, info, classifier.Serialize()));
  return Publish(map_id, std::move(info), std::move(classifier));
}

absl::Status LocalizationRegistry::AddSignature(const std::string& map_id,
                                                const v1::VisualSignature& signature) {
  return store_->AddSignature(map_id, signature);
}

absl::StatusOr<std::vector<v1::VisualSignature>> LocalizationRegistry::ListSignatures(
    const std::string& map_id, bool with_images) const {
  return store_->ListSignatures(map_id, with_images);
}

ClassifierPtr LocalizationRegistry::Publish(
    const std::string& map_id, v1::ClassifierInfo info,
    localization::PlaceClassifier classifier) {
  absl::MutexLock lock(&mutex_);
  auto loaded = std::make_shared<const LoadedClassifier>(
      std::move(info), std::move(classifier), next_generation_++);
  classifiers_[map_id] = loaded;
  return loaded;
}

void LocalizationRegistry::ForgetMap(const std::string& map_id) {
  absl::MutexLock lock(&mutex_);
  classifiers_.erase(map_id);
  const std::string suffix = "\n" + map_id;
  for (auto it = filters_.begin(); it != filters_.end();) {
    const std::string& key = it->first;
    const bool on_map =
        key.size() >= suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
    it = on_map ? filters_.erase(it) : std::next(it);
  }
}

std::unique_lock<std::mutex> LocalizationRegistry::LockTraining(
    const std::string& map_id) {
  std::shared_ptr<std::mutex> map_mutex;
  {
    absl::MutexLock lock(&mutex_);
    auto& slot = training_[map_id];
    if (slot == nullptr) slot = std::make_shared<std::mutex>();
    map_mutex = slot;
  }
  // The registry keeps the mutex alive: entries are never erased.
  return std::unique_lock<std::mutex>(*map_mutex);
}

absl::StatusOr<localization::FilterStep> LocalizationRegistry::StepFilter(
    const std::string& robot_id, const std::string& map_id, uint64_t generation,
    double seconds, const std::optional<Vec2>& position,
    const TransitionsFor& transitions_for, absl::Span<const double> observation,
    std::optional<int> pose_state) {
  std::shared_ptr<FilterEntry> entry;
  {
    absl::MutexLock lock(&mutex_);
    auto& slot = filters_[absl::StrCat(robot_id, "\n", map_id)];
    if (slot == nullptr) slot = std::make_shared<FilterEntry>();
    entry = slot;
  }
  absl::MutexLock lock(&entry->mutex);
  const int states = static_cast<int>(observation.size());
  if (!entry->filter.has_value() || entry->generation != generation ||
      static_cast<int>(entry->filter->belief().size()) != states) {
    entry->filter.emplace(states);
    entry->generation = generation;
    entry->seconds.reset();
    entry->position.reset();
  }
  std::optional<localization::Motion> motion;
  if (entry->seconds.has_value()) {
    motion.emplace();
    // A frame older than the last one moved nothing.
    motion->seconds = std::max(0.0, seconds - *entry->seconds);
    if (position.has_value() && entry->position.has_value()) {
      motion->metres = std::hypot(position->x - entry->position->x,
                                  position->y - entry->position->y);
    }
  }
  ASSIGN_OR_RETURN(localization::TransitionModel transitions,
                   transitions_for(motion, entry->position));
  ASSIGN_OR_RETURN(localization::FilterStep step,
                   entry->filter->Update(transitions, observation, pose_state,
                                         filter_options_));
  entry->seconds = std::max(seconds, entry->seconds.value_or(seconds));
  entry->position = position;
  return step;
}

}  // namespace hyselam::core
