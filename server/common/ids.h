// Opaque, prefixed identifiers ("place_3f9a0c1d2e4b").
#ifndef HYSELAM_SERVER_COMMON_IDS_H_
#define HYSELAM_SERVER_COMMON_IDS_H_

#include <string>
#include "absl/strings/string_view.h"

namespace hyselam {

// Prefixes say what an id names; they all end in '_' and no human name the
// server stores starts with one of them followed by 12 hex digits.
inline constexpr absl::string_view kMapIdPrefix = "map_";
inline constexpr absl::string_view kPlaceIdPrefix = "place_";
inline constexpr absl::string_view kConnectionIdPrefix = "conn_";
inline constexpr absl::string_view kObjectIdPrefix = "obj_";
inline constexpr absl::string_view kRobotIdPrefix = "robot_";
inline constexpr absl::string_view kSignatureIdPrefix = "sig_";
inline constexpr absl::string_view kDescriptionIdPrefix = "desc_";
inline constexpr absl::string_view kEventIdPrefix = "evt_";
inline constexpr absl::string_view kQuestionIdPrefix = "q_";

// Returns prefix followed by 12 random hex digits. Thread-safe.
std::string NewId(absl::string_view prefix);

// True when `text` has the shape NewId(prefix) produces.
bool LooksLikeId(absl::string_view text, absl::string_view prefix);

}  // namespace hyselam

#endif  // HYSELAM_SERVER_COMMON_IDS_H_
