// Answers to the questions people ask, from one snapshot of the map: where
// things and places are, what a place holds, where the robot is, how to get
// somewhere (in words), which places have no name, how many rooms there are.
//
// Thread-safety: pure functions.
#ifndef HYSELAM_SERVER_CONVERSATION_ANSWERS_H_
#define HYSELAM_SERVER_CONVERSATION_ANSWERS_H_

#include <optional>
#include <string>
#include <vector>

#include "hyselam/v1/conversation_service.pb.h"
#include "server/conversation/speaker.h"
#include "server/map/map_snapshot.h"
#include "server/map/routing.h"
#include "server/objects/object_map.h"

namespace hyselam::conversation {

struct AnswerContext {
  const map::MapSnapshot* snapshot = nullptr;
  const objects::Dictionary* dictionary = nullptr;
  Speaker speaker;
  std::vector<RobotOnMap> robots;
};

// One KIND_ANSWER effect for the question.
v1::Effect Answer(const AnswerContext& context, const v1::Question& question);

// A route told as directions: "leave the corridor through the second door
// on your left, into John's office (7 m)". The first step is told relative
// to `pose` when the robot stands in the route's first place.
std::string RouteInWords(const map::MapSnapshot& snapshot, const map::Route& route,
                         const std::optional<v1::Pose2D>& pose);

// "room 1, room 2 and the kitchen".
std::string JoinWords(const std::vector<std::string>& items);

}  // namespace hyselam::conversation

#endif  // HYSELAM_SERVER_CONVERSATION_ANSWERS_H_
