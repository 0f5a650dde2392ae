#include "server/core/event_hub.h"

#include <set>

#include "absl/time/time.h"
#include "server/common/ids.h"

namespace hyselam::core {

std::optional<v1::WatchResponse> EventHub::Subscription::Next(int timeout_ms) {
  absl::MutexLock lock(&mutex_);
  const absl::Time deadline = absl::Now() + absl::Milliseconds(timeout_ms);
  while (queue_.empty() && !dropped_) {
    if (ready_.WaitWithDeadline(&mutex_, deadline)) break;  // timed out
  }
  if (dropped_ || queue_.empty()) return std::nullopt;
  v1::WatchResponse event = std::move(queue_.front());
  queue_.pop_front();
  return event;
}

bool EventHub::Subscription::dropped() const {
  absl::MutexLock lock(&mutex_);
  return dropped_;
}

EventHub::EventHub(size_t capacity) : capacity_(capacity) {}

void EventHub::Attach(MapRegistry* maps, RobotRegistry* robots) {
  maps->AddListener(
      [this](const SnapshotPtr& snapshot, const v1::MapDelta& delta) { OnDelta(snapshot, delta); });
  robots->AddPoseListener(
      [this](const SnapshotPtr& snapshot, const PoseOutcome& outcome) { OnPose(snapshot, outcome); });
}

std::shared_ptr<EventHub::Subscription> EventHub::Subscribe(const std::string& map_id,
                                                            bool include_poses) {
  auto subscription = std::make_shared<Subscription>();
  subscription->map_id_ = map_id;
  subscription->include_poses_ = include_poses;
  subscription->capacity_ = capacity_;
  absl::MutexLock lock(&mutex_);
  watchers_.emplace(map_id, subscription);
  return subscription;
}

void EventHub::Unsubscribe(const std::shared_ptr<Subscription>& subscription) {
  absl::MutexLock lock(&mutex_);
  auto [begin, end] = watchers_.equal_range(subscription->map_id_);
  for (auto it = begin; it != end; ++it) {
    if (it->second == subscription) {
      watchers_.erase(it);
      return;
    }
  }
}

std::vector<v1::AskForName> EventHub::OpenAsks(const std::string& map_id) const {
  absl::MutexLock lock(&mutex_);
  std::vector<v1::AskForName> open;
  auto it = asks_.find(map_id);
  if (it == asks_.end()) return open;
  for (const auto& [robot, ask] : it->second) open.push_back(ask);
  return open;
}

size_t EventHub::WatcherCount(const std::string& map_id) const {
  absl::MutexLock lock(&mutex_);
  return watchers_.count(map_id);
}

size_t EventHub::TotalWatchers() const {
  absl::MutexLock lock(&mutex_);
  return watchers_.size();
}

void EventHub::Publish(const std::string& map_id, const v1::WatchResponse& event, bool is_pose) {
  auto [begin, end] = watchers_.equal_range(map_id);
  for (auto it = begin; it != end; ++it) {
    Subscription& watcher = *it->second;
    if (is_pose && !watcher.include_poses_) continue;
    {
      absl::MutexLock lock(&watcher.mutex_);
      if (watcher.dropped_) continue;
      if (watcher.queue_.size() >= watcher.capacity_) {
        // It stopped reading: drop it rather than wait or grow.
        watcher.dropped_ = true;
        watcher.queue_.clear();
      } else {
        watcher.queue_.push_back(event);
      }
    }
    watcher.ready_.Signal();
  }
}

void EventHub::OnDelta(const SnapshotPtr& snapshot, const v1::MapDelta& delta) {
  const std::string& map_id = snapshot->id();
  absl::MutexLock lock(&mutex_);
  v1::WatchResponse event;
  *event.mutable_delta() = delta;
  Publish(map_id, event, /*is_pose=*/false);

  // Asks about places that now have a name, or are gone, are withdrawn.
  auto asks = asks_.find(map_id);
  if (asks == asks_.end()) return;
  std::set<std::string> removed(delta.places_removed().begin(), delta.places_removed().end());
  for (auto it = asks->second.begin(); it != asks->second.end();) {
    const std::string& place_id = it->second.place_id();
    const v1::Place* place = snapshot->FindPlace(place_id);
    std::string reason;
    if (removed.count(place_id) || place == nullptr) {
      reason = "the place was removed";
    } else if (!place->words().empty()) {
      reason = "the place has a name now";
    }
    if (reason.empty()) {
      ++it;
      continue;
    }
    v1::WatchResponse cancel;
    *cancel.mutable_ask_for_name() = it->second;
    cancel.mutable_ask_for_name()->set_cancelled(true);
    cancel.mutable_ask_for_name()->set_reason(reason);
    Publish(map_id, cancel, /*is_pose=*/false);
    it = asks->second.erase(it);
  }
}

void EventHub::OnPose(const SnapshotPtr& snapshot, const PoseOutcome& outcome) {
  const std::string& map_id = snapshot->id();
  const std::string& robot_id = outcome.pose.robot_id();
  absl::MutexLock lock(&mutex_);
  v1::WatchResponse pose;
  *pose.mutable_pose() = outcome.pose;
  Publish(map_id, pose, /*is_pose=*/true);

  auto& asks = asks_[map_id];
  auto open = asks.find(robot_id);
  const std::string now_in = outcome.place.has_value() ? outcome.place->id() : "";
  if (open != asks.end() && open->second.place_id() != now_in) {
    v1::WatchResponse cancel;
    *cancel.mutable_ask_for_name() = open->second;
    cancel.mutable_ask_for_name()->set_cancelled(true);
    cancel.mutable_ask_for_name()->set_reason("the robot left the place");
    Publish(map_id, cancel, /*is_pose=*/false);
    asks.erase(open);
  }
  // Once per entry into a place nobody has named.
  if (outcome.entered && outcome.place.has_value() && outcome.place->words().empty()) {
    v1::AskForName ask;
    ask.set_event_id(NewId(kEventIdPrefix));
    ask.set_map_id(map_id);
    ask.set_place_id(outcome.place->id());
    ask.set_robot_id(robot_id);
    asks[robot_id] = ask;
    v1::WatchResponse event;
    *event.mutable_ask_for_name() = ask;
    Publish(map_id, event, /*is_pose=*/false);
  }
}

}  // namespace hyselam::core
