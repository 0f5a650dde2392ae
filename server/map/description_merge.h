// A human description merged into a map: the TopoMerg problem built from a
// snapshot, and the matching turned into one change of the map.
#ifndef HYSELAM_SERVER_MAP_DESCRIPTION_MERGE_H_
#define HYSELAM_SERVER_MAP_DESCRIPTION_MERGE_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "server/map/map_snapshot.h"
#include "server/merge/topo_merge.h"
#include "storage/store.h"

namespace hyselam::map {

struct DescriptionMerge {
  // The change to commit (with its undo); empty when nothing was matched.
  storage::MapChange change;
  // The report, its version set to the version the change will create.
  v1::MergeReport report;
  // Human places matched to nothing, and what did not agree.
  std::vector<std::string> unmatched;
  // Human places that more than one room fits as well: left unnamed, to ask.
  std::vector<std::string> ambiguous;
};

struct MergeRequest {
  v1::HumanGraph graph;
  // The speaking robot's pose on the map, when there is one.
  std::optional<v1::RobotPose> pose;
  std::string speaker;
  std::string description_id;
  std::string text;
};

// Matches the description to the map's places (virtual places aside) and
// builds the change that names them: merged names are unconfirmed; a human
// place matched to several places makes them one place; a name confirmed on
// another place is a conflict and is left alone; an older unconfirmed guess
// of the same name elsewhere is replaced. FAILED_PRECONDITION when the
// description cannot be placed at all (no pose and nothing else to go by,
// or the robot's place contradicts a confirmed name); the report says why.
absl::StatusOr<DescriptionMerge> MergeDescription(const MapSnapshot& snapshot,
                                                  const MergeRequest& request,
                                                  const config::MergeOptions& options);

// The delta that undoes `delta` on `before` (the snapshot it was computed
// on): old versions back, new entities removed.
v1::MapDelta UndoDelta(const MapSnapshot& before, const v1::MapDelta& delta);

// Every place, connection and object id a delta writes or removes.
std::vector<std::string> TouchedIds(const v1::MapDelta& delta);

}  // namespace hyselam::map

#endif  // HYSELAM_SERVER_MAP_DESCRIPTION_MERGE_H_
