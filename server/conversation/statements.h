// What statements do to the map, computed on a snapshot into one change
// (PlaceMan, thesis section 3.2.3): naming the robot's place, adding a
// virtual place around the robot, a glass wall beside it, words for places
// already on the map, and confirming the latest merge.
//
// Each returns the change to commit (possibly empty) and the effect to
// report. A statement that cannot apply (no pose, a name confirmed on
// another place) is a CONFLICT effect with an empty change, not an error:
// the conversation goes on.
//
// Thread-safety: pure functions.
#ifndef HYSELAM_SERVER_CONVERSATION_STATEMENTS_H_
#define HYSELAM_SERVER_CONVERSATION_STATEMENTS_H_

#include <optional>
#include <string>
#include <vector>

#include "hyselam/v1/conversation_service.pb.h"
#include "hyselam/v1/language.pb.h"
#include "server/conversation/speaker.h"
#include "server/gr2to/glass_wall.h"
#include "server/map/map_snapshot.h"
#include "storage/store.h"

namespace hyselam::conversation {

struct StatementResult {
  storage::MapChange change;
  v1::Effect effect;
};

// The map-frame bearing of a direction relative to the robot's heading.
double BearingOf(v1::Direction direction, double yaw);

// The place the speaking robot stands in gets the name, confirmed (a
// person said it). A different confirmed name already there stays the name
// and this one becomes an alias; an unconfirmed guess of this name on
// another place is taken off it.
StatementResult NameHere(const map::MapSnapshot& snapshot, const v1::Naming& naming,
                         const Speaker& speaker);

// As NameHere, for `target` ("the second door on your left", as `what`,
// in the reply).
StatementResult NamePlace(const map::MapSnapshot& snapshot, const v1::Place& target,
                          const v1::Naming& naming, const Speaker& speaker,
                          const std::string& what);

// A circular place of virtual walls centred on the robot.
// REQUIRES: `new_id` is a fresh place id.
StatementResult AddVirtualPlace(const map::MapSnapshot& snapshot,
                                const v1::VirtualPlaceStatement& statement,
                                const Speaker& speaker, const std::string& new_id);

// The detected glass wall, added to `place_id` with existence 0.5.
StatementResult AddGlassWall(const map::MapSnapshot& snapshot, const std::string& place_id,
                             const gr2to::GlassWall& wall);

// Words for described places that are already on the map by name: their
// aliases become confirmed aliases, their kind the place's category. Sizes
// that disagree are reported. Returns nullopt unless every described place
// is found, each under one place.
std::optional<StatementResult> DescribeKnownPlaces(const map::MapSnapshot& snapshot,
                                                   const v1::HumanGraph& graph,
                                                   const Speaker& speaker);

// The version of the newest merge that still has unconfirmed words, or 0.
int64_t LatestUnconfirmedMerge(const map::MapSnapshot& snapshot);

// Confirms every unconfirmed word of merge `version` ("yes, that is
// right"); a word confirmed elsewhere meanwhile is left and reported.
StatementResult ConfirmMerge(const map::MapSnapshot& snapshot, int64_t version);

}  // namespace hyselam::conversation

#endif  // HYSELAM_SERVER_CONVERSATION_STATEMENTS_H_
