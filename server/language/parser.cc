#include "server/language/parser.h"

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "server/language/chunker.h"
#include "server/language/name_likelihood.h"
#include "server/language/reader.h"

namespace hyselam::language {
namespace {

v1::Direction ToDirection(Side side) {
  switch (side) {
    case Side::kLeft: return v1::DIRECTION_LEFT;
    case Side::kRight: return v1::DIRECTION_RIGHT;
    case Side::kFront: return v1::DIRECTION_FRONT;
    case Side::kBehind: return v1::DIRECTION_BEHIND;
    default: return v1::DIRECTION_UNSPECIFIED;
  }
}

v1::TextSpan ToSpan(Span span) {
  v1::TextSpan out;
  out.set_begin(span.begin);
  out.set_end(span.end);
  return out;
}

v1::Question::Kind ToKind(QuestionKind kind) {
  switch (kind) {
    case QuestionKind::kWhereIs: return v1::Question::KIND_WHERE_IS;
    case QuestionKind::kWhatIsIn: return v1::Question::KIND_WHAT_IS_IN;
    case QuestionKind::kWhereAmI: return v1::Question::KIND_WHERE_AM_I;
    case QuestionKind::kRoute: return v1::Question::KIND_ROUTE;
    case QuestionKind::kUnnamedPlaces: return v1::Question::KIND_UNNAMED_PLACES;
    case QuestionKind::kCountPlaces: return v1::Question::KIND_COUNT_PLACES;
    case QuestionKind::kWhatIsThisPlace: return v1::Question::KIND_WHAT_IS_THIS_PLACE;
    case QuestionKind::kWhereIsRobot: return v1::Question::KIND_WHERE_IS_ROBOT;
  }
  return v1::Question::KIND_UNSPECIFIED;
}

v1::MissionGoal::Action ToAction(GoalAction action) {
  switch (action) {
    case GoalAction::kGo: return v1::MissionGoal::ACTION_GO;
    case GoalAction::kFetch: return v1::MissionGoal::ACTION_FETCH;
    case GoalAction::kBring: return v1::MissionGoal::ACTION_BRING;
    case GoalAction::kFind: return v1::MissionGoal::ACTION_FIND;
  }
  return v1::MissionGoal::ACTION_UNSPECIFIED;
}

}  // namespace

v1::ParseResult ToProto(const Reading& reading) {
  v1::ParseResult out;
  const bool described = !reading.places.empty() || !reading.relations.empty() ||
                         reading.room_count > 0 || !reading.robot_place.empty();
  if (described) {
    v1::HumanGraph* graph = out.mutable_description();
    for (const PlaceFact& p : reading.places) {
      v1::HumanPlace* place = graph->add_places();
      place->set_name(p.name);
      const double likelihood = NameLikelihood(p.name);
      place->set_name_likelihood(p.weak_name ? std::min(likelihood, kWeakName) : likelihood);
      // Another name is a noun phrase at least ("i.e.", "likewise" are not).
      for (const std::string& alias : p.aliases) {
        if (NameLikelihood(alias) >= kNoName) place->add_aliases(alias);
      }
      place->set_kind(p.kind);
      place->set_direction(ToDirection(p.side));
      place->set_order(p.order);
      if (p.has_size) {
        place->set_has_size(true);
        place->set_width_m(p.width);
        place->set_length_m(p.length);
        place->set_area_m2(p.area);
        place->set_size_approximate(p.size_approximate);
      }
      place->set_robot_is_here(p.robot_here);
      *place->mutable_span() = ToSpan(p.span);
    }
    for (const PlaceRelation& r : reading.relations) {
      v1::HumanConnection* c = graph->add_connections();
      c->set_place_a(r.a);
      c->set_place_b(r.b);
      c->set_relation(r.words);
    }
    graph->set_robot_place(reading.robot_place);
    graph->set_room_count(reading.room_count);
  }
  for (const Naming& n : reading.namings) {
    v1::Naming* naming = out.add_namings();
    naming->set_name(n.name);
    for (const std::string& alias : n.aliases) naming->add_aliases(alias);
    naming->set_kind(PlaceKind(n.name));
    *naming->mutable_span() = ToSpan(n.span);
  }
  for (const VirtualPlace& v : reading.virtual_places) {
    v1::VirtualPlaceStatement* place = out.add_virtual_places();
    place->set_name(v.name);
    place->set_radius_m(v.radius);
    *place->mutable_span() = ToSpan(v.span);
  }
  for (const GlassWall& g : reading.glass_walls) {
    v1::GlassWallStatement* wall = out.add_glass_walls();
    wall->set_direction(ToDirection(g.side));
    *wall->mutable_span() = ToSpan(g.span);
  }
  for (const ObjectStatement& o : reading.objects) {
    v1::ObjectFact* fact = out.add_objects();
    fact->set_object(o.object);
    fact->set_type(o.type);
    for (const std::string& a : o.attributes) fact->add_attributes(a);
    fact->set_count(o.count);
    fact->set_relation(o.relation);
    fact->set_target(o.target);
    fact->set_target_is_place(o.target_is_place);
    *fact->mutable_span() = ToSpan(o.span);
  }
  for (const QuestionStatement& q : reading.questions) {
    v1::Question* question = out.add_questions();
    question->set_kind(ToKind(q.kind));
    question->set_subject(q.subject);
    question->set_from(q.from);
    question->set_to(q.to);
    question->set_counted(q.counted);
    *question->mutable_span() = ToSpan(q.span);
  }
  for (const MissionStatement& m : reading.missions) {
    v1::Mission* mission = out.add_missions();
    for (const Goal& g : m.goals) {
      v1::MissionGoal* goal = mission->add_goals();
      goal->set_action(ToAction(g.action));
      goal->set_target(g.target);
      goal->set_object(g.object);
      goal->set_relation(g.relation);
      goal->set_support(g.support);
    }
    *mission->mutable_span() = ToSpan(m.span);
  }
  for (size_t i = 0; i < reading.confirmations.size(); ++i) {
    v1::Confirmation* c = out.add_confirmations();
    c->set_affirmative(reading.confirmations[i]);
    if (i < reading.confirmation_spans.size()) {
      *c->mutable_span() = ToSpan(reading.confirmation_spans[i]);
    }
  }
  for (const Denial& d : reading.denied) {
    v1::HumanPlace* place = out.add_denied();
    place->set_name(d.name);
    place->set_direction(ToDirection(d.side));
    place->set_order(d.order);
    *place->mutable_span() = ToSpan(d.span);
  }
  for (const Unclear& u : reading.not_understood) {
    v1::NotUnderstood* n = out.add_not_understood();
    n->set_text(u.text);
    n->set_reason(u.reason);
    *n->mutable_span() = ToSpan(u.span);
  }
  out.set_sentences(reading.sentences);
  for (const std::string& id : reading.answered) out.add_answered(id);
  for (const std::string& id : reading.declined) out.add_declined(id);
  return out;
}

v1::ParseResult Parse(absl::string_view text) { return ToProto(Read(text)); }

v1::ParseResult Parse(absl::string_view text, const ReadContext& context) {
  return ToProto(Read(text, context));
}

std::string PlaceKind(absl::string_view name) { return KindOfName(name); }

bool IsPlaceLike(absl::string_view name) {
  if (!PlaceKind(name).empty()) return true;
  std::vector<std::string> words = absl::StrSplit(name, ' ', absl::SkipEmpty());
  return words.size() == 1 && IsRoomCode(words[0]);
}

void ClearSpans(v1::ParseResult* result) {
  if (result->has_description()) {
    for (v1::HumanPlace& place : *result->mutable_description()->mutable_places()) {
      place.clear_span();
    }
  }
  for (v1::Naming& naming : *result->mutable_namings()) naming.clear_span();
  for (v1::VirtualPlaceStatement& v : *result->mutable_virtual_places()) v.clear_span();
  for (v1::GlassWallStatement& g : *result->mutable_glass_walls()) g.clear_span();
  for (v1::ObjectFact& o : *result->mutable_objects()) o.clear_span();
  for (v1::Question& q : *result->mutable_questions()) q.clear_span();
  for (v1::Mission& m : *result->mutable_missions()) m.clear_span();
  for (v1::Confirmation& c : *result->mutable_confirmations()) c.clear_span();
  for (v1::NotUnderstood& n : *result->mutable_not_understood()) n.clear_span();
  for (v1::HumanPlace& d : *result->mutable_denied()) d.clear_span();
}

}  // namespace hyselam::language
