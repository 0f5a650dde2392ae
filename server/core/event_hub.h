// What Watch streams: map deltas, robot poses and ask-for-name events, fanned
// out to every watcher of a map through a bounded queue each.
//
// Writers never wait for watchers: publishing appends to each watcher's
// queue under a short lock, and a watcher whose queue is full is dropped
// (its stream ends, saying it fell behind), so a client that stops reading
// neither blocks writers nor grows memory without bound.
//
// Ask-for-name (thesis algorithm 1): when a robot enters a place that has no
// word, one AskForName is emitted, once per entry; it is cancelled when the
// robot leaves the place or the place gets a name (or is removed).
//
// Thread-safety: all methods are thread-safe.
#ifndef HYSELAM_SERVER_CORE_EVENT_HUB_H_
#define HYSELAM_SERVER_CORE_EVENT_HUB_H_

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "hyselam/v1/map_service.pb.h"
#include "server/core/map_registry.h"
#include "server/core/robot_registry.h"

namespace hyselam::core {

class EventHub {
 public:
  class Subscription {
   public:
    // Waits up to `timeout_ms` for the next event. nullopt on timeout, or
    // when the subscription was dropped (see dropped()).
    std::optional<v1::WatchResponse> Next(int timeout_ms);
    // True when the watcher fell behind and was dropped.
    bool dropped() const;

   private:
    friend class EventHub;
    std::string map_id_;
    bool include_poses_ = false;
    size_t capacity_ = 0;
    mutable absl::Mutex mutex_;
    absl::CondVar ready_;
    std::deque<v1::WatchResponse> queue_ ABSL_GUARDED_BY(mutex_);
    bool dropped_ ABSL_GUARDED_BY(mutex_) = false;
  };

  // `capacity`: events buffered per watcher before it is dropped.
  explicit EventHub(size_t capacity);

  // Registers the hub with the registries. Call once, before serving.
  // REQUIRES: the registries outlive the hub.
  void Attach(MapRegistry* maps, RobotRegistry* robots);

  // A new watcher of a map; events published from now on reach it.
  std::shared_ptr<Subscription> Subscribe(const std::string& map_id, bool include_poses);
  void Unsubscribe(const std::shared_ptr<Subscription>& subscription);

  // The ask-for-name events still open on a map (for a watcher that starts).
  std::vector<v1::AskForName> OpenAsks(const std::string& map_id) const;

  // For tests and the benchmark: how many watchers a map has.
  size_t WatcherCount(const std::string& map_id) const;
  // Watchers of every map (for /metrics).
  size_t TotalWatchers() const;

 private:
  void OnDelta(const SnapshotPtr& snapshot, const v1::MapDelta& delta);
  void OnPose(const SnapshotPtr& snapshot, const PoseOutcome& outcome);
  void Publish(const std::string& map_id, const v1::WatchResponse& event, bool is_pose)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  const size_t capacity_;
  mutable absl::Mutex mutex_;
  std::multimap<std::string, std::shared_ptr<Subscription>> watchers_ ABSL_GUARDED_BY(mutex_);
  // Open asks by map id, then robot id.
  std::map<std::string, std::map<std::string, v1::AskForName>> asks_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_EVENT_HUB_H_
