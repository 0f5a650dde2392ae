#include "server/conversation/answers.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/common/text.h"
#include "server/map/words.h"

namespace hyselam::conversation {
namespace {

Vec2 PoseXY(const v1::Pose2D& pose) { return {pose.x(), pose.y()}; }

using map::MapSnapshot;
using map::PlaceInWords;

constexpr const char* kOrdinals[] = {"first", "second", "third", "fourth", "fifth",
                                     "sixth", "seventh", "eighth", "ninth", "tenth"};

std::string Ordinal(int n) {
  if (n >= 1 && n <= 10) return kOrdinals[n - 1];
  return absl::StrCat(n, "th");
}

std::string Capitalised(std::string text) {
  if (!text.empty()) text[0] = absl::ascii_toupper(static_cast<unsigned char>(text[0]));
  return text;
}

v1::Effect AnswerEffect(std::string message) {
  v1::Effect effect;
  effect.set_kind(v1::Effect::KIND_ANSWER);
  effect.set_message(Capitalised(std::move(message)));
  return effect;
}

// The place the speaking robot is in, or null.
const v1::Place* SpeakerPlace(const AnswerContext& context) {
  if (!context.speaker.pose.has_value()) return nullptr;
  return context.snapshot->PlaceAt(PoseXY(context.speaker.pose->pose()));
}

// A place by name, or null; `ambiguous` is set when several places share it.
const v1::Place* PlaceNamed(const MapSnapshot& snapshot, const std::string& name,
                            std::vector<const v1::Place*>* all = nullptr) {
  std::vector<const v1::Place*> found = snapshot.FindPlacesByName(name);
  if (all != nullptr) *all = found;
  return found.empty() ? nullptr : found.front();
}

std::vector<std::string> NeighbourWords(const MapSnapshot& snapshot, const v1::Place& place) {
  std::vector<std::string> names;
  for (const v1::Connection* connection : snapshot.ConnectionsOf(place.id())) {
    const std::string& other =
        connection->place_a() == place.id() ? connection->place_b() : connection->place_a();
    if (const v1::Place* neighbour = snapshot.FindPlace(other)) {
      const std::string text = PlaceInWords(*neighbour);
      if (std::find(names.begin(), names.end(), text) == names.end()) names.push_back(text);
    }
  }
  return names;
}

// Where a door lies for a robot at `pose`: "on your left", with its order
// among the place's doors on that side, counted along the heading.
std::string DoorFromPose(const MapSnapshot& snapshot, const std::string& place_id,
                         const v1::Connection& door, const v1::Pose2D& pose) {
  const Vec2 robot = PoseXY(pose);
  Vec2 heading{std::cos(pose.yaw()), std::sin(pose.yaw())};
  const Vec2 target = map::DoorPoint(door) - robot;
  std::string prefix;
  double forward = target.x * heading.x + target.y * heading.y;
  if (forward < -0.5) {
    prefix = "turn around, then ";
    heading = -1.0 * heading;
    forward = -forward;
  }
  const double lateral = Cross(heading, target);
  if (std::abs(lateral) < 0.75) return prefix + "go through the door ahead of you";
  const bool left = lateral > 0;
  int order = 1;
  for (const v1::Connection* other : snapshot.ConnectionsOf(place_id)) {
    if (other->id() == door.id()) continue;
    const Vec2 v = map::DoorPoint(*other) - robot;
    const double f = v.x * heading.x + v.y * heading.y;
    const double l = Cross(heading, v);
    if (std::abs(l) < 0.75 || (l > 0) != left) continue;
    if (f > -0.5 && f < forward) ++order;
  }
  return absl::StrCat(prefix, "take the ", Ordinal(order), " door on your ",
                      left ? "left" : "right");
}

std::string WhereIsPlace(const AnswerContext& context, const v1::Place& place) {
  const MapSnapshot& snapshot = *context.snapshot;
  std::string text = absl::StrFormat("%s is %s of about %.0f m2 centred at (%.1f, %.1f)",
                                     PlaceInWords(place),
                                     place.kind() == v1::PLACE_KIND_CORRIDOR ? "a corridor"
                                                                             : "a room",
                                     place.area(), place.center().x(), place.center().y());
  const std::vector<std::string> neighbours = NeighbourWords(snapshot, place);
  if (!neighbours.empty()) absl::StrAppend(&text, ", next to ", JoinWords(neighbours));
  const v1::Place* here = SpeakerPlace(context);
  if (here != nullptr && here->id() == place.id()) {
    absl::StrAppend(&text, "; we are in it now");
  } else if (here != nullptr) {
    absl::StatusOr<map::Route> route =
        map::ShortestRoute(snapshot, here->id(), place.id(), /*allow_closed=*/false);
    if (route.ok()) {
      absl::StrAppend(&text, ". From here: ",
                      RouteInWords(snapshot, *route, context.speaker.pose->pose()));
    }
  }
  return text + ".";
}

v1::Effect WhereIs(const AnswerContext& context, const std::string& subject) {
  const MapSnapshot& snapshot = *context.snapshot;
  std::vector<objects::Location> found =
      objects::Locate(snapshot, *context.dictionary, subject);
  std::vector<const v1::Place*> places;
  PlaceNamed(snapshot, subject, &places);
  if (!places.empty() && (found.empty() || SameName(subject, map::DisplayName(*places[0])))) {
    v1::Effect effect = AnswerEffect(WhereIsPlace(context, *places[0]));
    for (const v1::Place* place : places) effect.add_place_ids(place->id());
    if (places.size() > 1) {
      effect.set_message(absl::StrCat(effect.message(), " ", places.size() - 1,
                                      " other place(s) have that name too."));
    }
    return effect;
  }
  for (const RobotOnMap& robot : context.robots) {
    if (SameName(robot.name, subject) || SameName("robot " + robot.name, subject)) {
      const v1::Place* place = snapshot.FindPlace(robot.pose.place_id());
      v1::Effect effect = AnswerEffect(absl::StrFormat(
          "Robot %s is %s, at (%.1f, %.1f).", robot.name,
          place != nullptr ? "in " + PlaceInWords(*place) : "in no known place",
          robot.pose.pose().x(), robot.pose.pose().y()));
      if (place != nullptr) effect.add_place_ids(place->id());
      return effect;
    }
  }
  if (found.empty()) {
    return AnswerEffect(absl::StrCat("I do not know where ", StripArticle(subject),
                                     " is: nobody has told me about it on this map."));
  }
  constexpr size_t kMaxListed = 5;
  std::vector<std::string> sentences;
  v1::Effect effect;
  for (size_t i = 0; i < found.size() && i < kMaxListed; ++i) {
    sentences.push_back(found[i].sentence);
    effect.add_object_ids(found[i].object->id());
    if (found[i].place != nullptr) effect.add_place_ids(found[i].place->id());
  }
  std::string text = JoinWords(sentences);
  if (found.size() > kMaxListed) {
    absl::StrAppend(&text, ", and ", found.size() - kMaxListed, " more");
  }
  v1::Effect answer = AnswerEffect(text + ".");
  answer.mutable_object_ids()->Swap(effect.mutable_object_ids());
  answer.mutable_place_ids()->Swap(effect.mutable_place_ids());
  return answer;
}

v1::Effect WhatIsIn(const AnswerContext& context, const std::string& subject) {
  const MapSnapshot& snapshot = *context.snapshot;
  const v1::Place* place = PlaceNamed(snapshot, subject);
  if (place == nullptr && (SameName(subject, "here") || SameName(subject, "this place") ||
                           SameName(subject, "this room"))) {
    place = SpeakerPlace(context);
  }
  if (place == nullptr) {
    return AnswerEffect(absl::StrCat("I know no place called ", StripArticle(subject), "."));
  }
  std::vector<const v1::ObjectInstance*> inside = objects::ObjectsIn(snapshot, place->id());
  v1::Effect effect;
  if (inside.empty()) {
    effect = AnswerEffect(absl::StrCat("I know of nothing in ", PlaceInWords(*place), "."));
  } else {
    std::vector<std::string> parts;
    for (const v1::ObjectInstance* object : inside) {
      objects::Location where = objects::LocationOf(snapshot, *object);
      std::string part = "a " + object->name();
      if (!where.chain.empty()) {
        absl::StrAppend(&part, " ", objects::RelationText(where.relations.front().word()),
                        " the ", where.chain.front()->name());
      }
      parts.push_back(part);
      effect.add_object_ids(object->id());
    }
    v1::Effect answer = AnswerEffect(
        absl::StrCat("In ", PlaceInWords(*place), " there is ", JoinWords(parts), "."));
    answer.mutable_object_ids()->Swap(effect.mutable_object_ids());
    effect = std::move(answer);
  }
  effect.add_place_ids(place->id());
  return effect;
}

v1::Effect WhereAmI(const AnswerContext& context) {
  if (!context.speaker.pose.has_value()) {
    return AnswerEffect(context.speaker.robot_id.empty()
                            ? "I cannot tell: no robot heard this, so I have no pose to go by."
                            : "I do not know: I have no pose on this map yet.");
  }
  const v1::Pose2D& pose = context.speaker.pose->pose();
  const v1::Place* place = SpeakerPlace(context);
  if (place == nullptr) {
    return AnswerEffect(absl::StrFormat(
        "I am at (%.1f, %.1f), outside every place of this map.", pose.x(),
        pose.y()));
  }
  v1::Effect effect = AnswerEffect(absl::StrFormat("We are in %s, at (%.1f, %.1f).",
                                                   PlaceInWords(*place), pose.x(),
                                                   pose.y()));
  effect.add_place_ids(place->id());
  return effect;
}

v1::Effect WhatIsThisPlace(const AnswerContext& context) {
  const v1::Place* place = SpeakerPlace(context);
  if (place == nullptr) return WhereAmI(context);
  std::string text;
  if (place->words().empty()) {
    text = absl::StrFormat(
        "This is %s of about %.0f m2 that nobody has named yet. What is it called?",
        place->kind() == v1::PLACE_KIND_CORRIDOR ? "a corridor" : "a room", place->area());
  } else {
    text = absl::StrFormat("This is %s, %s of about %.0f m2", PlaceInWords(*place),
                           place->kind() == v1::PLACE_KIND_CORRIDOR ? "a corridor" : "a room",
                           place->area());
    std::vector<std::string> aliases;
    for (const v1::Word& word : place->words()) {
      if (word.role() == v1::WORD_ROLE_ALIAS) aliases.push_back(word.text());
    }
    if (!aliases.empty()) absl::StrAppend(&text, ", also known as ", JoinWords(aliases));
    const v1::Word* name = map::NameWord(*place);
    if (name != nullptr && !name->confirmed()) {
      absl::StrAppend(&text, " (my guess from a description: say \"yes, that is right\" "
                             "to confirm)");
    }
    text += ".";
  }
  v1::Effect effect = AnswerEffect(text);
  effect.add_place_ids(place->id());
  return effect;
}

v1::Effect Route(const AnswerContext& context, const v1::Question& question) {
  const MapSnapshot& snapshot = *context.snapshot;
  const v1::Place* from = nullptr;
  if (question.from().empty()) {
    from = SpeakerPlace(context);
    if (from == nullptr) {
      return AnswerEffect(
          "I do not know where we are on this map, so I cannot give directions from here: "
          "ask \"how do I get to X from Y\".");
    }
  } else {
    from = PlaceNamed(snapshot, question.from());
    if (from == nullptr) {
      return AnswerEffect(absl::StrCat("I know no place called ", question.from(), "."));
    }
  }
  const v1::Place* to = PlaceNamed(snapshot, question.to());
  if (to == nullptr) {
    // "How do I get to the printer?": to the place the object is in.
    for (const objects::Location& found : objects::Locate(snapshot, *context.dictionary,
                                                          question.to())) {
      if (found.place != nullptr) {
        to = found.place;
        break;
      }
    }
  }
  if (to == nullptr) {
    return AnswerEffect(absl::StrCat("I know no place or object called ", question.to(), "."));
  }
  v1::Effect effect;
  if (from->id() == to->id()) {
    effect = AnswerEffect(absl::StrCat("We are already in ", PlaceInWords(*to), "."));
  } else {
    absl::StatusOr<map::Route> route =
        map::ShortestRoute(snapshot, from->id(), to->id(), /*allow_closed=*/false);
    if (!route.ok()) {
      effect = AnswerEffect(absl::StrCat("I know no way from ", PlaceInWords(*from), " to ",
                                         PlaceInWords(*to), " through open doors."));
    } else {
      std::optional<v1::Pose2D> pose;
      if (question.from().empty()) pose = context.speaker.pose->pose();
      effect = AnswerEffect(RouteInWords(snapshot, *route, pose) + ".");
      for (const map::RouteLeg& leg : route->legs) effect.add_place_ids(leg.place_id);
      return effect;
    }
  }
  effect.add_place_ids(to->id());
  return effect;
}

v1::Effect Unnamed(const AnswerContext& context) {
  std::vector<const v1::Place*> unnamed = context.snapshot->Unnamed();
  if (unnamed.empty()) return AnswerEffect("Every place on this map has a name.");
  std::vector<std::string> parts;
  v1::Effect effect;
  for (const v1::Place* place : unnamed) {
    parts.push_back(absl::StrFormat("%s (%.0f m2 at %.1f, %.1f)", place->id(), place->area(),
                                    place->center().x(), place->center().y()));
    effect.add_place_ids(place->id());
  }
  v1::Effect answer = AnswerEffect(absl::StrCat(unnamed.size(), " place",
                                                unnamed.size() == 1 ? " has" : "s have",
                                                " no name: ", JoinWords(parts), "."));
  answer.mutable_place_ids()->Swap(effect.mutable_place_ids());
  return answer;
}

v1::Effect Count(const AnswerContext& context, const std::string& counted) {
  std::string what = ToLower(counted.empty() ? "places" : counted);
  std::string singular = what;
  if (singular.size() > 1 && singular.back() == 's') singular.pop_back();
  int count = 0;
  for (const auto& [id, place] : context.snapshot->places()) {
    if (place.kind() == v1::PLACE_KIND_VIRTUAL) continue;
    bool counts = false;
    if (singular == "place" || singular == "area" || singular == "space") {
      counts = true;
    } else if (singular == "room") {
      counts = place.kind() != v1::PLACE_KIND_CORRIDOR;
    } else if (singular == "corridor" || singular == "hallway" || singular == "hall") {
      counts = place.kind() == v1::PLACE_KIND_CORRIDOR;
    } else {
      counts = ToLower(place.category()) == singular;
      for (const v1::Word& word : place.words()) {
        counts |= ToLower(word.text()).find(singular) != std::string::npos;
      }
    }
    count += counts ? 1 : 0;
  }
  const std::string noun = count == 1 ? singular : (what.back() == 's' ? what : what + "s");
  return AnswerEffect(absl::StrCat("There ", count == 1 ? "is " : "are ", count, " ", noun,
                                   " on this map."));
}

}  // namespace

std::string JoinWords(const std::vector<std::string>& items) {
  std::string text;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) text += i + 1 == items.size() ? " and " : ", ";
    text += items[i];
  }
  return text;
}

std::string RouteInWords(const MapSnapshot& snapshot, const map::Route& route,
                         const std::optional<v1::Pose2D>& pose) {
  if (route.legs.size() < 2) return "we are there already";
  std::vector<std::string> steps;
  for (size_t i = 1; i < route.legs.size(); ++i) {
    const v1::Place* from = snapshot.FindPlace(route.legs[i - 1].place_id);
    const v1::Place* to = snapshot.FindPlace(route.legs[i].place_id);
    const v1::Connection* door = snapshot.FindConnection(route.legs[i].via_connection_id);
    if (from == nullptr || to == nullptr || door == nullptr) continue;
    std::string step;
    if (i == 1) {
      const bool robot_inside =
          pose.has_value() &&
          snapshot.PlaceAt(PoseXY(*pose)) == from;
      if (robot_inside) {
        step = absl::StrCat(DoorFromPose(snapshot, from->id(), *door, *pose), " out of ",
                            PlaceInWords(*from), " into ", PlaceInWords(*to));
      } else {
        step = absl::StrCat("leave ", PlaceInWords(*from), " through the door into ",
                            PlaceInWords(*to));
      }
    } else {
      step = absl::StrCat("then through the door into ", PlaceInWords(*to));
    }
    steps.push_back(step);
  }
  std::string text;
  for (size_t i = 0; i < steps.size(); ++i) {
    if (i > 0) text += ", ";
    text += steps[i];
  }
  // From where the robot stands when it is in the first place, else from
  // that place's centre.
  double length = route.length;
  const v1::Place* first = snapshot.FindPlace(route.legs.front().place_id);
  if (pose.has_value() && first != nullptr && snapshot.PlaceAt(PoseXY(*pose)) == first) {
    length = 0;
    Vec2 at = PoseXY(*pose);
    for (size_t i = 1; i < route.legs.size(); ++i) {
      const v1::Connection* door = snapshot.FindConnection(route.legs[i].via_connection_id);
      if (door == nullptr) continue;
      length += Distance(at, map::DoorPoint(*door));
      at = map::DoorPoint(*door);
    }
    if (const v1::Place* last = snapshot.FindPlace(route.legs.back().place_id)) {
      length += Distance(at, map::ToVec2(last->center()));
    }
  }
  absl::StrAppend(&text, absl::StrFormat(" (about %.0f m)", length));
  return text;
}

v1::Effect Answer(const AnswerContext& context, const v1::Question& question) {
  switch (question.kind()) {
    case v1::Question::KIND_WHERE_IS:
    case v1::Question::KIND_WHERE_IS_ROBOT:
      return WhereIs(context, question.subject());
    case v1::Question::KIND_WHAT_IS_IN:
      return WhatIsIn(context, question.subject());
    case v1::Question::KIND_WHERE_AM_I:
      return WhereAmI(context);
    case v1::Question::KIND_ROUTE:
      return Route(context, question);
    case v1::Question::KIND_UNNAMED_PLACES:
      return Unnamed(context);
    case v1::Question::KIND_COUNT_PLACES:
      return Count(context, question.counted());
    case v1::Question::KIND_WHAT_IS_THIS_PLACE:
      return WhatIsThisPlace(context);
    default:
      return AnswerEffect("I did not understand the question.");
  }
}

}  // namespace hyselam::conversation
