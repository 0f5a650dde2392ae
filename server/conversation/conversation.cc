#include "server/conversation/conversation.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/common/text.h"
#include "server/common/time_util.h"
#include "server/conversation/answers.h"
#include "server/conversation/dialogue.h"
#include "server/conversation/statements.h"
#include "server/gr2to/glass_wall.h"
#include "server/language/parser.h"
#include "server/map/description_merge.h"
#include "server/map/edits.h"
#include "server/map/side_view.h"
#include "server/map/words.h"
#include "server/merge/topo_merge.h"

namespace hyselam::conversation {
namespace {

using map::MapSnapshot;

constexpr char kMerged[] = "merged";
constexpr char kApplied[] = "applied";
constexpr char kPending[] = "pending";
constexpr char kRefused[] = "refused";
constexpr char kUndone[] = "undone";

v1::Effect MakeEffect(v1::Effect::Kind kind, std::string message) {
  v1::Effect effect;
  effect.set_kind(kind);
  effect.set_message(std::move(message));
  return effect;
}

storage::MapChange NoChange(const MapSnapshot& snapshot) {
  storage::MapChange change;
  change.base_version = snapshot.version();
  return change;
}

// True when a description says something that can place it on the map: the
// robot's own place, directions, sizes or connections.
bool CanBePlaced(const v1::HumanGraph& graph) {
  if (!graph.robot_place().empty() || graph.connections_size() > 0) return true;
  for (const v1::HumanPlace& place : graph.places()) {
    if (place.direction() != v1::DIRECTION_UNSPECIFIED || place.has_size() ||
        place.robot_is_here()) {
      return true;
    }
  }
  return false;
}

std::vector<std::string> PlaceNames(const v1::HumanGraph& graph) {
  std::vector<std::string> names;
  for (const v1::HumanPlace& place : graph.places())
    names.push_back(place.name());
  return names;
}

bool UnderstoodNothing(const v1::ParseResult& parse) {
  return parse.description().places().empty() && parse.namings().empty() &&
         parse.virtual_places().empty() && parse.glass_walls().empty() &&
         parse.objects().empty() && parse.questions().empty() &&
         parse.missions().empty() && parse.confirmations().empty() &&
         parse.denied().empty() && parse.answered().empty() &&
         parse.declined().empty();
}

// Long enough to be a description rather than a greeting or a remark.
bool LongMessage(const std::string& text) {
  constexpr int kWords = 20;
  return std::count(text.begin(), text.end(), ' ') >= kWords;
}

// The door at `order` on `side` (negative counts from the far end; 0 for
// the only door of a side), or null.
const map::SeenDoor* DoorAt(const std::vector<map::SeenDoor>& doors,
                            v1::Direction side, int order) {
  if (side != v1::DIRECTION_LEFT && side != v1::DIRECTION_RIGHT) return nullptr;
  const map::SeenDoor* only = nullptr;
  int on_side = 0;
  for (const map::SeenDoor& door : doors) {
    if (door.side != side) continue;
    if (order != 0 && (door.order == order || door.order_from_end == order))
      return &door;
    only = &door;
    ++on_side;
  }
  // "the one on your right", where there is one.
  return order == 0 && on_side == 1 ? only : nullptr;
}

int DoorsOn(const std::vector<map::SeenDoor>& doors, v1::Direction side) {
  return static_cast<int>(
      std::count_if(doors.begin(), doors.end(),
                    [&](const map::SeenDoor& d) { return d.side == side; }));
}

// True when some door of `side` leads to a place with a name.
bool SideHasName(const MapSnapshot& snapshot,
                 const std::vector<map::SeenDoor>& doors, v1::Direction side) {
  return std::any_of(doors.begin(), doors.end(), [&](const map::SeenDoor& d) {
    const v1::Place* place = snapshot.FindPlace(d.place_id);
    return d.side == side && place != nullptr && map::IsNamed(*place);
  });
}

// "the first door on your right" for a place behind one of `doors`, else
// the place in words.
std::string DoorOrPlaceInWords(const std::vector<map::SeenDoor>& doors,
                               const v1::Place& place) {
  for (const map::SeenDoor& door : doors) {
    if (door.place_id != place.id()) continue;
    return map::DoorWords(door, DoorsOn(doors, door.side));
  }
  return map::PlaceInWords(place);
}

// True when the words of `part` come in `whole` in a row ("reception" in
// "Reception 9").
bool ContainsWords(absl::string_view whole, absl::string_view part) {
  const std::string w =
      absl::StrCat(" ", absl::AsciiStrToLower(StripArticle(whole)), " ");
  const std::string p =
      absl::StrCat(" ", absl::AsciiStrToLower(StripArticle(part)), " ");
  return p.size() > 2 && absl::StrContains(w, p);
}

// True when `said` at `door` is the door's name said in part ("reception"
// for Reception 9).
bool SaidShort(const MapSnapshot& snapshot, const map::SeenDoor& door,
               const v1::HumanPlace& said) {
  const v1::Place* place = snapshot.FindPlace(door.place_id);
  const v1::Word* name = place == nullptr ? nullptr : map::NameWord(*place);
  return name != nullptr && !SameName(name->text(), said.name()) &&
         ContainsWords(name->text(), said.name());
}

bool SaidAs(const v1::HumanPlace& said, absl::string_view text) {
  if (SameName(said.name(), text)) return true;
  for (const std::string& alias : said.aliases()) {
    if (SameName(alias, text)) return true;
  }
  return false;
}

// True when `said` at the door of `place_id` changes what the map has: the
// room has another name, or a merge put the name on another room.
bool CorrectsDoor(const MapSnapshot& snapshot, const std::string& place_id,
                  const v1::HumanPlace& said) {
  const v1::Place* place = snapshot.FindPlace(place_id);
  if (place == nullptr) return false;
  const v1::Word* name = map::NameWord(*place);
  // "reception" for the door of "Reception 9" is the same room said short.
  if (name != nullptr && !name->text().empty() && !SaidAs(said, name->text()) &&
      !ContainsWords(name->text(), said.name())) {
    return true;
  }
  for (const v1::Place* other : snapshot.FindPlacesByName(said.name())) {
    if (other->id() != place_id) return true;
  }
  return false;
}

// The sides `graph` lists again whole: one name per door, at positions 1 to
// n in order, where some door of the side has a name already (a side named
// for the first time is merged).
std::set<v1::Direction> SidesListedWhole(
    const MapSnapshot& snapshot, const std::vector<map::SeenDoor>& doors,
    const v1::HumanGraph& graph) {
  std::set<v1::Direction> whole;
  for (v1::Direction side : {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT}) {
    std::vector<int> orders;
    for (const v1::HumanPlace& p : graph.places()) {
      if (p.direction() == side && !p.robot_is_here())
        orders.push_back(p.order());
    }
    const int on_side = DoorsOn(doors, side);
    const bool named = SideHasName(snapshot, doors, side);
    bool in_order = static_cast<int>(orders.size()) == on_side && on_side > 0;
    for (size_t i = 0; in_order && i < orders.size(); ++i) {
      in_order = orders[i] == static_cast<int>(i) + 1;
    }
    if (in_order && named) whole.insert(side);
  }
  return whole;
}

// `place` without the words a merge guessed for it that the person did not
// say again: they are what the correction replaces.
v1::Place WithoutMergedWords(const v1::Place& place,
                             const v1::HumanPlace& said) {
  v1::Place kept = place;
  kept.clear_words();
  for (const v1::Word& word : place.words()) {
    if (word.source() == v1::WORD_SOURCE_MERGE && !word.confirmed() &&
        !SaidAs(said, word.text()))
      continue;
    *kept.add_words() = word;
  }
  return kept;
}

// One Converse call: the speaker, the map as it evolves, and the response
// being built.
class Conversation {
 public:
  Conversation(const ConversationParts& parts, SnapshotPtr snapshot,
               Speaker speaker, const std::string& text,
               v1::ConverseResponse* response,
               std::vector<v1::StoredDescription> asked)
      : parts_(parts),
        latest_(std::move(snapshot)),
        speaker_(std::move(speaker)),
        text_(text),
        response_(response),
        asked_(std::move(asked)) {}

  absl::Status Run(const v1::ParseResult& parse) {
    // Answers to what was asked first: the rest of the description is
    // what they did not cover.
    v1::HumanGraph rest = parse.description();
    RETURN_IF_ERROR(TakeAnswers(parse, &rest));
    for (const v1::HumanPlace& denied : parse.denied())
      RETURN_IF_ERROR(Deny(denied));
    RETURN_IF_ERROR(CorrectDoors(&rest));
    if (rest.places_size() > 0) {
      RETURN_IF_ERROR(Describe(rest));
      RETURN_IF_ERROR(AskBack(rest));
    } else if (UnderstoodNothing(parse) && LongMessage(text_) &&
               speaker_.pose.has_value()) {
      // A long message of which nothing was understood was most likely a
      // description: the rooms of each side are asked for instead.
      told_ = NewDescription();
      told_->set_status(kPending);
      told_->set_reason("nothing of it was understood");
      RETURN_IF_ERROR(AskBack(v1::HumanGraph()));
    }
    if (doors_corrected_ && !doors_listed_ && speaker_.pose.has_value()) {
      Add(MakeEffect(
          v1::Effect::KIND_NOTE,
          absl::StrCat("Now, seen from where I stand, ",
                       SidesInWords(*latest_, speaker_.pose->pose()), ".")));
    }
    for (const v1::Naming& naming : parse.namings()) {
      RETURN_IF_ERROR(ApplyStatement([&](const MapSnapshot& snapshot) {
        return NameHere(snapshot, naming, speaker_);
      }));
    }
    for (const v1::VirtualPlaceStatement& statement : parse.virtual_places()) {
      const std::string id = NewId(kPlaceIdPrefix);
      RETURN_IF_ERROR(ApplyStatement([&](const MapSnapshot& snapshot) {
        return AddVirtualPlace(snapshot, statement, speaker_, id);
      }));
    }
    for (const v1::GlassWallStatement& statement : parse.glass_walls()) {
      RETURN_IF_ERROR(GlassWall(statement));
    }
    if (names_changed_) RETURN_IF_ERROR(RetryPending());
    if (!parse.objects().empty()) {
      RETURN_IF_ERROR(
          Objects({parse.objects().begin(), parse.objects().end()}));
    }
    // A "no" or "yes" said with a description or a denial of its own ("No,
    // Dave, no: I'll tell you myself. Left-hand side, ...") is the speaker's
    // manner, not a verdict on the merge the message itself just made.
    const bool described =
        parse.description().places_size() > 0 || parse.denied_size() > 0;
    for (const v1::Confirmation& confirmation : parse.confirmations()) {
      if (described) break;
      RETURN_IF_ERROR(Confirm(confirmation));
    }
    if (!parse.questions().empty()) {
      AnswerContext answers;
      answers.snapshot = latest_.get();
      const objects::Dictionary& dictionary = Dictionary();
      answers.dictionary = &dictionary;
      answers.speaker = speaker_;
      if (parts_.robots) answers.robots = parts_.robots();
      for (const v1::Question& question : parse.questions()) {
        Add(conversation::Answer(answers, question));
      }
    }
    for (const v1::Mission& mission : parse.missions()) {
      *response_->add_missions() = mission;
      Add(MakeEffect(v1::Effect::KIND_NOTE,
                     absl::StrCat("I passed the mission on to the planners (",
                                  mission.goals_size(), " goal",
                                  mission.goals_size() == 1 ? "" : "s", ").")));
    }
    Reply(parse);
    response_->set_map_version(latest_->version());
    return absl::OkStatus();
  }

 private:
  void Add(v1::Effect effect) { *response_->add_effects() = std::move(effect); }

  absl::Status Commit(const Mutation& mutation) {
    ASSIGN_OR_RETURN(latest_, parts_.map->Commit(mutation));
    return absl::OkStatus();
  }

  // Merges `request` on the snapshot current at commit time and commits
  // the change; `told`, when given, is stored with it as merged. TopoMerg's
  // refusal (FAILED_PRECONDITION) changes nothing: `refused` says why and
  // the result is empty.
  absl::StatusOr<std::optional<map::DescriptionMerge>> CommitMerge(
      const map::MergeRequest& request, const v1::StoredDescription* told,
      absl::Status* refused) {
    const config::MergeOptions options =
        merge::WithDefaults(parts_.merge_options);
    std::optional<map::DescriptionMerge> merged;
    RETURN_IF_ERROR(Commit(
        [&](const MapSnapshot& snapshot) -> absl::StatusOr<storage::MapChange> {
          const auto merge_start = std::chrono::steady_clock::now();
          absl::StatusOr<map::DescriptionMerge> result =
              map::MergeDescription(snapshot, request, options);
          if (parts_.merge_timer) parts_.merge_timer(merge_start);
          if (absl::IsFailedPrecondition(result.status())) {
            *refused = result.status();
            merged.reset();
            return NoChange(snapshot);
          }
          RETURN_IF_ERROR(result.status());
          merged = *std::move(result);
          if (told == nullptr) return merged->change;
          if (map::IsEmpty(merged->change)) {
            merged->report.set_version(0);
            return merged->change;
          }
          v1::StoredDescription stored = *told;
          stored.set_status(kMerged);
          *stored.mutable_merge() = merged->report;
          merged->change.told = stored;
          return merged->change;
        }));
    return merged;
  }

  template <typename Compute>
  absl::Status ApplyStatement(Compute compute) {
    StatementResult result;
    RETURN_IF_ERROR(Commit(
        [&](const MapSnapshot& snapshot) -> absl::StatusOr<storage::MapChange> {
          result = compute(snapshot);
          return result.change;
        }));
    if (!map::IsEmpty(result.change)) names_changed_ = true;
    Add(std::move(result.effect));
    return absl::OkStatus();
  }

  // TopoMerg's problem for `graph`, told by this speaker from `pose`.
  map::MergeRequest MergeRequestFor(
      const v1::HumanGraph& graph, const std::string& description_id,
      const std::optional<v1::RobotPose>& pose) const {
    map::MergeRequest request;
    request.graph = graph;
    request.pose = pose;
    request.speaker = speaker_.who;
    request.description_id = description_id;
    request.text = text_;
    return request;
  }

  v1::StoredDescription NewDescription() const {
    v1::StoredDescription told;
    told.set_id(NewId(kDescriptionIdPrefix));
    told.set_text(text_);
    told.set_speaker(speaker_.who);
    return told;
  }

  absl::Status Describe(const v1::HumanGraph& graph) {
    v1::StoredDescription told = NewDescription();
    *told.mutable_graph() = graph;

    // Places the map already knows by name: only their words change.
    std::optional<StatementResult> known;
    RETURN_IF_ERROR(Commit(
        [&](const MapSnapshot& snapshot) -> absl::StatusOr<storage::MapChange> {
          known = DescribeKnownPlaces(snapshot, graph, speaker_);
          return known.has_value() ? known->change : NoChange(snapshot);
        }));
    if (known.has_value()) {
      names_changed_ |= !map::IsEmpty(known->change);
      Add(std::move(known->effect));
      told.set_status(kApplied);
      return parts_.descriptions->Put(told);
    }
    if (!CanBePlaced(graph)) {
      const std::string reason =
          absl::StrCat("I do not know where ", JoinWords(PlaceNames(graph)),
                       " is on this map yet");
      Add(MakeEffect(
          v1::Effect::KIND_PENDING,
          absl::StrCat(
              reason,
              ": I will remember what you said and use it once a place "
              "gets that name (name it where a robot stands in it, or "
              "describe where it is).")));
      told.set_status(kPending);
      told.set_reason(reason);
      return parts_.descriptions->Put(told);
    }

    absl::Status refused;
    ASSIGN_OR_RETURN(
        std::optional<map::DescriptionMerge> merged,
        CommitMerge(MergeRequestFor(graph, told.id(), speaker_.pose), &told,
                    &refused));
    if (!refused.ok()) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     absl::StrCat("I could not merge your description: ",
                                  refused.message(), ".")));
      response_->mutable_merge()->add_conflicts(std::string(refused.message()));
      told.set_status(kRefused);
      told.set_reason(std::string(refused.message()));
      return parts_.descriptions->Put(told);
    }
    const v1::MergeReport& report = merged->report;
    *response_->mutable_merge() = report;
    unplaced_ = merged->unmatched;
    unplaced_.insert(unplaced_.end(), merged->ambiguous.begin(),
                     merged->ambiguous.end());
    if (!map::IsEmpty(merged->change)) told_ = *merged->change.told;
    std::vector<std::string> named, named_elsewhere;
    std::set<std::string> beside;  // the places behind the robot's doors
    if (speaker_.pose.has_value()) {
      for (const map::SeenDoor& door :
           map::SideView(*latest_, speaker_.pose->pose()))
        beside.insert(door.place_id);
    }
    v1::Effect stored = MakeEffect(v1::Effect::KIND_STORED, "");
    for (const v1::MergeMatch& match : report.matches()) {
      if (match.place_ids().empty()) continue;
      named.push_back(match.human_place());
      if (!beside.count(match.place_ids(0)))
        named_elsewhere.push_back(match.human_place());
      for (const std::string& id : match.place_ids()) stored.add_place_ids(id);
      for (const std::string& disagreement : match.disagreements()) {
        Add(MakeEffect(v1::Effect::KIND_NOTE,
                       absl::StrCat("About ", match.human_place(), ": ",
                                    disagreement, ".")));
      }
    }
    if (!named.empty()) {
      names_changed_ = true;
      // Door by door from where the robot stands, when it stands somewhere:
      // a name on the wrong door shows at once.
      const std::string sides =
          speaker_.pose.has_value()
              ? SidesInWords(*latest_, speaker_.pose->pose())
              : "";
      doors_listed_ = !sides.empty();
      stored.set_message(absl::StrCat(
          "From your description I named ", named.size(),
          named.size() == 1 ? " place" : " places",
          sides.empty()
              ? absl::StrCat(": ", JoinWords(named))
              : absl::StrCat(
                    ". Seen from where I stand, ", sides,
                    named_elsewhere.empty()
                        ? ""
                        : absl::StrCat("; and ", JoinWords(named_elsewhere))),
          report.anchored()
              ? ""
              : " (without knowing where I stand, so with less confidence)",
          ". Say \"yes, that is right\" to confirm, or correct me (\"no, the "
          "second on the "
          "left is ...\")."));
      Add(std::move(stored));
    }
    for (const std::string& conflict : report.conflicts()) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT, absl::StrCat(conflict, ".")));
    }
    if (!merged->unmatched.empty()) {
      Add(MakeEffect(
          v1::Effect::KIND_PENDING,
          absl::StrCat("I could not find ", JoinWords(merged->unmatched),
                       " on the map.")));
    }
    if (map::IsEmpty(merged->change)) {
      told.set_status(kPending);
      told.set_reason("nothing of the description matched the map");
      *told.mutable_merge() = report;
      told_ = told;
      return parts_.descriptions->Put(told);
    }
    return absl::OkStatus();
  }

  // The questions about what the description left open, asked in the
  // reply and kept on the description until answered. Questions asked
  // this speaker before are withdrawn: the newest description is the one
  // talked about.
  absl::Status AskBack(const v1::HumanGraph& graph) {
    if (!told_.has_value()) return absl::OkStatus();
    std::vector<std::string> ids;
    for (int i = 0; i < kMaxQuestions; ++i)
      ids.push_back(NewId(kQuestionIdPrefix));
    std::vector<v1::OpenQuestion> questions =
        AskAfterDescription(*latest_, graph, unplaced_, speaker_.pose, speaker_.who, ids,
                            merge::WithDefaults(parts_.merge_options).min_name_likelihood());
    for (v1::StoredDescription& before : asked_) {
      if (before.id() == told_->id() || before.questions().empty()) continue;
      before.clear_questions();
      RETURN_IF_ERROR(parts_.descriptions->Put(before));
    }
    asked_.clear();
    if (questions.empty()) return absl::OkStatus();
    told_->clear_questions();
    for (const v1::OpenQuestion& q : questions) *told_->add_questions() = q;
    if (speaker_.pose.has_value()) *told_->mutable_pose() = *speaker_.pose;
    RETURN_IF_ERROR(parts_.descriptions->Put(*told_));
    for (const v1::OpenQuestion& q : questions) *response_->add_questions() = q;
    return absl::OkStatus();
  }

  // Applies the answers the parse found to open questions, and drops the
  // questions answered or declined from their descriptions. Places that
  // answered are taken out of `rest`.
  absl::Status TakeAnswers(const v1::ParseResult& parse, v1::HumanGraph* rest) {
    const std::set<std::string> answered(parse.answered().begin(),
                                         parse.answered().end());
    const std::set<std::string> declined(parse.declined().begin(),
                                         parse.declined().end());
    if (answered.empty() && declined.empty()) return absl::OkStatus();
    std::set<std::string> used_places;
    for (v1::StoredDescription& told : asked_) {
      bool changed = false;
      std::vector<v1::OpenQuestion> still_open;
      for (const v1::OpenQuestion& q : told.questions()) {
        if (declined.count(q.id())) {
          Add(MakeEffect(
              v1::Effect::KIND_NOTE,
              absl::StrCat("All right, I leave that open (", q.text(), ").")));
          changed = true;
          continue;
        }
        if (!answered.count(q.id())) {
          still_open.push_back(q);
          continue;
        }
        changed = true;
        if (q.kind() == v1::OpenQuestion::KIND_NAMES_OF_SIDE) {
          RETURN_IF_ERROR(AnswerSide(told, q, parse, &used_places));
          continue;
        }
        const v1::HumanPlace* place = AnsweringPlace(parse, q);
        if (place == nullptr) continue;
        used_places.insert(NameKey(place->name()));
        RETURN_IF_ERROR(Answer(told, q, *place));
      }
      if (!changed) continue;
      told.clear_questions();
      for (v1::OpenQuestion& q : still_open)
        *told.add_questions() = std::move(q);
      RETURN_IF_ERROR(parts_.descriptions->Put(told));
    }
    v1::HumanGraph kept = *rest;
    kept.clear_places();
    for (const v1::HumanPlace& p : rest->places()) {
      if (!used_places.count(NameKey(p.name())) || p.robot_is_here())
        *kept.add_places() = p;
    }
    // Only the robot's own place left: nothing more was described.
    bool described = false;
    for (const v1::HumanPlace& p : kept.places())
      described |= !p.robot_is_here();
    if (!described) kept.clear_places();
    *rest = std::move(kept);
    return absl::OkStatus();
  }

  // "Shubb is not a room", "the first on the right is not the lift": the
  // name comes off the rooms a merge put it on (on that side, at that
  // door, when said), and questions about where it is are withdrawn. A
  // name a person confirmed stays, and the reply says so.
  absl::Status Deny(const v1::HumanPlace& denied) {
    std::vector<map::SeenDoor> doors;
    if (speaker_.pose.has_value())
      doors = map::SideView(*latest_, speaker_.pose->pose());
    const map::SeenDoor* door =
        DoorAt(doors, denied.direction(), denied.order());
    // "The fifth on the right is not the lift" where there is no fifth
    // door: nothing is taken off the other doors of that side.
    if (denied.order() != 0 && door == nullptr) {
      Add(MakeEffect(
          v1::Effect::KIND_NOTE,
          absl::StrCat("I see no such door, so I changed nothing about ",
                       denied.name(), ".")));
      return absl::OkStatus();
    }
    std::vector<std::string> took_from, kept_on;
    RETURN_IF_ERROR(Commit([&](const MapSnapshot& snapshot)
                               -> absl::StatusOr<storage::MapChange> {
      took_from.clear();
      kept_on.clear();
      storage::MapChange change = map::ChangeOn(snapshot, "description");
      for (const v1::Place* place : snapshot.FindPlacesByName(denied.name())) {
        const bool on_side = std::any_of(
            doors.begin(), doors.end(), [&](const map::SeenDoor& d) {
              return d.place_id == place->id() && d.side == denied.direction();
            });
        if (door != nullptr ? door->place_id != place->id()
                            : (denied.direction() == v1::DIRECTION_LEFT ||
                               denied.direction() == v1::DIRECTION_RIGHT) &&
                                  !on_side) {
          continue;
        }
        const v1::Word* word = map::FindWord(*place, denied.name());
        if (word == nullptr) continue;
        if (word->confirmed()) {
          kept_on.push_back(DoorOrPlaceInWords(doors, *place));
          continue;
        }
        v1::Place edited = *place;
        map::RemoveWord(&edited, denied.name());
        *edited.mutable_updated() = NowTimestamp();
        *change.delta.add_places_changed() = std::move(edited);
        took_from.push_back(DoorOrPlaceInWords(doors, *place));
      }
      return change;
    }));
    const bool sided = denied.direction() == v1::DIRECTION_LEFT ||
                       denied.direction() == v1::DIRECTION_RIGHT;
    std::string message = absl::StrCat(
        "All right: ", denied.name(), " is not ",
        door != nullptr ? map::DoorWords(*door, DoorsOn(doors, door->side))
        : sided
            ? absl::StrCat("on your ", denied.direction() == v1::DIRECTION_LEFT
                                           ? "left"
                                           : "right")
            : "a room here");
    if (!took_from.empty()) {
      names_changed_ = true;
      absl::StrAppend(&message, "; I took the name off ", JoinWords(took_from));
    }
    if (!kept_on.empty()) {
      absl::StrAppend(&message, "; but a person named ", JoinWords(kept_on),
                      " so, and I kept it");
    }
    Add(MakeEffect(v1::Effect::KIND_STORED, message + "."));
    doors_corrected_ |= !took_from.empty();
    // Nothing left to ask about it.
    for (v1::StoredDescription& told : asked_) {
      const int before = told.questions_size();
      auto* questions = told.mutable_questions();
      questions->erase(
          std::remove_if(questions->begin(), questions->end(),
                         [&](const v1::OpenQuestion& q) {
                           return q.kind() ==
                                      v1::OpenQuestion::KIND_PLACE_OF_NAME &&
                                  SameName(q.subject(), denied.name());
                         }),
          questions->end());
      if (told.questions_size() != before)
        RETURN_IF_ERROR(parts_.descriptions->Put(told));
    }
    return absl::OkStatus();
  }

  // Corrections of the doors the reply listed, applied as said (the
  // positions count the doors as the reply listed them, from where the
  // robot stands), not merged; corrected places are taken out of `rest`:
  // - In a short message, a place said at a door by side and position,
  //   where that door has another name or the name is on another room ("no,
  //   the second on the left is the People Team Office"): the door takes
  //   the name and loses the names a merge gave it, and the name leaves the
  //   room a merge put it on.
  // - In a longer one, a side listed again whole, one name per door in
  //   order, where some door of it has a name already: the list is the
  //   side, and the names a merge guessed there and the list does not say
  //   go.
  // Anything else is a description of its own and is merged as one.
  absl::Status CorrectDoors(v1::HumanGraph* rest) {
    constexpr int kMaxCorrections = 4;
    if (!speaker_.pose.has_value() || rest->places_size() == 0)
      return absl::OkStatus();
    const double min_likelihood =
        merge::WithDefaults(parts_.merge_options).min_name_likelihood();
    const std::vector<map::SeenDoor> doors =
        map::SideView(*latest_, speaker_.pose->pose());
    const bool short_message = rest->places_size() <= kMaxCorrections;
    std::set<v1::Direction> relisted;
    if (!short_message) {
      // Only a side told before, whose doors the reply listed, is counted
      // on: a first description's count may be off by a misread name.
      for (v1::Direction side : {v1::DIRECTION_LEFT, v1::DIRECTION_RIGHT}) {
        if (SideHasName(*latest_, doors, side)) {
          JoinNamesSplitAtAnd(side, static_cast<size_t>(DoorsOn(doors, side)),
                              rest);
        }
      }
      relisted = SidesListedWhole(*latest_, doors, *rest);
    }
    v1::HumanGraph kept = *rest;
    kept.clear_places();
    bool corrected = false;
    for (const v1::HumanPlace& said : rest->places()) {
      const map::SeenDoor* door = DoorAt(doors, said.direction(), said.order());
      const bool likely = said.name_likelihood() == 0 ||
                          said.name_likelihood() >= min_likelihood;
      const bool correction =
          door != nullptr && !said.robot_is_here() && likely &&
          (relisted.count(said.direction()) ||
           (short_message && CorrectsDoor(*latest_, door->place_id, said)));
      if (!correction && door != nullptr && short_message &&
          SaidShort(*latest_, *door, said)) {
        continue;  // "reception" at the door of Reception 9: nothing new
      }
      if (!correction) {
        *kept.add_places() = said;
        continue;
      }
      RETURN_IF_ERROR(
          NameDoor(door->place_id, said,
                   map::DoorWords(*door, DoorsOn(doors, door->side))));
      corrected = true;
    }
    doors_corrected_ |= corrected;
    *rest = std::move(kept);
    return absl::OkStatus();
  }

  // The room behind a door the person named (`what` says which, "the
  // second door on your left"): it takes the name, and the names a merge
  // guessed for it that `said` does not repeat go.
  absl::Status NameDoor(const std::string& place_id, const v1::HumanPlace& said,
                        const std::string& what) {
    v1::Naming naming;
    naming.set_name(said.name());
    for (const std::string& alias : said.aliases()) naming.add_aliases(alias);
    naming.set_kind(said.kind());
    return ApplyStatement([&](const MapSnapshot& snapshot) {
      const v1::Place* place = snapshot.FindPlace(place_id);
      if (place == nullptr) {
        StatementResult gone;
        gone.change = NoChange(snapshot);
        gone.effect = MakeEffect(
            v1::Effect::KIND_CONFLICT,
            absl::StrCat("Thank you, but ", what, " is gone from the map."));
        return gone;
      }
      return NamePlace(snapshot, WithoutMergedWords(*place, said), naming,
                       speaker_, what);
    });
  }

  // "Finance and Payroll" read as two names where `side` has room for one
  // name fewer than were listed on it (`expected`): the two said with only
  // "and" between them are one name again.
  void JoinNamesSplitAtAnd(v1::Direction side, size_t expected,
                           v1::HumanGraph* graph) const {
    {
      std::vector<int> listed;
      for (int i = 0; i < graph->places_size(); ++i) {
        if (graph->places(i).direction() == side &&
            !graph->places(i).robot_is_here())
          listed.push_back(i);
      }
      if (listed.size() != expected + 1) return;
      int joined = -1;
      for (size_t k = 0; k + 1 < listed.size(); ++k) {
        const v1::HumanPlace& a = graph->places(listed[k]);
        const v1::HumanPlace& b = graph->places(listed[k + 1]);
        const int gap_begin = a.span().end(), gap_end = b.span().begin();
        if (gap_begin <= 0 || gap_end <= gap_begin ||
            gap_end > static_cast<int>(text_.size())) {
          continue;
        }
        const std::string gap(absl::StripAsciiWhitespace(
            absl::string_view(text_).substr(gap_begin, gap_end - gap_begin)));
        if (absl::AsciiStrToLower(gap) != "and" && gap != "&") continue;
        if (joined >=
            0) {  // two such pairs: which one is a single name is unclear
          joined = -1;
          break;
        }
        joined = static_cast<int>(k);
      }
      if (joined < 0) return;
      v1::HumanPlace& first = *graph->mutable_places(listed[joined]);
      const v1::HumanPlace& second = graph->places(listed[joined + 1]);
      first.set_name(std::string(absl::string_view(text_).substr(
          first.span().begin(), second.span().end() - first.span().begin())));
      first.mutable_span()->set_end(second.span().end());
      // The names after it move up one door.
      for (size_t k = joined + 2; k < listed.size(); ++k) {
        v1::HumanPlace& p = *graph->mutable_places(listed[k]);
        if (p.order() > 0) p.set_order(p.order() - 1);
      }
      graph->mutable_places()->DeleteSubrange(listed[joined + 1], 1);
    }
  }

  // The rooms of a side, answering "which rooms are on your left?": a list
  // as long as the side's doors names them all in order; a shorter one
  // names the doors without a name, nearest first ("the rest area and the
  // medical room" for the second and third); positions said otherwise
  // ("the third is ...") place each. The doors are seen from where the
  // robot stood when asked.
  absl::Status AnswerSide(const v1::StoredDescription& told,
                          const v1::OpenQuestion& q,
                          const v1::ParseResult& parse,
                          std::set<std::string>* used) {
    if (!told.has_pose() && !speaker_.pose.has_value()) return absl::OkStatus();
    const v1::Pose2D pose =
        told.has_pose() ? told.pose().pose() : speaker_.pose->pose();
    // The side's doors as the reply listed them (a corridor's opening
    // too); only rooms are named by the answer.
    std::vector<map::SeenDoor> doors;
    for (const map::SeenDoor& door : map::SideView(*latest_, pose)) {
      if (door.side == q.direction()) doors.push_back(door);
    }
    std::vector<const map::SeenDoor*> unnamed;
    for (const map::SeenDoor& door : doors) {
      const v1::Place* place = latest_->FindPlace(door.place_id);
      if (place == nullptr || place->kind() == v1::PLACE_KIND_CORRIDOR)
        continue;
      if (!map::IsNamed(*place)) unnamed.push_back(&door);
    }
    v1::HumanGraph listed = parse.description();
    size_t on_side_said = 0;
    for (const v1::HumanPlace& p : listed.places()) {
      if (p.direction() == q.direction() && !p.robot_is_here()) {
        ++on_side_said;
        used->insert(
            NameKey(p.name()));  // the side's answer, whatever becomes of it
      }
    }
    JoinNamesSplitAtAnd(
        q.direction(),
        on_side_said == doors.size() + 1 ? doors.size() : unnamed.size(),
        &listed);
    std::vector<const v1::HumanPlace*> said;
    for (const v1::HumanPlace& p : listed.places()) {
      if (p.direction() == q.direction() && !p.robot_is_here())
        said.push_back(&p);
    }
    bool counted_from_one = true;  // orders 1, 2, ... as a list gives them
    for (size_t i = 0; i < said.size(); ++i) {
      counted_from_one &= said[i]->order() == static_cast<int>(i) + 1;
    }
    std::vector<std::pair<const map::SeenDoor*, const v1::HumanPlace*>> named;
    for (size_t i = 0; i < said.size(); ++i) {
      const map::SeenDoor* door = nullptr;
      if (said.size() == doors.size()) {
        door = &doors[i];
      } else if (counted_from_one && said.size() <= unnamed.size()) {
        door = unnamed[i];
      } else {
        door = DoorAt(doors, q.direction(), said[i]->order());
      }
      if (door != nullptr) named.emplace_back(door, said[i]);
    }
    for (const auto& [door, place] : named) {
      used->insert(NameKey(place->name()));
      const v1::Place* now = latest_->FindPlace(door->place_id);
      if (now == nullptr || now->kind() == v1::PLACE_KIND_CORRIDOR ||
          map::HasWord(*now, place->name())) {
        continue;
      }
      RETURN_IF_ERROR(
          NameDoor(door->place_id, *place,
                   map::DoorWords(*door, static_cast<int>(doors.size()))));
    }
    return absl::OkStatus();
  }

  absl::Status Answer(const v1::StoredDescription& told,
                      const v1::OpenQuestion& q, const v1::HumanPlace& place) {
    const std::string stale = StaleReason(*latest_, q);
    if (!stale.empty()) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     absl::StrCat("Thank you, but ", stale, ", so I left it (",
                                  place.name(), ").")));
      return absl::OkStatus();
    }
    if (q.kind() == v1::OpenQuestion::KIND_NAME_OF_ROOM) {
      const v1::Place* target = latest_->FindPlace(q.place_id());
      if (target == nullptr) return absl::OkStatus();
      v1::Naming naming;
      naming.set_name(place.name());
      for (const std::string& alias : place.aliases())
        naming.add_aliases(alias);
      naming.set_kind(place.kind());
      std::string what = "that room";
      if (told.has_pose()) {
        const std::vector<map::SeenDoor> doors =
            map::SideView(*latest_, told.pose().pose());
        int on_side = 0;
        for (const map::SeenDoor& d : doors)
          on_side += d.side == q.direction() ? 1 : 0;
        for (const map::SeenDoor& d : doors) {
          if (d.place_id == q.place_id())
            what = absl::StrCat("the room behind ", map::DoorWords(d, on_side));
        }
      }
      const v1::Place copy = *target;
      return ApplyStatement([&](const MapSnapshot& snapshot) {
        return NamePlace(snapshot, copy, naming, speaker_, what);
      });
    }
    // A name placed by the answer: merged as told from where the robot
    // stood when it was asked.
    v1::HumanGraph graph;
    *graph.add_places() = place;
    const std::optional<v1::RobotPose> asked_from =
        told.has_pose() ? std::optional<v1::RobotPose>(told.pose())
                        : speaker_.pose;
    absl::Status refused;
    ASSIGN_OR_RETURN(std::optional<map::DescriptionMerge> merged,
                     CommitMerge(MergeRequestFor(graph, told.id(), asked_from),
                                 nullptr, &refused));
    if (!refused.ok() || !merged.has_value() || map::IsEmpty(merged->change)) {
      Add(MakeEffect(
          v1::Effect::KIND_CONFLICT,
          absl::StrCat(
              "I still cannot find the ", place.name(), " on the map",
              refused.ok() ? "" : absl::StrCat(": ", refused.message()), ".")));
      return absl::OkStatus();
    }
    names_changed_ = true;
    v1::Effect effect =
        MakeEffect(v1::Effect::KIND_STORED,
                   absl::StrCat("Thank you: I named the ", place.name(), "."));
    for (const v1::MergeMatch& match : merged->report.matches()) {
      for (const std::string& id : match.place_ids()) effect.add_place_ids(id);
    }
    Add(std::move(effect));
    return absl::OkStatus();
  }

  absl::Status GlassWall(const v1::GlassWallStatement& statement) {
    if (!speaker_.pose.has_value()) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     "I cannot place the glass wall: I do not know where I am "
                     "on this map."));
      return absl::OkStatus();
    }
    absl::StatusOr<gr2to::DecodedGridmap> decoded =
        parts_.map->Gridmap(*latest_);
    if (absl::IsFailedPrecondition(decoded.status())) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     absl::StrCat("I cannot place the glass wall: ",
                                  decoded.status().message(), ".")));
      return absl::OkStatus();
    }
    RETURN_IF_ERROR(decoded.status());
    const v1::Pose2D& pose = speaker_.pose->pose();
    const v1::Place* place = latest_->PlaceAt({pose.x(), pose.y()});
    if (place == nullptr) {
      Add(MakeEffect(
          v1::Effect::KIND_CONFLICT,
          "I cannot place the glass wall: my pose is outside every place."));
      return absl::OkStatus();
    }
    const gr2to::OccupancyGrid& grid = decoded->grid;
    const map::TopologyData* topology = latest_->topology();
    const std::set<int> vertices(place->vertices().begin(),
                                 place->vertices().end());
    const std::vector<Vec2> polygon = map::ToVecs(place->polygon());
    const bool by_labels = topology != nullptr && !vertices.empty() &&
                           topology->frame.width == grid.frame.width &&
                           topology->frame.height == grid.frame.height;
    auto in_place = [&](GridCell cell) {
      if (by_labels) {
        return vertices.count(topology->labels[static_cast<size_t>(cell.row) *
                                                   grid.frame.width +
                                               cell.col]) > 0;
      }
      return PointInPolygon(polygon, grid.frame.CellCenter(cell));
    };
    absl::StatusOr<gr2to::GlassWall> wall =
        gr2to::FindGlassWall(grid, in_place, {pose.x(), pose.y()},
                             BearingOf(statement.direction(), pose.yaw()));
    if (!wall.ok()) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     absl::StrCat("I looked for the glass wall but ",
                                  wall.status().message(), ".")));
      return absl::OkStatus();
    }
    const std::string place_id = place->id();
    return ApplyStatement([&](const MapSnapshot& snapshot) {
      return AddGlassWall(snapshot, place_id, *wall);
    });
  }

  const objects::Dictionary& Dictionary() {
    if (dictionary_ == nullptr) dictionary_ = parts_.dictionary->Current();
    return *dictionary_;
  }

  // FillMap, committed; new dictionary entries stored after the commit.
  absl::StatusOr<objects::FillResult> FillObjects(
      const std::vector<v1::ObjectFact>& facts) {
    const objects::Dictionary& dictionary = Dictionary();
    objects::FillResult fill;
    RETURN_IF_ERROR(Commit(
        [&](const MapSnapshot& snapshot) -> absl::StatusOr<storage::MapChange> {
          fill = objects::FillMap(snapshot, dictionary, facts, speaker_.who,
                                  [] { return NewId(kObjectIdPrefix); });
          storage::MapChange change = NoChange(snapshot);
          change.delta.set_cause("objects");
          for (const v1::ObjectInstance& object : fill.objects) {
            *change.delta.add_objects_changed() = object;
          }
          return change;
        }));
    for (const v1::GenericObject& entry : fill.new_entries) {
      RETURN_IF_ERROR(parts_.dictionary->Learn(entry));
    }
    if (!fill.new_entries.empty()) dictionary_.reset();
    return fill;
  }

  absl::Status Objects(const std::vector<v1::ObjectFact>& facts) {
    ASSIGN_OR_RETURN(objects::FillResult fill, FillObjects(facts));
    if (!fill.stored.empty()) {
      v1::Effect effect =
          MakeEffect(v1::Effect::KIND_STORED,
                     absl::StrCat("Noted: ", JoinWords(fill.stored), "."));
      for (const v1::ObjectInstance& object : fill.objects)
        effect.add_object_ids(object.id());
      Add(std::move(effect));
    }
    for (const std::string& conflict : fill.conflicts) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     absl::StrCat("But ", conflict, ".")));
    }
    if (!fill.pending.empty()) {
      std::vector<std::string> places;
      for (const v1::ObjectFact& fact : fill.pending) {
        if (fact.target_is_place() &&
            std::find(places.begin(), places.end(), fact.target()) ==
                places.end()) {
          places.push_back(fact.target());
        }
      }
      const std::string reason =
          absl::StrCat("I know no place called ", JoinWords(places), " yet");
      Add(MakeEffect(
          v1::Effect::KIND_PENDING,
          absl::StrCat(reason,
                       ": I will put what is there on the map once a place "
                       "has that name.")));
      v1::StoredDescription told = NewDescription();
      told.set_status(kPending);
      told.set_reason(reason);
      for (const v1::ObjectFact& fact : fill.pending)
        *told.add_pending_objects() = fact;
      RETURN_IF_ERROR(parts_.descriptions->Put(told));
    }
    return absl::OkStatus();
  }

  // Pending descriptions and object facts whose place names now exist.
  absl::Status RetryPending() {
    ASSIGN_OR_RETURN(std::vector<v1::StoredDescription> told,
                     parts_.descriptions->List());
    for (v1::StoredDescription& description : told) {
      if (description.status() != kPending) continue;
      bool changed = false;
      if (description.graph().places_size() > 0 && !description.has_merge()) {
        std::optional<StatementResult> known;
        RETURN_IF_ERROR(Commit([&](const MapSnapshot& snapshot)
                                   -> absl::StatusOr<storage::MapChange> {
          known = DescribeKnownPlaces(snapshot, description.graph(), speaker_);
          return known.has_value() ? known->change : NoChange(snapshot);
        }));
        if (known.has_value()) {
          known->effect.set_message(absl::StrCat(
              "And from what I was told before (\"", description.text(),
              "\"): ", known->effect.message()));
          Add(std::move(known->effect));
          description.clear_graph();
          changed = true;
        }
      }
      if (!description.pending_objects().empty()) {
        std::vector<v1::ObjectFact> facts(description.pending_objects().begin(),
                                          description.pending_objects().end());
        std::vector<v1::ObjectFact> resolvable;
        for (const v1::ObjectFact& fact : facts) {
          if (!fact.target_is_place() ||
              !latest_->FindPlacesByName(fact.target()).empty()) {
            resolvable.push_back(fact);
          }
        }
        const bool any_place = std::any_of(
            resolvable.begin(), resolvable.end(),
            [](const v1::ObjectFact& f) { return f.target_is_place(); });
        if (any_place) {
          ASSIGN_OR_RETURN(objects::FillResult fill, FillObjects(facts));
          if (fill.pending.size() < facts.size()) {
            changed = true;
            description.clear_pending_objects();
            for (const v1::ObjectFact& fact : fill.pending)
              *description.add_pending_objects() = fact;
            if (!fill.stored.empty()) {
              v1::Effect effect =
                  MakeEffect(v1::Effect::KIND_STORED,
                             absl::StrCat("And from what I was told before: ",
                                          JoinWords(fill.stored), "."));
              for (const v1::ObjectInstance& object : fill.objects) {
                effect.add_object_ids(object.id());
              }
              Add(std::move(effect));
            }
          }
        }
      }
      if (!changed) continue;
      const bool done = description.pending_objects().empty() &&
                        description.graph().places_size() == 0;
      if (done) {
        description.set_status(kApplied);
        description.clear_reason();
      }
      RETURN_IF_ERROR(parts_.descriptions->Put(description));
    }
    return absl::OkStatus();
  }

  absl::Status Confirm(const v1::Confirmation& confirmation) {
    const int64_t version = LatestUnconfirmedMerge(*latest_);
    if (version == 0) {
      Add(MakeEffect(v1::Effect::KIND_NOTE,
                     "There is nothing waiting for confirmation."));
      return absl::OkStatus();
    }
    if (confirmation.affirmative()) {
      return ApplyStatement([&](const MapSnapshot& snapshot) {
        return ConfirmMerge(snapshot, version);
      });
    }
    absl::StatusOr<v1::UndoMergeResponse> undone =
        UndoMerge(*parts_.map, *parts_.descriptions, version);
    if (absl::IsFailedPrecondition(undone.status()) ||
        absl::IsNotFound(undone.status())) {
      Add(MakeEffect(v1::Effect::KIND_CONFLICT,
                     absl::StrCat("I could not take the names back: ",
                                  undone.status().message(), ".")));
      return absl::OkStatus();
    }
    RETURN_IF_ERROR(undone.status());
    ASSIGN_OR_RETURN(latest_, parts_.map->Current());
    v1::Effect effect = MakeEffect(v1::Effect::KIND_STORED,
                                   "Sorry: I took back the names of my last "
                                   "merge. Tell me again, or name each place "
                                   "where a robot stands in it.");
    for (const std::string& id : undone->places_restored())
      effect.add_place_ids(id);
    Add(std::move(effect));
    return absl::OkStatus();
  }

  void Reply(const v1::ParseResult& parse) {
    std::vector<std::string> sentences;
    for (const v1::Effect& effect : response_->effects())
      sentences.push_back(effect.message());
    std::vector<std::string> asking;
    for (const v1::OpenQuestion& q : response_->questions())
      asking.push_back(q.text());
    if (sentences.empty() && !asking.empty()) {
      // Nothing stored yet: all of it depends on the answers.
      sentences.push_back("I could not tell every room apart from that.");
    }
    // Every part is quoted, unless the message also told something and
    // more than one of its sentences was about nothing: those are counted,
    // not quoted (a letter or a report has many).
    auto about_nothing = [](const v1::NotUnderstood& part) {
      return part.reason() == language::kNoStatementReason ||
             part.reason() == language::kHeadingReason;
    };
    const bool count_them =
        !sentences.empty() &&
        std::count_if(parse.not_understood().begin(),
                      parse.not_understood().end(), about_nothing) > 1;
    std::vector<std::string> unused;
    int skipped = 0;
    for (const v1::NotUnderstood& part : parse.not_understood()) {
      if (count_them && about_nothing(part)) {
        ++skipped;
        continue;
      }
      unused.push_back(absl::StrCat(
          "\"", part.text(), "\"",
          part.reason().empty() ? "" : " (" + part.reason() + ")"));
    }
    constexpr size_t kQuoted = 3;
    if (unused.size() > kQuoted) {
      const size_t more = unused.size() - kQuoted;
      unused.resize(kQuoted);
      unused.push_back(absl::StrCat("and ", more, " more"));
    }
    if (sentences.empty()) {
      response_->set_reply(
          unused.empty() ? "Sorry, I did not understand. You can describe "
                           "places (\"on your left is the "
                           "kitchen\"), name the place I am in (\"this is room "
                           "3\"), tell me where things "
                           "are, or ask me where something is."
                         : absl::StrCat("Sorry, I did not understand ",
                                        absl::StrJoin(unused, ", "), "."));
      return;
    }
    if (!unused.empty()) {
      sentences.push_back(absl::StrCat("I did not understand ",
                                       absl::StrJoin(unused, ", "), "."));
    }
    if (skipped > 0) {
      sentences.push_back(
          absl::StrCat("I left out ", skipped,
                       " sentences that say nothing I can put on the map."));
    }
    sentences.insert(sentences.end(), asking.begin(), asking.end());
    response_->set_reply(absl::StrJoin(sentences, " "));
  }

  const ConversationParts& parts_;
  SnapshotPtr latest_;
  const Speaker speaker_;
  const std::string& text_;
  v1::ConverseResponse* const response_;
  std::shared_ptr<const objects::Dictionary> dictionary_;
  bool names_changed_ = false;
  // This message corrected doors the reply had listed; a reply of this
  // message lists them again.
  bool doors_corrected_ = false;
  bool doors_listed_ = false;
  // The speaker's descriptions with open questions (read before the
  // message), the description this message stored, and the names its merge
  // placed nowhere.
  std::vector<v1::StoredDescription> asked_;
  std::optional<v1::StoredDescription> told_;
  std::vector<std::string> unplaced_;
};

}  // namespace

absl::StatusOr<v1::UndoMergeResponse> UndoMerge(MapAccess& map_access,
                                                DescriptionLog& descriptions,
                                                int64_t version) {
  if (version <= 0)
    return absl::InvalidArgumentError("give the version the merge created");
  const std::string undo_cause = absl::StrCat("undo of version ", version);
  v1::UndoMergeResponse response;
  ASSIGN_OR_RETURN(
      SnapshotPtr after,
      map_access.Commit([&](const MapSnapshot& snapshot)
                            -> absl::StatusOr<storage::MapChange> {
        if (version > snapshot.version()) {
          return absl::NotFoundError(
              absl::StrCat("map ", snapshot.info().name(), " has no version ",
                           version, " yet"));
        }
        ASSIGN_OR_RETURN(
            std::vector<storage::ChangeRecord> records,
            map_access.History(version - 1, std::numeric_limits<int>::max()));
        if (records.empty() || records.front().delta.version() != version) {
          return absl::NotFoundError(absl::StrCat(
              "version ", version,
              " is no longer in the map's history: it cannot be undone"));
        }
        const storage::ChangeRecord& merge = records.front();
        if (merge.delta.cause() != "merge" || !merge.undo.has_value()) {
          return absl::FailedPreconditionError(
              absl::StrCat("version ", version,
                           " was not a merge (it was a change of kind '",
                           merge.delta.cause(), "')"));
        }
        const std::vector<std::string> touched = map::TouchedIds(merge.delta);
        const std::set<std::string> mine(touched.begin(), touched.end());
        std::vector<std::string> later;
        std::set<std::string> reported;
        for (size_t i = 1; i < records.size(); ++i) {
          if (records[i].delta.cause() == undo_cause) {
            return absl::FailedPreconditionError(absl::StrCat(
                "the merge of version ", version, " was undone already"));
          }
          for (const std::string& id : map::TouchedIds(records[i].delta)) {
            if (!mine.count(id) || !reported.insert(id).second) continue;
            const v1::Place* place = snapshot.FindPlace(id);
            std::string what =
                place != nullptr
                    ? absl::StrCat(map::DisplayName(*place), " (", id, ")")
                    : id;
            what += absl::StrCat(" at version ", records[i].delta.version());
            later.push_back(what);
          }
        }
        if (!later.empty()) {
          return absl::FailedPreconditionError(
              absl::StrCat("later changes touched what the merge of version ",
                           version, " changed: ", absl::StrJoin(later, ", "),
                           "; undo or edit those by hand first"));
        }
        storage::MapChange change;
        change.base_version = snapshot.version();
        change.delta = *merge.undo;
        change.delta.set_cause(undo_cause);
        for (const v1::Place& place : change.delta.places_changed()) {
          response.add_places_restored(place.id());
        }
        return change;
      }));
  response.set_version(after->version());
  // The description that made the merge is marked undone.
  absl::StatusOr<std::vector<v1::StoredDescription>> told = descriptions.List();
  if (told.ok()) {
    for (v1::StoredDescription& description : *told) {
      if (description.merge().version() != version ||
          description.status() != kMerged)
        continue;
      description.set_status(kUndone);
      RETURN_IF_ERROR(descriptions.Put(description));
    }
  }
  return response;
}

absl::StatusOr<v1::ConverseResponse> Converse(const ConversationParts& parts,
                                              SnapshotPtr snapshot,
                                              const Speaker& speaker,
                                              const std::string& text) {
  // What this speaker was asked and has not answered yet, and the names
  // the map knows: the message is read with them.
  ASSIGN_OR_RETURN(std::vector<v1::StoredDescription> told,
                   parts.descriptions->List());
  std::vector<v1::StoredDescription> asked;
  language::ReadContext read_context;
  for (v1::StoredDescription& description : told) {
    bool mine = false;
    for (const v1::OpenQuestion& q : description.questions()) {
      if (q.speaker() != speaker.who) continue;
      mine = true;
      read_context.expecting.push_back(ToExpectation(q));
    }
    if (mine) asked.push_back(std::move(description));
  }
  for (const auto& [id, place] : snapshot->places()) {
    if (const v1::Word* name = map::NameWord(place);
        name != nullptr && !name->text().empty()) {
      read_context.known_places.push_back(name->text());
    }
  }

  v1::ConverseResponse response;
  const auto parse_start = std::chrono::steady_clock::now();
  const v1::ParseResult parse = language::Parse(text, read_context);
  if (parts.parse_timer) parts.parse_timer(parse_start);
  *response.mutable_parse() = parse;
  Conversation conversation(parts, std::move(snapshot), speaker, text,
                            &response, std::move(asked));
  RETURN_IF_ERROR(conversation.Run(parse));
  return response;
}

}  // namespace hyselam::conversation
