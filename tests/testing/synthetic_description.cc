#include "tests/testing/synthetic_description.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_format.h"

namespace hyselam::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string>& Names() {
  static const auto* names = new std::vector<std::string>{
      "room A", "room B", "the kitchen", "lab 3", "I-109", "office 12", "the library",
      "the gym", "the server room", "room 204", "the archive", "the meeting room",
      "the lounge", "room D", "the bathroom", "office 7"};
  return *names;
}

const std::vector<std::string>& Aliases() {
  static const auto* aliases = new std::vector<std::string>{
      "John's office", "the print room", "the robotics lab", "Mary's office", "the quiet room"};
  return *aliases;
}

std::string Capital(std::string text) {
  if (!text.empty() && text[0] >= 'a' && text[0] <= 'z') text[0] = static_cast<char>(text[0] - 32);
  return text;
}

// "A, B and C" with a chosen joiner for the last one.
std::string List(const std::vector<std::string>& names, const std::string& last_joiner) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? last_joiner : ", ";
    text += names[i];
  }
  return text;
}

const char* kOrdinals[] = {"first", "second", "third", "fourth", "fifth", "sixth", "seventh",
                           "eighth"};
const char* kNumbers[] = {"zero", "one", "two", "three", "four", "five", "six", "seven",
                          "eight", "nine", "ten"};

}  // namespace

int DescriptionStyles() { return 8; }

FloorDescription DescribeFloor(const SyntheticFloor& floor, uint32_t seed, int style,
                               bool reversed) {
  std::mt19937 random(seed);
  FloorDescription out;
  out.reversed = reversed;
  out.corridor_name = style == 3 ? "hallway" : "corridor";
  const Rect& corridor = floor.corridor;
  out.y = corridor.Center().y;
  out.x = reversed ? corridor.x1 - 0.4 : corridor.x0 + 0.4;
  out.yaw = reversed ? kPi : 0;

  std::vector<std::string> names = Names();
  std::shuffle(names.begin(), names.end(), random);
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    out.rooms.push_back({names[i], "", floor.rooms[i].Center()});
  }

  // Sides from the robot: facing +x, the rooms above (+y) are on its left.
  std::vector<int> left, right;
  for (size_t i = 0; i < floor.rooms.size(); ++i) {
    (floor.room_above[i] != reversed ? left : right).push_back(static_cast<int>(i));
  }
  auto along = [&](int a, int b) {
    return reversed ? floor.rooms[a].x0 > floor.rooms[b].x0 : floor.rooms[a].x0 < floor.rooms[b].x0;
  };
  std::sort(left.begin(), left.end(), along);
  std::sort(right.begin(), right.end(), along);
  auto said = [&](const std::vector<int>& side) {
    std::vector<std::string> words;
    for (int i : side) words.push_back(out.rooms[i].name);
    return words;
  };

  const std::string corridor_phrase = "the " + out.corridor_name;
  std::string text;
  switch (style) {
    case 0:  // the thesis' own phrasing
      text = absl::StrCat("Robot, you are in ", corridor_phrase, ".");
      if (!left.empty()) {
        std::vector<std::string> rest = said(left);
        rest.erase(rest.begin());
        absl::StrAppend(&text, " On your left you have ", out.rooms[left[0]].name,
                        rest.empty() ? "" : ", and then " + List(rest, " and "), ".");
      }
      if (!right.empty()) absl::StrAppend(&text, " On your right you have ", List(said(right), " and "), ".");
      break;
    case 1:  // doors counted
      text = absl::StrCat("Hello robot, we are in ", corridor_phrase, ".");
      for (int side = 0; side < 2; ++side) {
        const std::vector<int>& rooms = side == 0 ? left : right;
        for (size_t k = 0; k < rooms.size(); ++k) {
          if (k == 0) {
            absl::StrAppend(&text, " The first door on your ", side == 0 ? "left" : "right",
                            " is ", out.rooms[rooms[k]].name, ".");
          } else {
            absl::StrAppend(&text, " The ", kOrdinals[k], " one is ", out.rooms[rooms[k]].name, ".");
          }
        }
      }
      break;
    case 2:  // a count, "at your left there are"
      text = absl::StrCat("Robot, this floor is divided into ", kNumbers[floor.rooms.size()],
                          " rooms. You are at the ", out.corridor_name, ".");
      if (!left.empty()) absl::StrAppend(&text, " At your left there are ", List(said(left), " and "), ".");
      if (!right.empty()) absl::StrAppend(&text, " At your right there are ", List(said(right), " and "), ".");
      break;
    case 3:  // not in the thesis: "followed by", "right-hand side"
      text = absl::StrCat("Hi robot! We're standing in ", corridor_phrase, ".");
      if (!left.empty()) {
        std::vector<std::string> rest = said(left);
        rest.erase(rest.begin());
        absl::StrAppend(&text, " On your left is ", out.rooms[left[0]].name,
                        rest.empty() ? "" : ", followed by " + List(rest, " and "), ".");
      }
      if (!right.empty()) {
        absl::StrAppend(&text, " On the right-hand side there is ", List(said(right), " and then "), ".");
      }
      break;
    case 4:  // right before left, colons
      text = absl::StrCat("You are in ", corridor_phrase, ".");
      if (!right.empty()) absl::StrAppend(&text, " To your right: ", List(said(right), " and "), ".");
      if (!left.empty()) absl::StrAppend(&text, " To your left: ", List(said(left), " and "), ".");
      break;
    case 5:  // side headings, semicolons, "the right side has"
      text = absl::StrCat("You're in ", corridor_phrase, ".");
      if (!left.empty()) absl::StrAppend(&text, " Left side: ", absl::StrJoin(said(left), "; "), ".");
      if (!right.empty()) {
        absl::StrAppend(&text, " The right side has ", List(said(right), " and "), ".");
      }
      break;
    case 6:  // ordinals with "the last one", "there's X on your right, followed by"
      text = absl::StrCat("This is ", corridor_phrase, ".");
      if (!left.empty()) {
        absl::StrAppend(&text, " On your left, the first door is ", out.rooms[left[0]].name);
        for (size_t k = 1; k < left.size(); ++k) {
          const bool last = k + 1 == left.size() && k >= 2;
          absl::StrAppend(&text, last ? ", and the last one is " : absl::StrCat(", the ", kOrdinals[k], " is "),
                          out.rooms[left[k]].name);
        }
        absl::StrAppend(&text, ".");
      }
      if (!right.empty()) {
        std::vector<std::string> rest = said(right);
        rest.erase(rest.begin());
        absl::StrAppend(&text, " There's ", out.rooms[right[0]].name, " on your right",
                        rest.empty() ? "" : ", followed by " + List(rest, " and "), ".");
      }
      break;
    default:  // numbered and bulleted lines
      text = absl::StrCat("Robot, you are in ", corridor_phrase, ".");
      if (!left.empty()) {
        absl::StrAppend(&text, "\nRooms on the left, from nearest to farthest:");
        for (size_t k = 0; k < left.size(); ++k) {
          absl::StrAppend(&text, "\n", k + 1, ". ", Capital(out.rooms[left[k]].name));
        }
      }
      if (!right.empty()) {
        absl::StrAppend(&text, "\nRooms on the right:");
        for (int i : right) absl::StrAppend(&text, "\n- ", Capital(out.rooms[i].name));
      }
      absl::StrAppend(&text, "\n");
      break;
  }

  // An alias, a size, an object.
  const int aliased = static_cast<int>(random() % floor.rooms.size());
  out.rooms[aliased].alias = Aliases()[random() % Aliases().size()];
  if (style == 5) {
    absl::StrAppend(&text, " We call ", out.rooms[aliased].name, " ", out.rooms[aliased].alias, ".");
  } else if (style == 6) {
    absl::StrAppend(&text, " ", Capital(out.rooms[aliased].alias), " is another name for ",
                    out.rooms[aliased].name, ".");
  } else {
    absl::StrAppend(&text, " ", Capital(out.rooms[aliased].name), " is also known as ",
                    out.rooms[aliased].alias, ".");
  }
  const int sized = static_cast<int>(random() % floor.rooms.size());
  const Rect& room = floor.rooms[sized];
  if (style % 2 == 0) {
    absl::StrAppend(&text, absl::StrFormat(" %s is %d meters by %d meters.",
                                           Capital(out.rooms[sized].name),
                                           static_cast<int>(std::lround(room.x1 - room.x0)),
                                           static_cast<int>(std::lround(room.y1 - room.y0))));
  } else {
    absl::StrAppend(&text, absl::StrFormat(" %s is about %d square meters.",
                                           Capital(out.rooms[sized].name),
                                           static_cast<int>(std::lround(room.Area()))));
  }
  const int holder = static_cast<int>(random() % floor.rooms.size());
  out.object = style % 2 == 0 ? "pen" : "laptop";
  out.object_room = out.rooms[holder].name;
  if (style == 5) {
    absl::StrAppend(&text, " ", Capital(out.rooms[holder].name), " has a ", out.object,
                    " on its table.");
  } else if (style == 6) {
    absl::StrAppend(&text, " I left a ", out.object, " on the desk in ", out.rooms[holder].name,
                    ".");
  } else if (style % 2 == 0) {
    absl::StrAppend(&text, " In ", out.rooms[holder].name, " there is a pen on the desk.");
  } else {
    absl::StrAppend(&text, " There is a laptop on the table in ", out.rooms[holder].name, ".");
  }
  out.text = text;
  return out;
}

}  // namespace hyselam::testing
