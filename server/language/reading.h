// What a message says, as the reader understood it: the language front
// end's own representation (v1::ParseResult is made from it at the edge,
// in parser.cc).
#ifndef HYSELAM_SERVER_LANGUAGE_READING_H_
#define HYSELAM_SERVER_LANGUAGE_READING_H_

#include <string>
#include <vector>

#include "hyselam/v1/semantic_map.pb.h"
#include "server/language/chunker.h"

namespace hyselam::language {

struct Span {
  int begin = 0;
  int end = 0;
};

// How a place's order along its side was learnt.
enum class OrderSource : uint8_t {
  kNone,
  kStated,     // "the second door", "door 3", "the last one"
  kSequence,   // its place in a list or a walk ("A, then B")
  kRelation,   // from another place ("right after the kitchen")
};

struct PlaceFact {
  std::string name;
  std::vector<std::string> aliases;
  std::string kind;
  Side side = Side::kNone;
  // 1-based along the robot's heading; negative from the far end (-1 the
  // last); 0 unknown.
  int order = 0;
  OrderSource order_source = OrderSource::kNone;
  bool middle = false;  // "the middle one": resolved once the side's count is known
  bool has_size = false;
  double width = 0, length = 0, area = 0;
  bool size_approximate = false;
  bool robot_here = false;
  Span span;
  // How sure the reading is of where the place is (0..1): a side said in
  // its own clause is surer than one carried over from the sentence before.
  double confidence = 0;
  // A side or an order said twice differently.
  bool contradicted = false;
  // The words hold the place's slot but may not be its name: a number
  // alone, or lower case where the writer capitalises the rooms' names.
  // The merge puts such a name on no room and asks.
  bool weak_name = false;
};

enum class RelationKind : uint8_t {
  kNextTo,
  kOpposite,
  kBetween,
  kAfter,
  kBefore,
  kAtEndOf,
  kConnects,
  kNear,
};

struct PlaceRelation {
  std::string a, b;  // "a is after b"
  RelationKind kind = RelationKind::kNextTo;
  std::string words;  // as the connection's relation: "next to", "opposite"
};

struct Naming {
  std::string name;
  std::vector<std::string> aliases;
  Span span;
};

struct VirtualPlace {
  std::string name;
  double radius = 0;
  Span span;
};

struct GlassWall {
  Side side = Side::kNone;
  Span span;
};

struct ObjectStatement {
  std::string object;  // as said, adjectives kept
  std::string type;    // the head noun
  std::vector<std::string> attributes;
  int count = 1;
  v1::RelationWord relation = v1::RELATION_WORD_UNSPECIFIED;
  std::string target;
  bool target_is_place = false;
  Span span;
};

enum class QuestionKind : uint8_t {
  kWhereIs,
  kWhatIsIn,
  kWhereAmI,
  kRoute,
  kUnnamedPlaces,
  kCountPlaces,
  kWhatIsThisPlace,
  kWhereIsRobot,
};

struct QuestionStatement {
  QuestionKind kind = QuestionKind::kWhereIs;
  std::string subject, from, to, counted;
  Span span;
};

enum class GoalAction : uint8_t { kGo, kFetch, kBring, kFind };

struct Goal {
  GoalAction action = GoalAction::kGo;
  std::string target, object, support;
  v1::RelationWord relation = v1::RELATION_WORD_UNSPECIFIED;
};

struct MissionStatement {
  std::vector<Goal> goals;
  Span span;
};

// A name said not to be there: "the first on the right is not the lift"
// (side and order set), "Shubb is not a room" (neither).
struct Denial {
  std::string name;
  Side side = Side::kNone;
  int order = 0;
  Span span;
};

struct Unclear {
  std::string text;
  std::string reason;
  Span span;
};

struct Reading {
  // The places of the description, in the order they were first named.
  std::vector<PlaceFact> places;
  std::vector<PlaceRelation> relations;
  std::string robot_place;
  int room_count = 0;
  // "three rooms on your left": per side (index Side), 0 when not said.
  int side_counts[5] = {0, 0, 0, 0, 0};
  std::vector<Naming> namings;
  std::vector<VirtualPlace> virtual_places;
  std::vector<GlassWall> glass_walls;
  std::vector<ObjectStatement> objects;
  std::vector<QuestionStatement> questions;
  std::vector<MissionStatement> missions;
  std::vector<bool> confirmations;  // true: yes
  std::vector<Span> confirmation_spans;
  std::vector<Denial> denied;
  std::vector<Unclear> not_understood;
  int sentences = 0;
  // The open questions (ReadContext) the message answers, and those it
  // declines ("I don't know", "it has no name").
  std::vector<std::string> answered;
  std::vector<std::string> declined;
};

}  // namespace hyselam::language

#endif  // HYSELAM_SERVER_LANGUAGE_READING_H_
