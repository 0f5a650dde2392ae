// The server asks back: after a description it asks about what it could
// not place ("Which door on your left is the library?") and about rooms of
// the sides it was told that got no name ("Which rooms are on your left,
// from the nearest?", "What is the room behind the third door on your left
// called?"); the speaker's next message is read as the answer
// (language::ReadContext) and applied by Converse.
//
// Questions stay open on the description they are about; "your left" is
// seen from where the robot stood when it was told. An answer that comes
// after the room got a name, or after the room left the map, is stale and
// said to be.
//
// Thread-safety: pure functions.
#ifndef HYSELAM_SERVER_CONVERSATION_DIALOGUE_H_
#define HYSELAM_SERVER_CONVERSATION_DIALOGUE_H_

#include <optional>
#include <string>
#include <vector>

#include "hyselam/v1/conversation_service.pb.h"
#include "hyselam/v1/language.pb.h"
#include "server/language/reader.h"
#include "server/map/map_snapshot.h"

namespace hyselam::conversation {

// At most this many questions a message: more would drown the reply.
inline constexpr int kMaxQuestions = 3;

// The questions to ask about a description, once merged into `after`, at
// most kMaxQuestions: first each side with two rooms or more without a
// name and no name said there that was placed nowhere, asked whole ("Which
// rooms are on your left, from the nearest?"); then the names placed
// nowhere (`unplaced`, in the order said); then the one room without a
// name of a side. Sides are those the text told, or all when no door seen
// has a name yet or it told no place (an empty `graph`: nothing of it was
// understood).
// No question about doors without the robot's pose (there is no "your
// left" then). Words that look less like a name than
// `min_name_likelihood` ("HAZARDS IDENTIFIED", "the meeting room" among
// capitalised names) are not asked where they are: the door they stood
// for is asked about instead.
// REQUIRES: `fresh_ids[n]` is a fresh id for the n-th question.
std::vector<v1::OpenQuestion> AskAfterDescription(
    const map::MapSnapshot& after, const v1::HumanGraph& graph,
    const std::vector<std::string>& unplaced, const std::optional<v1::RobotPose>& pose,
    const std::string& speaker, const std::vector<std::string>& fresh_ids,
    double min_name_likelihood);

// The doors of the place a robot at `pose` stands in, as named now, so a
// person sees at once what went where: "on your left: 1 Wages Office (also
// the pay window), 2 no name yet; on your right: 1 Room 2.14". "" when the
// pose is in no place with doors.
std::string SidesInWords(const map::MapSnapshot& snapshot,
                         const v1::Pose2D& pose);

// What the reader expects from the answer to `question`.
language::Expectation ToExpectation(const v1::OpenQuestion& question);

// The place of the parse that answers a PLACE_OF_NAME or NAME_OF_ROOM
// question, or nullptr.
const v1::HumanPlace* AnsweringPlace(const v1::ParseResult& parse,
                                     const v1::OpenQuestion& question);

// Why an answer to `question` no longer applies to the map, or "" when it
// does: the room asked about is gone or has a name now.
std::string StaleReason(const map::MapSnapshot& snapshot, const v1::OpenQuestion& question);

}  // namespace hyselam::conversation

#endif  // HYSELAM_SERVER_CONVERSATION_DIALOGUE_H_
