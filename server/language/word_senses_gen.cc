// Build tool: reads WordNet 3.0 (Debian's wordnet-base, /usr/share/wordnet)
// and writes a C++ file with one line per English word that says what kind
// of thing its common senses are, for the name likelihood
// (name_likelihood.h):
//
//   P  a noun for a place people walk into (a room, a building, a chamber)
//   T  a noun for a thing (furniture, a container, a device, a covering)
//   H  a noun for a person ("fool", "servant")
//   V  no noun: an adverb or a verb only ("likewise", "standeth" is unknown)
//   A  no noun: an adjective (maybe also a verb or an adverb)
//
// Nouns of any other kind (an act, a substance, a plant) are not listed:
// like a word WordNet does not know, they may be any name. Only one-word
// lemmas are written. Usage: word_senses_gen WORDNET_DIR OUT.cc
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

struct Synset {
  int lexfile = 0;
  std::string first_word;
  std::vector<long> hypernyms;
};

// Hypernyms whose descendants are places (lemma of the synset's first word).
const std::set<std::string> kPlaceRoots = {
    "room",    "building",  "area",          "chamber",  "structure",
    "housing", "workplace", "establishment", "dwelling", "enclosure"};
// Below a place root but not walked into: a door is a barrier.
const std::set<std::string> kNotPlaces = {
    "barrier",   "obstruction", "surface", "column", "supporting_structure",
    "framework", "memorial"};
const std::set<std::string> kThingRoots = {
    "instrumentality", "covering", "commodity", "decoration", "artifact"};
constexpr int kLexPerson = 18;

bool ReadSynsets(const std::string& path,
                 std::unordered_map<long, Synset>* out) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == ' ') continue;  // the licence header
    std::istringstream fields(line);
    long offset = 0;
    int lexfile = 0;
    std::string type, count_hex;
    fields >> offset >> lexfile >> type >> count_hex;
    Synset synset;
    synset.lexfile = lexfile;
    const int words = std::stoi(count_hex, nullptr, 16);
    for (int i = 0; i < words; ++i) {
      std::string word, lex_id;
      fields >> word >> lex_id;
      if (i == 0) synset.first_word = word;
    }
    int pointers = 0;
    fields >> pointers;
    for (int i = 0; i < pointers; ++i) {
      std::string symbol, pos, source_target;
      long target = 0;
      fields >> symbol >> target >> pos >> source_target;
      if ((symbol == "@" || symbol == "@i") && pos == "n")
        synset.hypernyms.push_back(target);
    }
    (*out)[offset] = std::move(synset);
  }
  return true;
}

// lemma -> synset offsets, most frequent sense first.
bool ReadIndex(const std::string& path,
               std::map<std::string, std::vector<long>>* out) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == ' ') continue;
    std::istringstream fields(line);
    std::string lemma, pos;
    int synsets = 0, pointer_kinds = 0;
    fields >> lemma >> pos >> synsets >> pointer_kinds;
    for (int i = 0; i < pointer_kinds; ++i) {
      std::string skip;
      fields >> skip;
    }
    int sense_count = 0, tagsense = 0;
    fields >> sense_count >> tagsense;
    std::vector<long> offsets;
    for (int i = 0; i < synsets; ++i) {
      long offset = 0;
      fields >> offset;
      offsets.push_back(offset);
    }
    (*out)[lemma] = std::move(offsets);
  }
  return true;
}

char SenseClass(const std::unordered_map<long, Synset>& synsets, long offset) {
  auto it = synsets.find(offset);
  if (it == synsets.end()) return 0;
  if (it->second.lexfile == kLexPerson) return 'H';
  std::set<long> seen;
  std::vector<long> stack{offset};
  bool place = false, not_place = false, thing = false;
  while (!stack.empty()) {
    const long at = stack.back();
    stack.pop_back();
    if (!seen.insert(at).second) continue;
    auto s = synsets.find(at);
    if (s == synsets.end()) continue;
    place |= kPlaceRoots.count(s->second.first_word) > 0;
    not_place |= kNotPlaces.count(s->second.first_word) > 0;
    thing |= kThingRoots.count(s->second.first_word) > 0;
    for (long up : s->second.hypernyms) stack.push_back(up);
  }
  if (place && !not_place) return 'P';
  if (thing) return 'T';
  return 0;
}

bool OneWord(const std::string& lemma) {
  for (char c : lemma) {
    if (!((c >= 'a' && c <= 'z') || c == '-' || c == '\'')) return false;
  }
  return !lemma.empty();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: word_senses_gen WORDNET_DIR OUT.cc\n";
    return 2;
  }
  const std::string dir = argv[1];
  std::unordered_map<long, Synset> synsets;
  std::map<std::string, std::vector<long>> nouns, adjectives, adverbs, verbs;
  if (!ReadSynsets(dir + "/data.noun", &synsets) ||
      !ReadIndex(dir + "/index.noun", &nouns) ||
      !ReadIndex(dir + "/index.adj", &adjectives) ||
      !ReadIndex(dir + "/index.adv", &adverbs) ||
      !ReadIndex(dir + "/index.verb", &verbs)) {
    std::cerr << "word_senses_gen: cannot read WordNet in " << dir
              << " (Debian package wordnet-base)\n";
    return 1;
  }
  std::map<std::string, char> classes;
  for (const auto& [lemma, offsets] : nouns) {
    if (!OneWord(lemma) || offsets.empty()) continue;
    // A place when one of its three commonest senses is ("locker": a
    // compartment); else what its commonest sense is.
    char word_class = 0;
    for (size_t i = 0; i < offsets.size() && i < 3; ++i) {
      if (SenseClass(synsets, offsets[i]) == 'P') word_class = 'P';
    }
    if (word_class == 0) word_class = SenseClass(synsets, offsets.front());
    if (word_class != 0) classes[lemma] = word_class;
  }
  auto add_non_noun = [&](const std::map<std::string, std::vector<long>>& index,
                          char c) {
    for (const auto& [lemma, offsets] : index) {
      if (!OneWord(lemma) || nouns.count(lemma)) continue;
      if (c == 'A' || classes.count(lemma) == 0) classes[lemma] = c;
    }
  };
  add_non_noun(adverbs, 'V');
  add_non_noun(verbs, 'V');
  add_non_noun(adjectives, 'A');

  std::ofstream out(argv[2]);
  out << "// Generated by word_senses_gen from WordNet 3.0: do not edit.\n"
         "namespace hyselam::language {\n"
         "extern const char kWordSensesText[];\n"
         "const char kWordSensesText[] =\n";
  std::string line;
  for (const auto& [lemma, c] : classes) {
    line += lemma;
    line += ' ';
    line += c;
    line += "\\n";
    if (line.size() > 100) {
      out << "    \"" << line << "\"\n";
      line.clear();
    }
  }
  out << "    \"" << line << "\";\n}  // namespace hyselam::language\n";
  if (!out) {
    std::cerr << "word_senses_gen: cannot write " << argv[2] << "\n";
    return 1;
  }
  return 0;
}
