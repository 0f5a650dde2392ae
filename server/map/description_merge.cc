#include "server/map/description_merge.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/common/text.h"
#include "server/common/time_util.h"
#include "server/map/words.h"

namespace hyselam::map {
namespace {

bool CorridorWord(const std::string& kind) {
  return kind == "corridor" || kind == "hallway" || kind == "hall" || kind == "passage";
}

double HumanArea(const v1::HumanPlace& place) {
  if (!place.has_size()) return 0;
  if (place.area_m2() > 0) return place.area_m2();
  return place.width_m() * place.length_m();
}


}  // namespace

std::vector<std::string> TouchedIds(const v1::MapDelta& delta) {
  std::vector<std::string> ids;
  for (const auto& p : delta.places_changed()) ids.push_back(p.id());
  for (const auto& id : delta.places_removed()) ids.push_back(id);
  for (const auto& c : delta.connections_changed()) ids.push_back(c.id());
  for (const auto& id : delta.connections_removed()) ids.push_back(id);
  for (const auto& o : delta.objects_changed()) ids.push_back(o.id());
  for (const auto& id : delta.objects_removed()) ids.push_back(id);
  return ids;
}

v1::MapDelta UndoDelta(const MapSnapshot& before, const v1::MapDelta& delta) {
  v1::MapDelta undo;
  undo.set_cause("undo");
  for (const v1::Place& place : delta.places_changed()) {
    if (const v1::Place* old = before.FindPlace(place.id())) *undo.add_places_changed() = *old;
    else undo.add_places_removed(place.id());
  }
  for (const std::string& id : delta.places_removed()) {
    if (const v1::Place* old = before.FindPlace(id)) *undo.add_places_changed() = *old;
  }
  for (const v1::Connection& c : delta.connections_changed()) {
    if (const v1::Connection* old = before.FindConnection(c.id())) {
      *undo.add_connections_changed() = *old;
    } else {
      undo.add_connections_removed(c.id());
    }
  }
  for (const std::string& id : delta.connections_removed()) {
    if (const v1::Connection* old = before.FindConnection(id)) *undo.add_connections_changed() = *old;
  }
  for (const v1::ObjectInstance& o : delta.objects_changed()) {
    if (const v1::ObjectInstance* old = before.FindObject(o.id())) *undo.add_objects_changed() = *old;
    else undo.add_objects_removed(o.id());
  }
  for (const std::string& id : delta.objects_removed()) {
    if (const v1::ObjectInstance* old = before.FindObject(id)) *undo.add_objects_changed() = *old;
  }
  return undo;
}

absl::StatusOr<DescriptionMerge> MergeDescription(const MapSnapshot& snapshot,
                                                  const MergeRequest& request,
                                                  const config::MergeOptions& options) {
  const v1::HumanGraph& graph = request.graph;
  DescriptionMerge out;
  v1::MergeReport& report = out.report;

  // Mt: the map's places (virtual ones are the robot's own marks).
  merge::MergeProblem problem;
  std::vector<const v1::Place*> places;
  std::map<std::string, int> index_of;
  // In the order of their positions, not of their (random) ids, so that a
  // tie between two answers is broken the same way on every run.
  for (const auto& [id, place] : snapshot.places()) {
    if (place.kind() != v1::PLACE_KIND_VIRTUAL) places.push_back(&place);
  }
  std::sort(places.begin(), places.end(), [](const v1::Place* a, const v1::Place* b) {
    return std::make_tuple(a->center().x(), a->center().y(), a->area(), a->id()) <
           std::make_tuple(b->center().x(), b->center().y(), b->area(), b->id());
  });
  for (const v1::Place* place : places) {
    index_of[place->id()] = static_cast<int>(problem.mt.size());
    problem.mt.push_back({place->id(), place->area(), ToVec2(place->center()),
                          place->kind() == v1::PLACE_KIND_CORRIDOR});
  }
  for (const auto& [id, connection] : snapshot.connections()) {
    auto a = index_of.find(connection.place_a()), b = index_of.find(connection.place_b());
    if (a == index_of.end() || b == index_of.end()) continue;
    problem.mt_edges.push_back({a->second, b->second, ToVec2(connection.door().center())});
  }
  std::sort(problem.mt_edges.begin(), problem.mt_edges.end(),
            [](const merge::MtEdge& x, const merge::MtEdge& y) {
              return std::make_tuple(x.a, x.b, x.door.x, x.door.y) <
                     std::make_tuple(y.a, y.b, y.door.x, y.door.y);
            });
  if (problem.mt.empty()) {
    return absl::FailedPreconditionError(
        "the map has no places yet: upload its gridmap before describing it");
  }

  // Gh: the described places; one the robot is in, implied when the text
  // describes places around the robot without naming its own.
  std::map<std::string, int> human_index;
  for (const v1::HumanPlace& place : graph.places()) {
    merge::HumanVertex human;
    human.name = place.name();
    human.area = HumanArea(place);
    human.has_area = human.area > 0;
    human.direction = place.direction();
    human.order = place.order();
    human.corridor = CorridorWord(place.kind());
    const double likelihood = place.name_likelihood();
    if (!(likelihood >= 0 && likelihood <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat("the name likelihood of '", place.name(), "' must be in [0, 1]"));
    }
    human.prior = likelihood > 0 ? likelihood : 1;  // 0: not assessed
    human_index[NameKey(place.name())] = static_cast<int>(problem.human.size());
    problem.human.push_back(human);
  }
  int robot_human = -1;
  if (!graph.robot_place().empty()) {
    auto it = human_index.find(NameKey(graph.robot_place()));
    if (it != human_index.end()) robot_human = it->second;
  }
  bool has_directions = false;
  for (const v1::HumanPlace& place : graph.places()) {
    has_directions |= place.direction() != v1::DIRECTION_UNSPECIFIED;
  }
  const bool implicit_here = robot_human < 0 && has_directions && request.pose.has_value();
  if (implicit_here) {
    robot_human = static_cast<int>(problem.human.size());
    merge::HumanVertex here;
    here.name = "";
    problem.human.push_back(here);
  }
  // Words that name nothing ("planted closer together", a number alone)
  // go on no room (below), and take no part in the order, the sizes or the
  // connections either: they would only water down the terms of the places
  // that do name rooms.
  std::vector<bool> names_nothing(problem.human.size(), false);
  for (int i = 0; i < graph.places_size(); ++i) {
    if (i == robot_human || graph.places(i).robot_is_here() ||
        !(problem.human[i].prior < options.min_name_likelihood())) {
      continue;
    }
    names_nothing[i] = true;
    merge::HumanVertex& human = problem.human[i];
    human.direction = v1::DIRECTION_UNSPECIFIED;
    human.order = 0;
    human.has_area = false;
  }
  for (int i = 0; i < graph.places_size(); ++i) {
    if (robot_human >= 0 && i != robot_human &&
        problem.human[i].direction != v1::DIRECTION_UNSPECIFIED) {
      problem.human_edges.push_back({robot_human, i});
    }
  }
  for (const v1::HumanConnection& connection : graph.connections()) {
    // Only relations through a door are edges of Mt: rooms "next to" or
    // "opposite" each other share a wall or a corridor, not a door.
    static const std::set<std::string> kThroughADoor = {
        "connects to", "leads to", "leads into", "opens to", "opens onto", "opens into",
        "at the end of"};
    auto a = human_index.find(NameKey(connection.place_a()));
    auto b = human_index.find(NameKey(connection.place_b()));
    if ((a != human_index.end() && names_nothing[a->second]) ||
        (b != human_index.end() && names_nothing[b->second])) {
      continue;
    }
    if (connection.relation() == "opposite" && a != human_index.end() &&
        b != human_index.end() && a->second != b->second) {
      problem.opposite.push_back({a->second, b->second});
      continue;
    }
    if (kThroughADoor.count(connection.relation()) == 0) continue;
    if (a != human_index.end() && b != human_index.end() && a->second != b->second) {
      problem.human_edges.push_back({a->second, b->second});
    }
  }

  // The a-priori pair and the heading.
  const v1::Place* robot_place = nullptr;
  if (request.pose.has_value()) {
    const v1::Pose2D& pose = request.pose->pose();
    problem.has_pose = true;
    problem.robot = {pose.x(), pose.y()};
    problem.heading = pose.yaw();
    robot_place = snapshot.PlaceAt(problem.robot);
    if (robot_place != nullptr && robot_place->kind() == v1::PLACE_KIND_VIRTUAL) {
      // A virtual spot inside a room: the room is where the robot is.
      const TopologyData* topology = snapshot.topology();
      robot_place = topology ? snapshot.PlaceOfVertex(topology->VertexAt(problem.robot)) : nullptr;
    }
  }
  double confidence_factor = 1;
  if (robot_human >= 0 && robot_place != nullptr && index_of.count(robot_place->id())) {
    problem.anchor_human = robot_human;
    problem.anchor_mt = index_of[robot_place->id()];
    report.set_anchored(true);
    const v1::HumanPlace* said =
        robot_human < graph.places_size() ? &graph.places(robot_human) : nullptr;
    if (said != nullptr) {
      // The pose and the text disagree on where the robot is.
      const v1::Word* confirmed = NameWord(*robot_place);
      if (confirmed != nullptr && confirmed->confirmed() &&
          !SameName(confirmed->text(), said->name()) && FindWord(*robot_place, said->name()) == nullptr) {
        const std::string conflict = absl::StrCat(
            "you said I am in ", said->name(), ", but my pose puts me in ", confirmed->text(),
            ": I did not merge the description; check my pose");
        report.add_conflicts(conflict);
        return absl::FailedPreconditionError(conflict);
      }
      const bool said_corridor = CorridorWord(said->kind());
      const bool is_corridor = robot_place->kind() == v1::PLACE_KIND_CORRIDOR;
      if (!said->kind().empty() && said_corridor != is_corridor) {
        report.add_conflicts(absl::StrCat(
            "you said I am in ", said_corridor ? "a corridor" : "a room", " (", said->name(),
            "), but where my pose puts me looks like ", is_corridor ? "a corridor" : "a room",
            ": I merged with less confidence"));
        confidence_factor = 0.5;
      }
    }
  } else {
    report.set_anchored(false);
    confidence_factor = 0.5;
    if (has_directions && !request.pose.has_value()) {
      return absl::FailedPreconditionError(
          "I do not know where I am on this map, so I cannot tell what is on my left or "
          "right: report my pose, or tell me through the robot that stands there");
    }
    if (request.pose.has_value() && robot_place == nullptr && has_directions) {
      return absl::FailedPreconditionError(
          "my pose is outside every place of this map, so I cannot place what you described");
    }
  }

  // Places the map already knows by one of the words said stay where they
  // are: the description can add to them, not move them.
  {
    std::vector<int> pinned(problem.human.size(), -1);
    std::map<int, int> pinned_to;  // Mt index -> how many human places
    for (int i = 0; i < graph.places_size(); ++i) {
      if (i == robot_human) continue;
      const v1::HumanPlace& said = graph.places(i);
      std::vector<std::string> words{said.name()};
      words.insert(words.end(), said.aliases().begin(), said.aliases().end());
      std::set<int> found;
      for (const std::string& word : words) {
        for (const v1::Place* place : snapshot.FindPlacesByName(word)) {
          auto it = index_of.find(place->id());
          if (it != index_of.end()) found.insert(it->second);
        }
      }
      if (found.size() == 1 && *found.begin() != problem.anchor_mt) {
        pinned[i] = *found.begin();
        ++pinned_to[pinned[i]];
      }
    }
    bool any = false;
    for (int& pin : pinned) {
      if (pin >= 0 && pinned_to[pin] > 1) pin = -1;  // said of two places: no pin
      any |= pin >= 0;
    }
    if (any) problem.pinned = std::move(pinned);
  }

  // Ask rather than guess: a name said with nothing that places it (no
  // side, position, size or connection; not the robot's place, not a name
  // the map knows) would land on whichever room is left over. It is kept
  // off every room, and asked about.
  {
    std::set<std::string> related;
    for (const v1::HumanConnection& connection : graph.connections()) {
      related.insert(NameKey(connection.place_a()));
      related.insert(NameKey(connection.place_b()));
    }
    std::vector<int> every_place(problem.mt.size());
    std::iota(every_place.begin(), every_place.end(), 0);
    for (int i = 0; i < graph.places_size(); ++i) {
      const v1::HumanPlace& said = graph.places(i);
      // Words that name nothing ("planted closer together") go on no room,
      // however they were placed.
      const bool no_name = problem.human[i].prior < options.min_name_likelihood() &&
                           i != robot_human && !said.robot_is_here() &&
                           (problem.pinned.empty() || problem.pinned[i] < 0);
      if (no_name) {
        problem.forbidden.resize(problem.human.size());
        problem.forbidden[i] = every_place;
        continue;
      }
      if (i == robot_human || said.direction() != v1::DIRECTION_UNSPECIFIED ||
          said.order() != 0 || said.has_size() || said.robot_is_here() ||
          CorridorWord(said.kind()) || related.count(NameKey(said.name())) ||
          (!problem.pinned.empty() && problem.pinned[i] >= 0)) {
        continue;
      }
      problem.forbidden.resize(problem.human.size());
      problem.forbidden[i] = every_place;
    }
  }

  absl::StatusOr<merge::MergeSolution> solved = merge::SolveMerge(problem, options);
  if (!solved.ok()) return solved.status();
  const merge::MergeSolution& solution = *solved;

  // Ask rather than guess: a place is named only when its room is better
  // than any other room it could have, by the margin. Each place in turn is
  // kept off its room and the matching searched again; as good a matching
  // without that room means the words do not tell which room it is.
  std::vector<bool> ambiguous(problem.human.size(), false);
  if (options.ambiguity_margin() > 0 && problem.has_pose) {
    config::MergeOptions quick = options;
    quick.set_max_millis(std::max(1, options.max_millis() / 4));
    for (size_t i = 0; i < problem.human.size(); ++i) {
      if (static_cast<int>(i) == robot_human || solution.sets[i].empty()) continue;
      if (!problem.pinned.empty() && problem.pinned[i] >= 0) continue;
      merge::MergeProblem other = problem;
      other.forbidden = problem.forbidden;
      other.forbidden.resize(problem.human.size());
      other.forbidden[i] = solution.sets[i];
      absl::StatusOr<merge::MergeSolution> alternative = merge::SolveMerge(other, quick);
      if (alternative.ok() && !alternative->sets[i].empty() &&
          alternative->fitness >= solution.fitness - options.ambiguity_margin()) {
        ambiguous[i] = true;
      }
    }
  }
  report.set_fitness(solution.fitness);
  report.set_proven_optimal(solution.proven_optimal);
  report.set_seconds(solution.seconds);
  const int64_t version = snapshot.version() + 1;
  report.set_version(version);

  // The change: one place per matched human place, names on it.
  storage::MapChange& change = out.change;
  change.base_version = snapshot.version();
  change.delta.set_cause("merge");
  std::map<std::string, v1::Place> changed;   // by id
  std::set<std::string> removed;
  std::map<std::string, std::string> moved;   // merged-away id -> kept id
  const auto now = NowTimestamp();
  auto editable = [&](const std::string& id) -> v1::Place& {
    auto it = changed.find(id);
    if (it == changed.end()) it = changed.emplace(id, *snapshot.FindPlace(id)).first;
    *it->second.mutable_updated() = now;
    return it->second;
  };

  for (size_t i = 0; i < problem.human.size(); ++i) {
    const std::vector<int>& set = solution.sets[i];
    if (implicit_here && static_cast<int>(i) == robot_human) continue;
    const v1::HumanPlace& said = graph.places(static_cast<int>(i));
    v1::MergeMatch* match = report.add_matches();
    match->set_human_place(said.name());
    if (set.empty()) {
      out.unmatched.push_back(said.name());
      continue;
    }
    if (ambiguous[i]) {
      match->add_disagreements("more than one room fits what was said: not named, asked");
      out.ambiguous.push_back(said.name());
      continue;
    }
    const double confidence = solution.confidence[i] * confidence_factor;
    match->set_confidence(confidence);
    // Several places for one human place: one place of them all.
    std::vector<std::string> ids;
    for (int k : set) ids.push_back(places[k]->id());
    std::string kept = ids.front();
    for (const std::string& id : ids) {
      const v1::Place* p = snapshot.FindPlace(id);
      const v1::Place* best = snapshot.FindPlace(kept);
      if (p->words_size() > best->words_size() ||
          (p->words_size() == best->words_size() && p->area() > best->area())) {
        kept = id;
      }
    }
    v1::Place& place = editable(kept);
    if (ids.size() > 1) {
      double area = 0, cx = 0, cy = 0;
      std::vector<Vec2> outline;
      place.clear_vertices();
      place.clear_walls();
      for (const std::string& id : ids) {
        const v1::Place* member = snapshot.FindPlace(id);
        area += member->area();
        cx += member->area() * member->center().x();
        cy += member->area() * member->center().y();
        for (int k : member->vertices()) place.add_vertices(k);
        for (const v1::Wall& wall : member->walls()) *place.add_walls() = wall;
        for (Vec2 p : ToVecs(member->polygon())) outline.push_back(p);
        if (id == kept) continue;
        for (const v1::Word& word : member->words()) AddWord(&place, word);
        removed.insert(id);
        moved[id] = kept;
      }
      std::sort(place.mutable_vertices()->begin(), place.mutable_vertices()->end());
      place.set_area(area);
      if (area > 0) {
        place.mutable_center()->set_x(cx / area);
        place.mutable_center()->set_y(cy / area);
      }
      *place.mutable_polygon() = ToPolygon(ConvexHull(outline));
    }
    for (int k : set) match->add_vertices(k);
    match->add_place_ids(kept);
    if (CorridorWord(said.kind())) place.set_kind(v1::PLACE_KIND_CORRIDOR);
    if (place.category().empty() && !said.kind().empty()) place.set_category(said.kind());

    // The words, unless a person already gave them to another place.
    std::vector<std::pair<std::string, v1::WordRole>> words{{said.name(), v1::WORD_ROLE_NAME}};
    for (const std::string& alias : said.aliases()) words.push_back({alias, v1::WORD_ROLE_ALIAS});
    for (auto [text, role] : words) {
      bool taken = false;
      for (const v1::Place* other : snapshot.FindPlacesByName(text)) {
        if (std::find(ids.begin(), ids.end(), other->id()) != ids.end()) continue;
        const v1::Word* theirs = FindWord(*other, text);
        if (theirs == nullptr) continue;
        if (theirs->confirmed()) {
          report.add_conflicts(absl::StrCat("'", text, "' is already the confirmed name of ",
                                            DisplayName(*other), " (", other->id(),
                                            "): I left it there"));
          taken = true;
        } else if (!removed.count(other->id())) {
          // An older guess: this description replaces it.
          RemoveWord(&editable(other->id()), text);
        }
      }
      if (taken) continue;
      v1::Word word;
      word.set_text(text);
      word.set_role(role);
      word.set_source(v1::WORD_SOURCE_MERGE);
      word.set_confirmed(false);
      word.set_confidence(confidence);
      word.set_speaker(request.speaker);
      word.set_merge_version(version);
      *word.mutable_created() = now;
      const v1::Word* name = NameWord(place);
      if (role == v1::WORD_ROLE_NAME && name != nullptr && name->confirmed() &&
          !SameName(name->text(), text)) {
        word.set_role(v1::WORD_ROLE_ALIAS);  // a confirmed name stays the name
      }
      AddWord(&place, word);
    }

    // What did not agree.
    const merge::HumanVertex& human = problem.human[i];
    if (human.has_area) {
      double area = 0;
      for (int k : set) area += problem.mt[k].area;
      const double score = 1 - std::abs(human.area - area) / std::max(human.area, area);
      if (score < 0.6) {
        match->add_disagreements(absl::StrFormat(
            "said %.0f m2, but the place measures %.0f m2", human.area, area));
      }
    }
    if (problem.has_pose && human.direction != v1::DIRECTION_UNSPECIFIED) {
      // Where the place lies from the robot: from the door to the robot's
      // place when there is one, else from the robot.
      double cx = 0, cy = 0, total = 0;
      for (int k : set) {
        cx += problem.mt[k].area * problem.mt[k].center.x;
        cy += problem.mt[k].area * problem.mt[k].center.y;
        total += problem.mt[k].area;
      }
      Vec2 to = total > 0 ? Vec2{cx / total, cy / total} : problem.mt[set.front()].center;
      Vec2 from = problem.robot;
      if (problem.anchor_mt >= 0) {
        const std::vector<int>& anchor = solution.sets[problem.anchor_human];
        for (const merge::MtEdge& edge : problem.mt_edges) {
          const bool a_in = std::find(set.begin(), set.end(), edge.a) != set.end();
          const bool b_in = std::find(set.begin(), set.end(), edge.b) != set.end();
          const int other = a_in ? edge.b : (b_in ? edge.a : -1);
          if (other >= 0 && std::find(anchor.begin(), anchor.end(), other) != anchor.end()) {
            from = edge.door;
            break;
          }
        }
      }
      const double bearing =
          NormalizeAngle(std::atan2(to.y - from.y, to.x - from.x) - problem.heading);
      const char* seen = std::abs(bearing) <= M_PI / 4       ? "ahead of me"
                         : std::abs(bearing) >= 3 * M_PI / 4 ? "behind me"
                         : bearing > 0                       ? "on my left"
                                                             : "on my right";
      const char* said = human.direction == v1::DIRECTION_LEFT    ? "on my left"
                         : human.direction == v1::DIRECTION_RIGHT ? "on my right"
                         : human.direction == v1::DIRECTION_FRONT ? "ahead of me"
                                                                  : "behind me";
      if (std::string(seen) != said) {
        match->add_disagreements(absl::StrCat("you said it is ", said, ", but the place I "
                                              "matched lies ", seen));
      }
    }
  }
  // Places merged away: their connections move to the place they joined.
  for (const std::string& id : removed) {
    changed.erase(id);
    change.delta.add_places_removed(id);
  }
  for (const auto& [id, connection] : snapshot.connections()) {
    const bool a = moved.count(connection.place_a()) > 0;
    const bool b = moved.count(connection.place_b()) > 0;
    if (!a && !b) continue;
    v1::Connection copy = connection;
    if (a) copy.set_place_a(moved[connection.place_a()]);
    if (b) copy.set_place_b(moved[connection.place_b()]);
    if (copy.place_a() == copy.place_b()) {
      change.delta.add_connections_removed(id);  // now inside one place
    } else {
      *change.delta.add_connections_changed() = std::move(copy);
    }
  }
  for (const auto& [id, object] : snapshot.objects()) {
    v1::ObjectInstance copy = object;
    bool touched = false;
    for (v1::Relation& relation : *copy.mutable_relations()) {
      auto it = moved.find(relation.place_id());
      if (relation.target_case() == v1::Relation::kPlaceId && it != moved.end()) {
        relation.set_place_id(it->second);
        touched = true;
      }
    }
    if (touched) *change.delta.add_objects_changed() = std::move(copy);
  }
  for (auto& [id, place] : changed) *change.delta.add_places_changed() = std::move(place);
  change.undo = UndoDelta(snapshot, change.delta);
  return out;
}

}  // namespace hyselam::map
