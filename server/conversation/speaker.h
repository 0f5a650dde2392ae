// Who is talking in a conversation and where the robot that heard it stands.
#ifndef HYSELAM_SERVER_CONVERSATION_SPEAKER_H_
#define HYSELAM_SERVER_CONVERSATION_SPEAKER_H_

#include <optional>
#include <string>
#include <vector>

#include "hyselam/v1/semantic_map.pb.h"

namespace hyselam::conversation {

struct Speaker {
  // The robot that heard the message; empty when a user talks directly.
  std::string robot_id;
  std::string robot_name;
  // The robot's last pose on this map.
  std::optional<v1::RobotPose> pose;
  // Who said it: the user, else the robot's name.
  std::string who;
};

// A robot with a pose on the map, for "where is robot r2".
struct RobotOnMap {
  std::string id;
  std::string name;
  v1::RobotPose pose;
};

}  // namespace hyselam::conversation

#endif  // HYSELAM_SERVER_CONVERSATION_SPEAKER_H_
