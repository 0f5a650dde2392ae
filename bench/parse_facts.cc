// TopoParser against the example descriptions: the fraction of stated facts
// it recovers, and its speed.
//
//   parse_facts [--data DIR] [--iterations N]
//
// DIR (default ../shared/data/descriptions) holds floors/floor_N.json (a
// description with its rooms, sides, orders, aliases, the size hint and the
// object) and sentences.md (one sentence per line, "=>", the facts it
// states in a small fixed vocabulary). Both are read at run time; nothing
// of them is built in. Every fact is checked against the parse: a room's
// name, side, order and aliases; sizes; counts; namings, virtual places and
// glass walls; object facts; question kinds and their subjects; mission
// goals.
//
// Speed: the median time to parse a 10-sentence description (the first
// floors' texts joined until they hold ten sentences), over N iterations
// (default 2000), with the tokenizer's time on the same text as the
// baseline.

#include <algorithm>
#include <random>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "bench/flags.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "server/common/text.h"
#include "server/language/chunker.h"
#include "server/language/notation.h"
#include "server/language/parser.h"
#include "server/language/tokenizer.h"
#include "server/language/tokenizer.h"

namespace {

namespace fs = std::filesystem;
using hyselam::SameName;
namespace v1 = hyselam::v1;

struct Tally {
  int facts = 0;
  int recovered = 0;
  std::vector<std::string> missed;

  void Check(bool ok, const std::string& what) {
    ++facts;
    recovered += ok ? 1 : 0;
    if (!ok) missed.push_back(what);
  }
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const v1::HumanPlace* FindPlace(const v1::ParseResult& parse, const std::string& name) {
  for (const v1::HumanPlace& place : parse.description().places()) {
    if (SameName(place.name(), name)) return &place;
  }
  return nullptr;
}

bool HasAlias(const v1::HumanPlace* place, const std::string& alias) {
  if (place == nullptr) return false;
  for (const std::string& a : place->aliases()) {
    if (SameName(a, alias)) return true;
  }
  return false;
}

bool SizeIs(const v1::HumanPlace* place, double a, double b) {
  if (place == nullptr || !place->has_size()) return false;
  auto near = [](double x, double y) { return std::abs(x - y) < 0.01; };
  return (near(place->width_m(), a) && near(place->length_m(), b)) ||
         (near(place->width_m(), b) && near(place->length_m(), a));
}

v1::Direction DirectionOf(const std::string& side) {
  if (side == "left") return v1::DIRECTION_LEFT;
  if (side == "right") return v1::DIRECTION_RIGHT;
  if (side == "front" || side == "ahead") return v1::DIRECTION_FRONT;
  if (side == "behind") return v1::DIRECTION_BEHIND;
  return v1::DIRECTION_UNSPECIFIED;
}

// --- The floors -------------------------------------------------------------

void CheckFloor(const fs::path& path, Tally* tally, std::string* text_out) {
  google::protobuf::Struct root;
  if (!google::protobuf::util::JsonStringToMessage(Slurp(path), &root).ok()) {
    tally->Check(false, path.string() + ": unreadable");
    return;
  }
  const auto& f = root.fields();
  const std::string id = path.stem().string();
  const std::string text = f.at("text").string_value();
  *text_out = text;
  const v1::ParseResult parse = hyselam::language::Parse(text);
  tally->Check(!parse.description().robot_place().empty(), id + ": the robot's place");
  int rooms = 0;
  for (const auto& value : f.at("rooms").list_value().values()) {
    const auto& r = value.struct_value().fields();
    const std::string name = r.at("name").string_value();
    const v1::HumanPlace* place = FindPlace(parse, name);
    ++rooms;
    tally->Check(place != nullptr, id + ": " + name);
    tally->Check(place != nullptr &&
                     place->direction() == DirectionOf(r.at("side").string_value()),
                 id + ": " + name + " on the " + r.at("side").string_value());
    const int order = static_cast<int>(r.at("order").number_value()) + 1;
    tally->Check(place != nullptr && place->order() == order,
                 id + ": " + name + " at position " + std::to_string(order));
    for (const auto& alias : r.at("aliases").list_value().values()) {
      tally->Check(HasAlias(place, alias.string_value()),
                   id + ": " + name + " alias " + alias.string_value());
    }
  }
  if (f.count("size_hint")) {
    const auto& s = f.at("size_hint").struct_value().fields();
    const std::string name = s.at("place").string_value();
    const auto& size = s.at("size_m").list_value();
    tally->Check(SizeIs(FindPlace(parse, name), size.values(0).number_value(),
                        size.values(1).number_value()),
                 id + ": size of " + name);
  }
  if (absl::StrContains(absl::AsciiStrToLower(text), "divided into")) {
    tally->Check(parse.description().room_count() == rooms, id + ": the room count");
  }
  if (f.count("object")) {
    const auto& o = f.at("object").struct_value().fields();
    const std::string object = o.at("name").string_value();
    const std::string support = o.count("support") ? o.at("support").string_value() : "";
    const std::string place = o.at("place").string_value();
    bool on_support = support.empty(), support_in_place = support.empty(), object_in_place = false;
    for (const v1::ObjectFact& fact : parse.objects()) {
      if (SameName(fact.object(), object) && !support.empty() && SameName(fact.target(), support)) {
        on_support = true;
      }
      if (SameName(fact.object(), support) && fact.target_is_place() &&
          SameName(fact.target(), place)) {
        support_in_place = true;
      }
      if (SameName(fact.object(), object) && fact.target_is_place() &&
          SameName(fact.target(), place)) {
        object_in_place = true;
      }
    }
    tally->Check(on_support, id + ": the " + object + " on the " + support);
    tally->Check(support.empty() ? object_in_place : support_in_place,
                 id + ": the " + (support.empty() ? object : support) + " in " + place);
  }
}

// --- sentences.md -------------------------------------------------------------

std::vector<std::string> Quoted(const std::string& text) {
  std::vector<std::string> out;
  static const std::regex quoted("\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), quoted);
       it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> out;
  for (absl::string_view item : absl::StrSplit(list, ',')) {
    std::string name(absl::StripAsciiWhitespace(item));
    if (!name.empty()) out.push_back(name);
  }
  return out;
}

bool RelationMatches(v1::RelationWord word, const std::string& said) {
  if (said == "in" || said == "at") {
    return word == v1::RELATION_AT || word == v1::RELATION_IN || word == v1::RELATION_INSIDE;
  }
  if (said == "over") return word == v1::RELATION_OVER;
  if (said == "on top of") return word == v1::RELATION_TOP || word == v1::RELATION_ON;
  if (said == "on") return word == v1::RELATION_ON || word == v1::RELATION_TOP;
  if (said == "left of") return word == v1::RELATION_LEFT;
  if (said == "right of") return word == v1::RELATION_RIGHT;
  if (said == "near" || said == "next to") {
    return word == v1::RELATION_NEAR || word == v1::RELATION_NEXT_TO;
  }
  if (said == "under") return word == v1::RELATION_UNDER;
  return false;
}

// One fact of the "=>" part, checked on the parse.
void CheckFact(const std::string& section, const std::string& fact, const v1::ParseResult& parse,
               const std::string& where, Tally* tally) {
  static const std::regex here_is(R"(^here = (.+)$)");
  static const std::regex side_list(R"(^(left|right|front|behind)( of here)?( in order)?: (.+)$)");
  static const std::regex count(R"(^(\d+) rooms$)");
  static const std::regex alias(R"(^(.+?) alias \"([^\"]+)\"$)");
  static const std::regex size(R"(^(.+?) (\d+(?:\.\d+)?)x(\d+(?:\.\d+)?) m$)");
  static const std::regex radius(R"(radius (\d+(?:\.\d+)?) m)");
  static const std::regex object(
      R"(^(.+?) (in|at|over|on top of|on|left of|right of|next to|near|under) (?:the )?(.+?)(?: \((?:on|over) (?:the )?(.+)\))?(?:, .*)?$)");
  static const std::regex go(R"((go|fetch|bring|find)\(([^)]*)\))");
  static const std::regex near_fact(R"(^fact: (.+?) near (.+)$)");
  std::smatch m;
  const std::string label = where + ": " + fact;

  if (section.find("Questions") != std::string::npos) return;  // checked per sentence
  if (std::regex_match(fact, m, here_is)) {
    tally->Check(SameName(parse.description().robot_place(), m[1].str()), label);
  } else if (std::regex_match(fact, m, side_list)) {
    const std::vector<std::string> names = SplitList(m[4].str());
    const v1::Direction direction = DirectionOf(m[1].str());
    for (size_t i = 0; i < names.size(); ++i) {
      const v1::HumanPlace* place = FindPlace(parse, names[i]);
      tally->Check(place != nullptr && place->direction() == direction,
                   where + ": " + names[i] + " " + m[1].str());
      if (names.size() > 1 || m[3].matched) {
        tally->Check(place != nullptr && place->order() == static_cast<int>(i) + 1,
                     where + ": " + names[i] + " at position " + std::to_string(i + 1));
      }
    }
  } else if (std::regex_match(fact, m, count)) {
    tally->Check(parse.description().room_count() == std::stoi(m[1].str()), label);
  } else if (!absl::StartsWith(fact, "here named") && std::regex_match(fact, m, alias)) {
    tally->Check(HasAlias(FindPlace(parse, m[1].str()), m[2].str()), label);
  } else if (std::regex_match(fact, m, size)) {
    tally->Check(SizeIs(FindPlace(parse, m[1].str()), std::stod(m[2].str()), std::stod(m[3].str())),
                 label);
  } else if (absl::StartsWith(fact, "here named")) {
    const std::vector<std::string> quoted = Quoted(fact);
    const bool named = !parse.namings().empty() && !quoted.empty() &&
                       SameName(parse.namings(0).name(), quoted[0]);
    tally->Check(named, label);
    for (size_t i = 1; i < quoted.size(); ++i) {
      bool has = false;
      for (const auto& naming : parse.namings()) {
        for (const std::string& a : naming.aliases()) has |= SameName(a, quoted[i]);
      }
      tally->Check(has, where + ": alias " + quoted[i]);
    }
  } else if (absl::StrContains(fact, "virtual place")) {
    const bool found = !parse.virtual_places().empty();
    tally->Check(found, label);
    if (std::regex_search(fact, m, radius)) {
      tally->Check(found && std::abs(parse.virtual_places(0).radius_m() - std::stod(m[1].str())) < 1e-6,
                   where + ": radius " + m[1].str());
    }
    const std::vector<std::string> quoted = Quoted(fact);
    if (!quoted.empty()) {
      tally->Check(found && SameName(parse.virtual_places(0).name(), quoted[0]),
                   where + ": named " + quoted[0]);
    }
  } else if (absl::StrContains(fact, "glass wall")) {
    v1::Direction direction = v1::DIRECTION_FRONT;
    if (absl::StrContains(fact, "left")) direction = v1::DIRECTION_LEFT;
    if (absl::StrContains(fact, "right")) direction = v1::DIRECTION_RIGHT;
    tally->Check(!parse.glass_walls().empty() && parse.glass_walls(0).direction() == direction,
                 label);
  } else if (absl::StartsWith(fact, "goal")) {
    std::vector<std::pair<std::string, std::string>> goals;
    for (auto it = std::sregex_iterator(fact.begin(), fact.end(), go);
         it != std::sregex_iterator(); ++it) {
      goals.push_back({(*it)[1], (*it)[2]});
    }
    std::vector<const v1::MissionGoal*> parsed;
    for (const auto& mission : parse.missions()) {
      for (const auto& goal : mission.goals()) parsed.push_back(&goal);
    }
    for (size_t i = 0; i < goals.size(); ++i) {
      const auto& [action, argument] = goals[i];
      bool ok = i < parsed.size();
      if (ok && action == "go") {
        ok = parsed[i]->action() == v1::MissionGoal::ACTION_GO &&
             SameName(parsed[i]->target(), argument);
      } else if (ok && action == "fetch") {
        std::vector<std::string> words = absl::StrSplit(argument, " on ");
        ok = parsed[i]->action() == v1::MissionGoal::ACTION_FETCH &&
             SameName(parsed[i]->object(), words[0]) &&
             (words.size() < 2 || SameName(parsed[i]->support(), words[1]));
      } else if (ok && action == "bring") {
        ok = parsed[i]->action() == v1::MissionGoal::ACTION_BRING &&
             SameName(parsed[i]->target(), argument);
      }
      tally->Check(ok, where + ": goal " + action + "(" + argument + ")");
    }
  } else if (std::regex_match(fact, m, near_fact)) {
    bool found = false;
    for (const auto& c : parse.description().connections()) {
      found |= (SameName(c.place_a(), m[1].str()) && SameName(c.place_b(), m[2].str())) ||
               (SameName(c.place_a(), m[2].str()) && SameName(c.place_b(), m[1].str()));
    }
    tally->Check(found, label);
  } else if (section.find("Objects") != std::string::npos && std::regex_match(fact, m, object)) {
    const std::string name = m[1].str(), relation = m[2].str(), target = m[3].str();
    const std::string support = m[4].matched ? m[4].str() : "";
    bool found = false;
    for (const v1::ObjectFact& o : parse.objects()) {
      if (!SameName(o.object(), name)) continue;
      // Anything related to a place is in it (the object map stores it AT).
      const bool placed = o.target_is_place() && (relation == "at" || relation == "in");
      if (SameName(o.target(), target) && (placed || RelationMatches(o.relation(), relation))) {
        found = true;
      }
      if (!support.empty() && SameName(o.target(), support)) found = true;
    }
    tally->Check(found, label);
  } else {
    tally->Check(false, label + " (a fact this benchmark cannot read)");
  }
}

void CheckQuestion(const std::string& sentence, const std::string& facts,
                   const v1::ParseResult& parse, Tally* tally) {
  using Q = v1::Question;
  Q::Kind want = Q::KIND_UNSPECIFIED;
  std::string subject, from, to;
  static const std::regex objects_at(R"(objects at (.+))");
  static const std::regex route_here(R"(route from here to (.+?)(,|$))");
  static const std::regex route_between(R"(route (.+?) -> (.+))");
  std::smatch m;
  if (absl::StrContains(facts, "chain")) {
    want = Q::KIND_WHERE_IS;
  } else if (std::regex_search(facts, m, objects_at)) {
    want = Q::KIND_WHAT_IS_IN;
    subject = m[1].str();
  } else if (absl::StrContains(facts, "speaking robot's place")) {
    want = Q::KIND_WHERE_AM_I;
  } else if (std::regex_search(facts, m, route_here)) {
    want = Q::KIND_ROUTE;
    to = m[1].str();
  } else if (std::regex_search(facts, m, route_between)) {
    want = Q::KIND_ROUTE;
    from = m[1].str();
    to = m[2].str();
  } else if (absl::StrContains(facts, "unnamed")) {
    want = Q::KIND_UNNAMED_PLACES;
  } else if (absl::StrContains(facts, "count of rooms")) {
    want = Q::KIND_COUNT_PLACES;
  }
  const bool kind_ok = !parse.questions().empty() && parse.questions(0).kind() == want;
  tally->Check(want != Q::KIND_UNSPECIFIED && kind_ok, sentence + ": the question");
  if (!subject.empty()) {
    tally->Check(kind_ok && SameName(parse.questions(0).subject(), subject),
                 sentence + ": about " + subject);
  }
  if (!to.empty()) {
    tally->Check(kind_ok && SameName(parse.questions(0).to(), to), sentence + ": to " + to);
  }
  if (!from.empty()) {
    tally->Check(kind_ok && SameName(parse.questions(0).from(), from),
                 sentence + ": from " + from);
  }
}

void CheckSentences(const fs::path& path, Tally* tally) {
  std::ifstream in(path);
  std::string line, section;
  while (std::getline(in, line)) {
    if (absl::StartsWith(line, "## ")) {
      section = line;
      continue;
    }
    if (!absl::StartsWith(line, "- ")) continue;
    const size_t arrow = line.find(" => ");
    if (arrow == std::string::npos) continue;
    const std::string sentences = line.substr(2, arrow - 2);
    const std::string facts = line.substr(arrow + 4);
    if (section.find("Questions") != std::string::npos) {
      for (absl::string_view one : absl::StrSplit(sentences, " / ")) {
        const std::string sentence(one);
        CheckQuestion(sentence, facts, hyselam::language::Parse(sentence), tally);
      }
      continue;
    }
    const v1::ParseResult parse = hyselam::language::Parse(sentences);
    // "here named "X", alias "Y"" is one fact with its parts.
    std::vector<std::string> items;
    if (absl::StartsWith(facts, "here named")) {
      items.push_back(facts);
    } else {
      for (absl::string_view item : absl::StrSplit(facts, "; ")) items.emplace_back(item);
    }
    static const std::regex remark(R"( \([^)]*\)$)");
    static const std::regex one_size(R"(^.+? \d+(?:\.\d+)?x\d+(?:\.\d+)? m$)");
    for (std::string item : items) {
      item = std::string(absl::StripAsciiWhitespace(item));
      // What the server does with the statement, not what the text says.
      if (item == "ask for its name" || item == "size from the gridmap") continue;
      if (section.find("Objects") == std::string::npos) item = std::regex_replace(item, remark, "");
      // "room2 6x8 m, room4 6x6 m": several sizes in one item.
      std::vector<std::string> parts = absl::StrSplit(item, ", ");
      const bool sizes = parts.size() > 1 && std::all_of(parts.begin(), parts.end(), [](const std::string& p) {
        return std::regex_match(p, one_size);
      });
      if (!sizes) parts = {item};
      for (const std::string& part : parts) {
        CheckFact(section, part, parse, sentences.substr(0, 40), tally);
      }
    }
  }
}

template <typename F>
double MedianMicros(int iterations, F f) {
  std::vector<double> times;
  times.reserve(iterations);
  for (int i = 0; i < iterations; ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    times.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data/descriptions";
  int iterations = 2000;
  if (!hyselam::bench::CheckFlags(argc, argv, {"--data", "--iterations"},
                                   "parse_facts [--data DIR] [--iterations N]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--data") data = argv[i + 1];
    if (flag == "--iterations") iterations = std::max(1, std::atoi(argv[i + 1]));
  }
  std::vector<fs::path> floors;
  if (fs::is_directory(fs::path(data) / "floors")) {
    for (const auto& entry : fs::directory_iterator(fs::path(data) / "floors")) {
      if (entry.path().extension() == ".json") floors.push_back(entry.path());
    }
  }
  std::sort(floors.begin(), floors.end());
  if (floors.empty() || !fs::exists(fs::path(data) / "sentences.md")) {
    std::fprintf(stderr, "no floors/*.json or sentences.md under %s\n", data.c_str());
    return 1;
  }

  Tally floor_tally, sentence_tally;
  std::vector<std::string> texts;
  for (const fs::path& path : floors) {
    std::string text;
    CheckFloor(path, &floor_tally, &text);
    texts.push_back(text);
  }
  CheckSentences(fs::path(data) / "sentences.md", &sentence_tally);

  // A 10-sentence description from the floors' texts.
  std::string ten;
  int sentences = 0;
  for (const std::string& text : texts) {
    for (absl::string_view s : absl::StrSplit(text, ". ")) {
      if (sentences == 10) break;
      ten += std::string(s) + ". ";
      ++sentences;
    }
  }
  const int parsed_sentences = hyselam::language::Parse(ten).sentences();
  const double parse_us = MedianMicros(iterations, [&] { hyselam::language::Parse(ten); });
  const double tokenize_us =
      MedianMicros(iterations, [&] { hyselam::language::Tokenize(ten); });

  // Hostile inputs of 64 KiB (the server's limit): frame words with no
  // punctuation, one word repeated, a list that never ends, noise.
  std::vector<std::pair<std::string, std::string>> hostile;
  {
    const std::vector<std::string> frame = absl::StrSplit(
        "on your left is the kitchen then room A and the lab which is also known as the den "
        "first second last door between opposite after before 5 by 4 meters there is a pen on "
        "the desk in",
        ' ');
    std::mt19937 random(1);
    std::string words;
    while (words.size() < 65000) words += frame[random() % frame.size()] + " ";
    hostile.push_back({"frame words, no punctuation", words});
    auto repeat = [](const std::string& unit) {
      std::string out;
      while (out.size() + unit.size() <= 65000) out += unit;
      return out;
    };
    hostile.push_back({"'left' repeated", repeat("left ")});
    hostile.push_back({"'a, ' repeated", repeat("a, ")});
    hostile.push_back({"'between the kitchen and' repeated", repeat("between the kitchen and ")});
    hostile.push_back({"one long list", "On your left: " + repeat("room 7, ")});
    hostile.push_back({"sentences", repeat("On your left is room 1. ")});
    hostile.push_back({"nonsense", repeat("blorp ")});
  }
  double worst_hostile_ms = 0;
  std::string worst_hostile;
  std::vector<std::pair<std::string, double>> hostile_ms;
  // Where the time goes: the notation reader, the tokenizer and the
  // chunker on the notation's text; the rest is the reading.
  std::vector<std::string> hostile_stages;
  for (const auto& [what, text] : hostile) {
    const double ms = MedianMicros(5, [&] { hyselam::language::Parse(text); }) / 1000;
    hostile_ms.emplace_back(what, ms);
    const std::string normal = hyselam::language::NormalizeNotation(text).text;
    const auto tokens = hyselam::language::Tokenize(normal);
    const double notation_ms =
        MedianMicros(3, [&] { hyselam::language::NormalizeNotation(text); }) / 1000;
    const double tokens_ms = MedianMicros(3, [&] { hyselam::language::Tokenize(normal); }) / 1000;
    const double chunks_ms =
        MedianMicros(3, [&] { hyselam::language::ChunkTokens(normal, tokens); }) / 1000;
    char line[160];
    std::snprintf(line, sizeof(line), "notation %.1f, tokens %.1f, chunks %.1f, reading %.1f ms",
                  notation_ms, tokens_ms, chunks_ms,
                  std::max(0.0, ms - notation_ms - tokens_ms - chunks_ms));
    hostile_stages.push_back(line);
    if (ms > worst_hostile_ms) {
      worst_hostile_ms = ms;
      worst_hostile = what;
    }
  }

  auto report = [](const char* what, const Tally& tally) {
    std::printf("%-16s %4d/%-4d facts recovered (%.3f)\n", what, tally.recovered, tally.facts,
                tally.facts ? static_cast<double>(tally.recovered) / tally.facts : 0.0);
    for (const std::string& miss : tally.missed) std::printf("    missed: %s\n", miss.c_str());
  };
  report("floors", floor_tally);
  report("sentences.md", sentence_tally);
  std::printf("10-sentence description (%d sentences, %zu bytes): parse median %.1f us, "
              "tokenize alone %.1f us (parse/tokenize %.1f)\n",
              parsed_sentences, ten.size(), parse_us, tokenize_us,
              tokenize_us > 0 ? parse_us / tokenize_us : 0.0);
  std::printf("64 KiB hostile inputs (%zu kinds): slowest %.1f ms median (%s; goal <= 50 ms)\n",
              hostile.size(), worst_hostile_ms, worst_hostile.c_str());
  for (size_t h = 0; h < hostile_ms.size(); ++h) {
    std::printf("    %-36s %7.1f ms  (%s)\n", hostile_ms[h].first.c_str(), hostile_ms[h].second,
                hostile_stages[h].c_str());
  }
  const bool all = floor_tally.recovered == floor_tally.facts &&
                   sentence_tally.recovered == sentence_tally.facts;
  return all && parse_us < 1000 && worst_hostile_ms <= 50 ? 0 : 1;
}
