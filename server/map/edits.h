// Manual edits of a map, computed on a snapshot into one change. Pure
// functions: they validate, build the new entities and return the change
// for the caller to commit.
#ifndef HYSELAM_SERVER_MAP_EDITS_H_
#define HYSELAM_SERVER_MAP_EDITS_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/map/map_snapshot.h"
#include "storage/store.h"

namespace hyselam::map {

struct NewPlace {
  std::string id;  // REQUIRES: a fresh place id
  std::string name;
  std::vector<std::string> aliases;
  std::vector<Vec2> polygon;
  v1::PlaceKind kind = v1::PLACE_KIND_ROOM;
  std::string category;
};

// The place as it would be stored: area, centre and virtual walls from the
// polygon. INVALID_ARGUMENT for a bad name or polygon.
absl::StatusOr<v1::Place> MakePlace(const NewPlace& spec);

absl::StatusOr<storage::MapChange> AddPlace(const MapSnapshot& snapshot,
                                            const NewPlace& spec);
absl::StatusOr<storage::MapChange> RenamePlace(const MapSnapshot& snapshot,
                                               const std::string& place_id,
                                               const std::string& name);
// An empty change (nothing to commit) when the place already has the word.
absl::StatusOr<storage::MapChange> AddName(const MapSnapshot& snapshot,
                                           const std::string& place_id,
                                           const v1::Word& word);
absl::StatusOr<storage::MapChange> RemoveName(const MapSnapshot& snapshot,
                                              const std::string& place_id,
                                              const std::string& text);
// Confirms `text`, or every unconfirmed word when `text` is empty.
// FAILED_PRECONDITION when the word is confirmed on another place already.
absl::StatusOr<storage::MapChange> ConfirmName(const MapSnapshot& snapshot,
                                               const std::string& place_id,
                                               const std::string& text);
// Removes the place and its connections; objects at it lose that relation.
absl::StatusOr<storage::MapChange> DeletePlace(const MapSnapshot& snapshot,
                                               const std::string& place_id);

struct NewConnection {
  std::string id;  // REQUIRES: a fresh connection id
  std::string place_a;
  std::string place_b;
  std::optional<Vec2> door;
  double width = 0;
  bool virtual_opening = false;
};
absl::StatusOr<storage::MapChange> Connect(const MapSnapshot& snapshot,
                                           const NewConnection& spec);
absl::StatusOr<storage::MapChange> Disconnect(const MapSnapshot& snapshot,
                                              const std::string& connection_id);
absl::StatusOr<storage::MapChange> SetDoorState(const MapSnapshot& snapshot,
                                                const std::string& connection_id,
                                                v1::DoorState state);

// An empty change on `snapshot`, for the caller to fill; `cause` is the
// delta's cause ("merge", "naming", ...).
storage::MapChange ChangeOn(const MapSnapshot& snapshot, const char* cause);

// True when the change has nothing to write.
bool IsEmpty(const storage::MapChange& change);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_EDITS_H_
