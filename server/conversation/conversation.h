// Converse: one message applied to one map, in order (answers to the open
// questions, the description and the questions it leaves, namings and
// PlaceMan statements, pending descriptions retried, objects,
// confirmations, questions answered, missions), and the reply.
//
// A conversation reaches the map, the descriptions told on it and the
// object dictionary only through the small interfaces below, which the
// server implements over its registries (and so its store) and tests
// implement in memory. Every change to the map is one MapAccess::Commit; a
// description that changed the map is written with that change
// (storage::MapChange::told), one that did not is Put after it.
//
// Thread-safety: a conversation is one call on one thread; the interfaces'
// implementations serialise writers of a map.
#ifndef HYSELAM_SERVER_CONVERSATION_CONVERSATION_H_
#define HYSELAM_SERVER_CONVERSATION_CONVERSATION_H_

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "server/conversation/speaker.h"
#include "server/gr2to/decode.h"
#include "server/map/map_snapshot.h"
#include "server/objects/object_map.h"
#include "storage/store.h"

namespace hyselam::conversation {

using SnapshotPtr = std::shared_ptr<const map::MapSnapshot>;
// Computes a change on the current snapshot; an empty change commits
// nothing. It runs under the map's write lock: it must not call Commit or
// DescriptionLog::Put (the lock is not reentrant).
using Mutation =
    std::function<absl::StatusOr<storage::MapChange>(const map::MapSnapshot&)>;

// The map being talked about.
class MapAccess {
 public:
  virtual ~MapAccess() = default;
  // Runs `mutation` on the current snapshot and commits its change in one
  // transaction; the snapshot after it. On any error nothing changed.
  virtual absl::StatusOr<SnapshotPtr> Commit(const Mutation& mutation) = 0;
  virtual absl::StatusOr<SnapshotPtr> Current() const = 0;
  // Committed changes with a version > `after_version`, oldest first, at
  // most `limit`. May be called from a Mutation.
  virtual absl::StatusOr<std::vector<storage::ChangeRecord>> History(
      int64_t after_version, int limit) const = 0;
  // The gridmap last uploaded, decoded; FAILED_PRECONDITION when there is
  // none.
  virtual absl::StatusOr<gr2to::DecodedGridmap> Gridmap(
      const map::MapSnapshot& snapshot) const = 0;
};

// The descriptions told on the map, with their status and open questions.
class DescriptionLog {
 public:
  virtual ~DescriptionLog() = default;
  virtual absl::StatusOr<std::vector<v1::StoredDescription>> List() const = 0;
  // Stores or replaces a description that changed nothing on the map.
  virtual absl::Status Put(const v1::StoredDescription& told) = 0;
};

// The object dictionary every map shares.
class ObjectWords {
 public:
  virtual ~ObjectWords() = default;
  virtual std::shared_ptr<const objects::Dictionary> Current() = 0;
  // A type told for the first time, learned after the objects' commit.
  virtual absl::Status Learn(const v1::GenericObject& entry) = 0;
};

// What a conversation works with. REQUIRES: map, descriptions and
// dictionary are set and outlive the call.
struct ConversationParts {
  MapAccess* map = nullptr;
  DescriptionLog* descriptions = nullptr;
  ObjectWords* dictionary = nullptr;
  // The robots with a pose on the map, for "where is r2"; called only for
  // questions. May be empty.
  std::function<std::vector<RobotOnMap>()> robots;
  config::MergeOptions merge_options;  // defaults filled in here
  // Told how long each parse and each merge took (from `start`); may be
  // empty.
  std::function<void(std::chrono::steady_clock::time_point start)> parse_timer;
  std::function<void(std::chrono::steady_clock::time_point start)> merge_timer;
};

// Reads `text` from `speaker` in the context of the map's names and the
// questions this speaker was asked, and applies it. REQUIRES: `text` was
// checked (not empty, within limits, valid UTF-8). Errors are the store's
// (nothing of the failed step was written); what the map or the merge
// refuses comes back in the reply instead.
// `snapshot` is the one the speaker's pose was placed on.
absl::StatusOr<v1::ConverseResponse> Converse(const ConversationParts& parts,
                                              SnapshotPtr snapshot,
                                              const Speaker& speaker,
                                              const std::string& text);

// "No, that is wrong" and UndoMerge: restores what the merge that made
// `version` changed, and marks its description undone. INVALID_ARGUMENT
// for a version <= 0; NOT_FOUND for a version the map has not reached or
// no longer keeps; FAILED_PRECONDITION when that version was not a merge,
// was undone already, or later changes touched what it changed.
absl::StatusOr<v1::UndoMergeResponse> UndoMerge(MapAccess& map_access,
                                                DescriptionLog& descriptions,
                                                int64_t version);

}  // namespace hyselam::conversation

#endif  // HYSELAM_SERVER_CONVERSATION_CONVERSATION_H_
