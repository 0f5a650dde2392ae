// Readable text for the API's messages (what the CLI prints without --json).
#ifndef HYSELAM_CLIENTS_CLI_FORMAT_H_
#define HYSELAM_CLIENTS_CLI_FORMAT_H_

#include <string>

#include "hyselam/v1/semantic_map.pb.h"

namespace hyselam::cli {

std::string KindName(v1::PlaceKind kind);
// "kitchen" (name), "John's office" (alias, unconfirmed, merge)...
std::string WordText(const v1::Word& word);
// The place's display name: its name, else its first word, else "(unnamed)".
std::string PlaceLabel(const v1::Place& place);
// Several lines: id, kind, words, area, centre, vertices, walls.
std::string PlaceDetails(const v1::Place& place);
// One line: id, label, kind, area, centre.
std::string PlaceLine(const v1::Place& place);
std::string MapLine(const v1::MapInfo& map);
std::string MapDetails(const v1::MapInfo& map);
std::string PoseLine(const v1::RobotPose& pose);

}  // namespace hyselam::cli

#endif  // HYSELAM_CLIENTS_CLI_FORMAT_H_
