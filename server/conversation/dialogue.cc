#include "server/conversation/dialogue.h"

#include <cctype>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "server/common/text.h"
#include "server/conversation/answers.h"
#include "server/language/parser.h"
#include "server/map/side_view.h"
#include "server/map/words.h"

namespace hyselam::conversation {
namespace {

const char* SideWord(v1::Direction direction) {
  switch (direction) {
    case v1::DIRECTION_LEFT: return "left";
    case v1::DIRECTION_RIGHT: return "right";
    default: return "";
  }
}

// "the cabin", but "Ms. Whitlock's office", "C-217", "Lab 5" as they are.
std::string Definite(const std::string& name) {
  if (name.find("'s") != std::string::npos || name.find("s' ") != std::string::npos) return name;
  const std::vector<std::string> words = absl::StrSplit(name, ' ', absl::SkipEmpty());
  if (words.empty()) return name;
  // A code or a number ends it: "C-217", "Lab 5", "Conference B".
  const std::string& last = words.back();
  bool code = last.size() == 1 && std::isupper(static_cast<unsigned char>(last[0]));
  for (char c : last) code |= std::isdigit(static_cast<unsigned char>(c)) != 0;
  static const std::set<std::string> kNumbers = {"One", "Two", "Three", "Four", "Five", "Six",
                                                 "Seven", "Eight", "Nine", "Ten"};
  code |= kNumbers.count(last) > 0;
  if (code || (language::PlaceKind(name) == "room" && words.size() == 1)) return name;
  // "Narnia", "Pebble": a proper name of one word.
  if (words.size() == 1 && std::isupper(static_cast<unsigned char>(name[0]))) return name;
  return absl::StrCat("the ", name);
}

// Worth asking about: a name said on a side, or one that says it is a
// place ("the cabin" on no side is not; "east end" is not at all).
bool WorthAsking(const v1::HumanPlace* said) {
  if (said == nullptr || said->robot_is_here()) return false;
  const std::string& kind = said->kind();
  if (kind == "corridor" || kind == "hallway" || kind == "hall" || kind == "passage") return false;
  return said->direction() == v1::DIRECTION_LEFT || said->direction() == v1::DIRECTION_RIGHT ||
         !kind.empty();
}

}  // namespace

std::vector<v1::OpenQuestion> AskAfterDescription(
    const map::MapSnapshot& after, const v1::HumanGraph& graph,
    const std::vector<std::string>& unplaced, const std::optional<v1::RobotPose>& pose,
    const std::string& speaker, const std::vector<std::string>& fresh_ids,
    double min_name_likelihood) {
  std::vector<v1::OpenQuestion> questions;
  auto add = [&](v1::OpenQuestion q) {
    if (questions.size() >= fresh_ids.size() || questions.size() >= kMaxQuestions) return;
    q.set_id(fresh_ids[questions.size()]);
    q.set_speaker(speaker);
    q.set_map_version(after.version());
    questions.push_back(std::move(q));
  };
  // The doors seen from the pose, counted as the reply lists them (a
  // corridor's opening too), and the rooms without a name per side.
  std::vector<map::SeenDoor> doors;
  if (pose.has_value()) doors = map::SideView(after, pose->pose());
  std::map<v1::Direction, std::vector<const map::SeenDoor*>> unnamed;
  std::map<v1::Direction, int> on_side;
  bool any_named = false;
  for (const map::SeenDoor& door : doors) {
    ++on_side[door.side];
    const v1::Place* place = after.FindPlace(door.place_id);
    if (place == nullptr || place->kind() == v1::PLACE_KIND_CORRIDOR) continue;
    if (map::IsNamed(*place)) {
      any_named = true;
    } else {
      unnamed[door.side].push_back(&door);
    }
  }
  // The sides told; every side when no door seen has a name yet, or the
  // text told no place at all (then its sides were not understood either).
  std::set<v1::Direction> told;
  for (const v1::HumanPlace& p : graph.places()) told.insert(p.direction());
  auto asked_about = [&](v1::Direction side) {
    return told.count(side) > 0 || !any_named || graph.places().empty();
  };

  // The sides of the names said there but put on no room: those are asked
  // about by name.
  std::set<v1::Direction> with_unplaced;
  for (const std::string& name : unplaced) {
    for (const v1::HumanPlace& p : graph.places()) {
      if (SameName(p.name(), name) && WorthAsking(&p))
        with_unplaced.insert(p.direction());
    }
  }
  // A side with several rooms without a name, and no name said there to
  // ask about, is asked whole: one answer names them all ("Reception, then
  // the rest area, then ...").
  std::set<v1::Direction> whole;
  for (v1::Direction side : {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT}) {
    const std::vector<const map::SeenDoor*>& gaps = unnamed[side];
    if (!asked_about(side) || gaps.size() < 2 || with_unplaced.count(side))
      continue;
    whole.insert(side);
    v1::OpenQuestion q;
    q.set_kind(v1::OpenQuestion::KIND_NAMES_OF_SIDE);
    q.set_direction(side);
    std::string which;
    if (static_cast<int>(gaps.size()) == on_side[side]) {
      which = "none of them has a name yet";
    } else {
      std::vector<std::string> orders;
      for (const map::SeenDoor* door : gaps)
        orders.push_back(map::OrdinalInWords(door->order));
      which = absl::StrCat("I have no name for the ", JoinWords(orders));
    }
    q.set_text(absl::StrCat("Which rooms are on your ", SideWord(side),
                            ", from the nearest? I see ", on_side[side],
                            " doors there; ", which, "."));
    add(std::move(q));
  }
  // Names said but put on no room.
  for (const std::string& name : unplaced) {
    if (name.empty()) continue;
    const v1::HumanPlace* said = nullptr;
    for (const v1::HumanPlace& p : graph.places()) {
      if (SameName(p.name(), name)) said = &p;
    }
    if (!WorthAsking(said)) continue;
    const double likelihood = said->name_likelihood();
    if (likelihood > 0 && likelihood < min_name_likelihood) continue;
    v1::OpenQuestion q;
    q.set_kind(v1::OpenQuestion::KIND_PLACE_OF_NAME);
    q.set_subject(name);
    const v1::Direction side = said->direction();
    q.set_direction(side);
    if (side == v1::DIRECTION_LEFT || side == v1::DIRECTION_RIGHT) {
      q.set_text(absl::StrCat("Which door on your ", SideWord(side), " is ", Definite(name),
                              "? (the first, the second, ...)"));
    } else {
      q.set_text(absl::StrCat("Where is ", Definite(name),
                              "? Say which side and which door, for example \"the second on "
                              "your left\"."));
    }
    add(std::move(q));
  }
  // The one room without a name on a side told.
  for (v1::Direction side : {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT}) {
    if (!asked_about(side) || whole.count(side) || unnamed[side].empty())
      continue;
    const map::SeenDoor& door = *unnamed[side].front();
    v1::OpenQuestion q;
    q.set_kind(v1::OpenQuestion::KIND_NAME_OF_ROOM);
    q.set_direction(door.side);
    q.set_order(door.order);
    q.set_place_id(door.place_id);
    q.set_text(absl::StrCat("What is the room behind ",
                            map::DoorWords(door, on_side[side]), " called?"));
    add(std::move(q));
  }
  return questions;
}

std::string SidesInWords(const map::MapSnapshot& snapshot,
                         const v1::Pose2D& pose) {
  const std::vector<map::SeenDoor> doors = map::SideView(snapshot, pose);
  std::vector<std::string> sides;
  for (v1::Direction side : {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT}) {
    std::vector<std::string> rooms;
    for (const map::SeenDoor& door : doors) {
      if (door.side != side) continue;
      const v1::Place* place = snapshot.FindPlace(door.place_id);
      const v1::Word* name = place == nullptr ? nullptr : map::NameWord(*place);
      if (name == nullptr || name->text().empty()) {
        rooms.push_back(absl::StrCat(door.order, " no name yet"));
        continue;
      }
      // Every other word it goes by, so that a wrong one shows too.
      std::vector<std::string> others;
      for (const v1::Word& word : place->words()) {
        if (!word.text().empty() && !SameName(word.text(), name->text())) {
          others.push_back(word.text());
        }
      }
      rooms.push_back(absl::StrCat(
          door.order, " ", name->text(),
          others.empty()
              ? ""
              : absl::StrCat(" (also ", absl::StrJoin(others, ", "), ")")));
    }
    if (!rooms.empty()) {
      sides.push_back(absl::StrCat("on your ", SideWord(side), ": ",
                                   absl::StrJoin(rooms, ", ")));
    }
  }
  return absl::StrJoin(sides, "; ");
}

language::Expectation ToExpectation(const v1::OpenQuestion& question) {
  language::Expectation e;
  e.id = question.id();
  e.subject = question.subject();
  e.side = question.direction() == v1::DIRECTION_LEFT    ? language::Side::kLeft
           : question.direction() == v1::DIRECTION_RIGHT ? language::Side::kRight
                                                         : language::Side::kNone;
  e.order = question.order();
  switch (question.kind()) {
    case v1::OpenQuestion::KIND_NAME_OF_ROOM:
      e.kind = language::Expectation::Kind::kNameOfRoom;
      break;
    case v1::OpenQuestion::KIND_PLACE_OF_OBJECT:
      e.kind = language::Expectation::Kind::kPlaceOfObject;
      break;
    case v1::OpenQuestion::KIND_NAMES_OF_SIDE:
      e.kind = language::Expectation::Kind::kNamesOfSide;
      break;
    default:
      e.kind = language::Expectation::Kind::kPlaceOfName;
      break;
  }
  return e;
}

const v1::HumanPlace* AnsweringPlace(const v1::ParseResult& parse,
                                     const v1::OpenQuestion& question) {
  if (!parse.has_description()) return nullptr;
  for (const v1::HumanPlace& p : parse.description().places()) {
    if (p.robot_is_here()) continue;
    switch (question.kind()) {
      case v1::OpenQuestion::KIND_PLACE_OF_NAME: {
        bool same = SameName(p.name(), question.subject());
        for (const std::string& a : p.aliases()) same |= SameName(a, question.subject());
        if (same && p.direction() != v1::DIRECTION_UNSPECIFIED) return &p;
        break;
      }
      case v1::OpenQuestion::KIND_NAME_OF_ROOM:
        if ((p.direction() == question.direction() &&
             (p.order() == question.order() || p.order() == 0)) ||
            (p.direction() == v1::DIRECTION_UNSPECIFIED &&
             question.order() != 0 && p.order() == question.order())) {
          return &p;
        }
        break;
      default:
        break;
    }
  }
  return nullptr;
}

std::string StaleReason(const map::MapSnapshot& snapshot, const v1::OpenQuestion& question) {
  if (question.kind() != v1::OpenQuestion::KIND_NAME_OF_ROOM) return "";
  const v1::Place* place = snapshot.FindPlace(question.place_id());
  if (place == nullptr) return "that room is no longer on the map";
  if (const v1::Word* name = map::NameWord(*place); name != nullptr && !name->text().empty()) {
    return absl::StrCat("meanwhile that room was named ", name->text());
  }
  return "";
}

}  // namespace hyselam::conversation
