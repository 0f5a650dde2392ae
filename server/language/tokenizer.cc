#include "server/language/tokenizer.h"

#include <cctype>
#include <map>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"

namespace hyselam::language {
namespace {

bool IsWordByte(unsigned char c) {
  return std::isalnum(c) || c == '\'' || c == '-' || c == '_' || c >= 0x80;
}

std::string Lower(absl::string_view text) {
  std::string out = absl::AsciiStrToLower(text);
  // U+2019 and U+2018 as straight apostrophes.
  for (const std::string curly : {"\xE2\x80\x99", "\xE2\x80\x98"}) {
    for (size_t at = out.find(curly); at != std::string::npos; at = out.find(curly, at)) {
      out.replace(at, curly.size(), "'");
    }
  }
  return out;
}

const std::map<std::string, std::vector<std::string>>& Contractions() {
  static const auto* table = new std::map<std::string, std::vector<std::string>>{
      {"you're", {"you", "are"}},     {"we're", {"we", "are"}},
      {"they're", {"they", "are"}},   {"i'm", {"i", "am"}},
      {"it's", {"it", "is"}},         {"that's", {"that", "is"}},
      {"there's", {"there", "is"}},   {"here's", {"here", "is"}},
      {"what's", {"what", "is"}},     {"where's", {"where", "is"}},
      {"who's", {"who", "is"}},       {"how's", {"how", "is"}},
      {"isn't", {"is", "not"}},       {"aren't", {"are", "not"}},
      {"don't", {"do", "not"}},       {"doesn't", {"does", "not"}},
      {"can't", {"can", "not"}},      {"cannot", {"can", "not"}},
      {"let's", {"let", "us"}},       {"you've", {"you", "have"}},
      {"we've", {"we", "have"}},      {"i've", {"i", "have"}},
      {"you'll", {"you", "will"}},    {"there're", {"there", "are"}},
      {"wasn't", {"was", "not"}},     {"haven't", {"have", "not"}},
      // Chat spellings.
      {"theres", {"there", "is"}},    {"thats", {"that", "is"}},
      {"whats", {"what", "is"}},      {"wheres", {"where", "is"}},
      {"youre", {"you", "are"}},      {"dont", {"do", "not"}},
      {"pls", {"please"}},
      {"plz", {"please"}},            {"thx", {"thanks"}},
      {"we'll", {"we", "will"}},      {"it'll", {"it", "will"}},
      {"i'll", {"i", "will"}},        {"they'll", {"they", "will"}},
      {"teh", {"the"}},               {"rigth", {"right"}},
      {"ppl", {"people"}},            {"btw", {"by", "the", "way"}},
  };
  return *table;
}

const std::map<std::string, double>& NumberWords() {
  static const auto* table = new std::map<std::string, double>{
      {"zero", 0},     {"one", 1},        {"two", 2},        {"three", 3},
      {"four", 4},     {"five", 5},       {"six", 6},        {"seven", 7},
      {"eight", 8},    {"nine", 9},       {"ten", 10},       {"eleven", 11},
      {"twelve", 12},  {"thirteen", 13},  {"fourteen", 14},  {"fifteen", 15},
      {"sixteen", 16}, {"seventeen", 17}, {"eighteen", 18},  {"nineteen", 19},
      {"twenty", 20},  {"thirty", 30},    {"forty", 40},     {"fifty", 50},
      {"sixty", 60},   {"seventy", 70},   {"eighty", 80},    {"ninety", 90},
      {"hundred", 100},
  };
  return *table;
}

// Words a message may open with that carry no meaning.
const std::set<std::string>& Openers() {
  static const auto* words = new std::set<std::string>{
      "robot", "hi", "hello", "hey", "ok", "okay", "please", "dear", "so", "well",
      "listen", "good", "morning", "afternoon", "evening", "there", "buddy", "greetings",
      "alright", "oh", "um", "uh", "thanks", "thank", "you", "finally", "lastly", "also",
      "moreover", "besides", "additionally", "furthermore", "anyway", "and", "now", "then"};
  return *words;
}

void AddWord(const std::string& word, int begin, int end, std::vector<Token>* tokens) {
  const std::string lower = Lower(word);
  auto contraction = Contractions().find(lower);
  if (contraction != Contractions().end()) {
    size_t at = 0;
    for (const std::string& part : contraction->second) {
      Token token;
      // Keep the capital of the first part ("You're" -> "You").
      token.text = at == 0 && std::isupper(static_cast<unsigned char>(word[0]))
                       ? std::string(1, static_cast<char>(std::toupper(part[0]))) + part.substr(1)
                       : part;
      token.lower = part;
      token.begin = begin;
      token.end = end;
      tokens->push_back(token);
      ++at;
    }
    return;
  }
  // "6x8" is 6 by 8.
  const size_t x = lower.find('x');
  if (x != std::string::npos && x > 0 && x + 1 < lower.size() &&
      std::isdigit(static_cast<unsigned char>(lower[x - 1])) &&
      std::isdigit(static_cast<unsigned char>(lower[x + 1]))) {
    AddWord(word.substr(0, x), begin, begin + static_cast<int>(x), tokens);
    AddWord("x", begin + static_cast<int>(x), begin + static_cast<int>(x) + 1, tokens);
    AddWord(word.substr(x + 1), begin + static_cast<int>(x) + 1, end, tokens);
    return;
  }
  // "30m", "5m2", "6m": a number with its unit glued on.
  size_t digits = 0;
  while (digits < lower.size() &&
         (std::isdigit(static_cast<unsigned char>(lower[digits])) || lower[digits] == '.')) {
    ++digits;
  }
  if (digits > 0 && digits < lower.size()) {
    const std::string unit = lower.substr(digits);
    if (unit == "m" || unit == "m2" || unit == "m\xC2\xB2" || unit == "sqm" || unit == "cm") {
      AddWord(word.substr(0, digits), begin, begin + static_cast<int>(digits), tokens);
      AddWord(unit == "m\xC2\xB2" ? "m2" : unit, begin + static_cast<int>(digits), end, tokens);
      return;
    }
  }
  Token token;
  token.text = word;
  token.lower = lower;
  token.begin = begin;
  token.end = end;
  double value = 0;
  if (absl::SimpleAtod(lower, &value) && std::isdigit(static_cast<unsigned char>(lower[0]))) {
    token.is_number = true;
    token.value = value;
  } else if (auto number = NumberWords().find(lower);
             number != NumberWords().end()) {
    token.is_number = true;
    token.value = number->second;
  }
  tokens->push_back(token);
}

// "half a" -> 0.5, "one and a half" -> 1.5, "twenty five" -> 25.
void JoinNumbers(std::vector<Token>* tokens) {
  std::vector<Token> out;
  for (size_t i = 0; i < tokens->size(); ++i) {
    Token token = (*tokens)[i];
    auto lower = [&](size_t k) { return k < tokens->size() ? (*tokens)[k].lower : std::string(); };
    if (token.lower == "half" && (lower(i + 1) == "a" || lower(i + 1) == "an")) {
      token.is_number = true;
      token.value = 0.5;
      token.end = (*tokens)[i + 1].end;
      ++i;
    } else if ((token.lower == "a" || token.lower == "an") && lower(i + 1) == "half") {
      token.is_number = true;
      token.value = 0.5;
      token.end = (*tokens)[i + 1].end;
      ++i;
    } else if (token.is_number && lower(i + 1) == "and" && lower(i + 2) == "a" &&
               lower(i + 3) == "half") {
      token.value += 0.5;
      token.end = (*tokens)[i + 3].end;
      i += 3;
    } else if (token.is_number && token.value >= 20 && token.value < 100 &&
               static_cast<int>(token.value) % 10 == 0 && i + 1 < tokens->size() &&
               (*tokens)[i + 1].is_number && (*tokens)[i + 1].value < 10 &&
               !std::isdigit(static_cast<unsigned char>((*tokens)[i + 1].lower[0]))) {
      token.value += (*tokens)[i + 1].value;
      token.end = (*tokens)[i + 1].end;
      ++i;
    }
    out.push_back(token);
  }
  *tokens = std::move(out);
}

// "Room C's also known as the print room", "the printer's in the lab",
// "the lab's got a fridge": a name's "'s" is "is" (or "has" before "got")
// when what follows cannot be the thing possessed. "John's office" stays.
void ExpandIsAfterNames(std::vector<Token>* tokens) {
  static const std::set<std::string> kAfterIs = {
      "also",    "known",    "called",    "named",     "in",
      "on",      "at",       "to",        "the",       "a",
      "an",      "about",    "around",    "roughly",   "approximately",
      "exactly", "located",  "situated",  "next",      "opposite",
      "just",    "directly", "across",    "behind",    "beside",
      "near",    "close",    "sometimes", "otherwise", "another",
      "inside",  "referred", "over",      "under",     "quite",
      "very",    "really",   "pretty",    "where",     "right",
      "left",    "straight", "first",     "second",    "third",
      "fourth",  "fifth",    "last",      "only",      "what",
      "not",     "between",  "nearly",    "almost",    "more",
      "less",    "usually",  "always",    "now",       "down",
      "up",      "further",  "beyond",    "past",      "after",
      "before",  "by",       "used",      "measuring", "aka"};
  // "the second's room E", "the first door's room 204": always "is".
  static const std::set<std::string> kOrdinals = {
      "first's", "second's", "third's", "fourth's", "fifth's",
      "last's",  "next's",   "door's",  "one's"};
  std::vector<Token> out;
  for (size_t i = 0; i < tokens->size(); ++i) {
    const Token& token = (*tokens)[i];
    const size_t n = token.lower.size();
    const Token* next = i + 1 < tokens->size() ? &(*tokens)[i + 1] : nullptr;
    const bool is_s = n > 2 && token.lower.compare(n - 2, 2, "'s") == 0 &&
                      next != nullptr && !next->is_punctuation;
    const bool got = is_s && next->lower == "got";
    if (!is_s || !(got || next->is_number || kAfterIs.count(next->lower) > 0 ||
                   kOrdinals.count(token.lower) > 0)) {
      out.push_back(token);
      continue;
    }
    Token stem = token, verb = token;
    stem.text.resize(stem.text.size() - 2);
    stem.lower.resize(n - 2);
    stem.end = token.end - 2;
    verb.text = verb.lower = got ? "has" : "is";
    verb.begin = token.end - 2;
    out.push_back(stem);
    out.push_back(verb);
    if (got) ++i;
  }
  *tokens = std::move(out);
}

// Words typed in a chat: "ur left" is "your left", "ur in the corridor"
// and "u r" are "you are", "rm 204" is "room 204".
// Misspelt frame words seen in chat: "startin from u", "the rigt side",
// "in that ordr", "roughy 5 by 4".
const std::map<std::string, std::string>& Typos() {
  static const auto* typos = new std::map<std::string, std::string>{
      {"startin", "starting"}, {"countin", "counting"}, {"goin", "going"},
      {"lookin", "looking"},   {"comin", "coming"},     {"walkin", "walking"},
      {"rigt", "right"},       {"rihgt", "right"},      {"rigth", "right"},
      {"rght", "right"},       {"lft", "left"},         {"letf", "left"},
      {"ordr", "order"},       {"oder", "order"},       {"roughy", "roughly"},
      {"rougly", "roughly"},   {"aprox", "approximately"}, {"approx", "approximately"},
      {"abt", "about"},        {"apprx", "approximately"}, {"frm", "from"},
      {"frist", "first"},      {"secnd", "second"},     {"thrid", "third"},
      {"evryone", "everyone"}, {"evreyone", "everyone"}, {"calld", "called"},
      {"knwon", "known"},      {"als", "also"},         {"nxt", "next"},
      {"thn", "then"},         {"wiht", "with"}};
  return *typos;
}

void NormalizeChat(std::vector<Token>* tokens) {
  std::vector<Token> out;
  for (size_t i = 0; i < tokens->size(); ++i) {
    Token token = (*tokens)[i];
    const std::string next = i + 1 < tokens->size() ? (*tokens)[i + 1].lower : "";
    auto replace = [&](const std::string& word) {
      token.lower = word;
      token.text = word;
    };
    if (token.lower == "ur") {
      static const std::set<std::string> kState = {"in", "at", "on", "standing", "now",
                                                   "facing", "currently", "here", "inside",
                                                   "located", "parked"};
      if (kState.count(next)) {
        replace("you");
        out.push_back(token);
        replace("are");
      } else {
        replace("your");
      }
    } else if (token.text == "u" && !(!out.empty() && (out.back().lower == "room" ||
                                                        out.back().lower == "lab" ||
                                                        out.back().lower == "office" ||
                                                        out.back().lower == "wing"))) {
      // "u r in the corridor"; "room U" keeps its letter.
      replace("you");
    } else if (token.lower == "r" && !out.empty() && out.back().lower == "you") {
      replace("are");
    } else if (const auto typo = Typos().find(token.lower); typo != Typos().end()) {
      // Frame words typed in a hurry; names are left as they are.
      replace(typo->second);
    } else if (token.lower == "over" && out.size() >= 2 &&
               (out[out.size() - 2].lower == "next" || out[out.size() - 2].lower == "the") &&
               (out.back().lower == "one" || out.back().lower == "door")) {
      // "the next one over is ...": the next one.
      continue;
    } else if (token.lower == "rm" && i + 1 < tokens->size() &&
               ((*tokens)[i + 1].is_number || (*tokens)[i + 1].lower.size() == 1 ||
                std::isdigit(static_cast<unsigned char>((*tokens)[i + 1].lower.back())))) {
      replace("room");
    }
    out.push_back(token);
  }
  *tokens = std::move(out);
}

// Hedges say how sure the speaker is, not where a room is: "On the right I
// think the first door is room 204", "room E, I believe", "if I remember
// well". They are dropped, with a comma left dangling before them.
void DropHedges(std::vector<Token>* tokens) {
  static const auto* kHedges = new std::vector<std::vector<std::string>>{
      {"if", "i", "remember", "well"}, {"if", "i", "remember", "correctly"},
      {"if", "i", "remember", "right"}, {"if", "i", "recall", "correctly"},
      {"if", "i", "remember"}, {"if", "i", "recall"}, {"if", "i", "am", "not", "mistaken"},
      {"as", "far", "as", "i", "know"}, {"as", "far", "as", "i", "remember"},
      {"i", "am", "fairly", "sure", "that"}, {"i", "am", "pretty", "sure", "that"},
      {"i", "am", "quite", "sure", "that"}, {"i", "am", "fairly", "sure"},
      {"i", "am", "pretty", "sure"}, {"i", "am", "quite", "sure"}, {"i", "am", "sure", "that"},
      {"i", "am", "sure"}, {"i", "am", "not", "sure", "but"}, {"i", "think", "that"},
      {"i", "think"}, {"i", "believe", "that"}, {"i", "believe"}, {"i", "guess"},
      {"i", "suppose"}, {"i", "reckon"}, {"i", "would", "say"}, {"i", "only", "remember"},
      {"i", "remember"}, {"maybe"}, {"probably"}, {"perhaps"}, {"possibly"}, {"lol"},
      {"by", "the", "way"}};
  std::vector<Token> out;
  for (size_t i = 0; i < tokens->size();) {
    size_t matched = 0;
    for (const std::vector<std::string>& hedge : *kHedges) {
      if (i + hedge.size() > tokens->size()) continue;
      bool all = true;
      for (size_t k = 0; k < hedge.size() && all; ++k) all = (*tokens)[i + k].lower == hedge[k];
      if (all) {
        matched = hedge.size();
        break;
      }
    }
    if (matched == 0) {
      out.push_back((*tokens)[i++]);
      continue;
    }
    // "I only remember room C": the "only" stays.
    const bool only = matched > 1 && (*tokens)[i + 1].lower == "only";
    i += matched;
    if (only) {
      Token token = (*tokens)[i - 2];
      out.push_back(token);
    }
    // A comma that set the hedge off goes with it.
    if (i < tokens->size() && (*tokens)[i].text == ",") {
      ++i;
    } else if (!out.empty() && out.back().text == "," &&
               (i >= tokens->size() || (*tokens)[i].is_punctuation)) {
      out.pop_back();
    }
  }
  *tokens = std::move(out);
}

void DropOpeners(std::vector<Token>* tokens) {
  size_t skip = 0;
  // "you" opens "you are..."; it is only noise in "thank you".
  while (skip < tokens->size()) {
    const Token& token = (*tokens)[skip];
    if (token.is_punctuation) {
      ++skip;
      continue;
    }
    if (!Openers().count(token.lower)) break;
    if (token.lower == "you" && !(skip > 0 && (*tokens)[skip - 1].lower == "thank")) break;
    // "Robot is in the corridor": the subject, not a greeting.
    if (token.lower == "robot" && skip + 1 < tokens->size() &&
        ((*tokens)[skip + 1].lower == "is" || (*tokens)[skip + 1].lower == "has")) {
      break;
    }
    if (token.lower == "there" && skip + 1 < tokens->size()) {
      static const std::set<std::string> kVerbs = {"is", "are", "should", "will", "must",
                                                   "may", "might", "could", "was", "were"};
      if (kVerbs.count((*tokens)[skip + 1].lower)) break;
    }
    // "now" and "then" open a sentence as fillers only before a comma.
    if ((token.lower == "now" || token.lower == "then") &&
        !(skip + 1 < tokens->size() && (*tokens)[skip + 1].is_punctuation)) {
      break;
    }
    if (token.lower == "good" && !(skip + 1 < tokens->size() &&
                                   ((*tokens)[skip + 1].lower == "morning" ||
                                    (*tokens)[skip + 1].lower == "afternoon" ||
                                    (*tokens)[skip + 1].lower == "evening"))) {
      break;
    }
    ++skip;
  }
  tokens->erase(tokens->begin(), tokens->begin() + skip);
  // "please" anywhere is politeness.
  std::vector<Token> kept;
  for (Token& token : *tokens) {
    if (token.lower != "please") kept.push_back(std::move(token));
  }
  *tokens = std::move(kept);
}

bool IsAbbreviation(absl::string_view text, size_t dot) {
  size_t start = dot;
  while (start > 0 && std::isalpha(static_cast<unsigned char>(text[start - 1]))) --start;
  const std::string word = absl::AsciiStrToLower(text.substr(start, dot - start));
  static const std::set<std::string> kWords = {"dr", "mr", "mrs", "ms", "prof", "st", "no", "nr", "approx", "ca", "incl", "e.g", "i.e"};
  return kWords.count(word) > 0 && dot + 1 < text.size() && text[dot + 1] == ' ';
}

// The next word after `from` (lower case), skipping spaces.
std::string NextWord(absl::string_view text, size_t from) {
  while (from < text.size() && (text[from] == ' ' || text[from] == '\t')) ++from;
  size_t end = from;
  while (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) ++end;
  return absl::AsciiStrToLower(text.substr(from, end - from));
}

// A list marker ("1." or "2)") or a bullet ("-", "*") starts the line
// after `from`.
bool ListItemFollows(absl::string_view text, size_t from) {
  while (from < text.size() && (text[from] == ' ' || text[from] == '\t' || text[from] == '\r')) {
    ++from;
  }
  if (from >= text.size()) return false;
  // "- Right: room B" opens a list of its own.
  const size_t line_end = text.find('\n', from);
  if (text.substr(from, line_end == absl::string_view::npos ? absl::string_view::npos
                                                            : line_end - from)
          .find(':') != absl::string_view::npos) {
    return false;
  }
  if (text[from] == '-' || text[from] == '*') return true;
  if (absl::StartsWith(text.substr(from), "\xE2\x80\xA2")) return true;  // a bullet
  size_t digits = from;
  while (digits < text.size() && std::isdigit(static_cast<unsigned char>(text[digits]))) ++digits;
  if (digits == from || digits - from > 2 || digits >= text.size()) return false;
  // "1. ...", "2) ...", and "1 - server closet" under a "LEFT" line.
  return text[digits] == '.' || text[digits] == ')' ||
         (text.substr(digits, 3) == " - " && digits + 3 < text.size() &&
          std::isalpha(static_cast<unsigned char>(text[digits + 3])));
}

// After a ';' in "Left: the kitchen; the lab; lab 3": a bare name (no
// colon, verb or unit before the next ';' or '.') is one more item.
bool ListItemAfterSemicolon(absl::string_view text, size_t from) {
  static const std::set<std::string> kNotAName = {
      "is", "are", "aka", "has", "have", "known", "called", "on", "in", "at", "to", "there",
      "x", "by", "left", "right", "behind", "ahead", "straight", "opposite", "your", "you",
      "front", "of", "we", "with", "measures", "contains", "m", "meters", "metres", "meter",
      "metre", "square", "sqm", "m2"};
  size_t end = from;
  while (end < text.size() && text[end] != ';' && text[end] != '.' && text[end] != '\n') {
    if (text[end] == ':') return false;
    ++end;
  }
  int words = 0;
  for (size_t at = from; at < end;) {
    const std::string word = NextWord(text, at);
    if (word.empty()) {
      ++at;
      continue;
    }
    if (kNotAName.count(word)) return false;
    ++words;
    at = text.find_first_not_of(" \t", at);
    at += word.size();
  }
  return words > 0 && words <= 5;
}

Token Punctuation(char c, size_t at) {
  Token token;
  token.text = token.lower = std::string(1, c);
  token.begin = static_cast<int>(at);
  token.end = static_cast<int>(at + 1);
  token.is_punctuation = true;
  return token;
}

}  // namespace

std::vector<Sentence> Tokenize(absl::string_view text) {
  std::vector<Sentence> sentences;
  Sentence current;
  current.begin = 0;
  // Numbered lists: the number the next item marker ("1.", "2)") must have.
  int next_marker = 1;
  auto has_colon = [&] {
    for (const Token& token : current.tokens) {
      if (token.text == ":") return true;
    }
    return false;
  };
  auto finish = [&](int end, bool question) {
    current.end = end;
    current.question = question;
    NormalizeChat(&current.tokens);
    DropHedges(&current.tokens);
    ExpandIsAfterNames(&current.tokens);
    JoinNumbers(&current.tokens);
    DropOpeners(&current.tokens);
    if (!current.tokens.empty()) sentences.push_back(std::move(current));
    current = Sentence();
    current.begin = end;
  };
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    // "#1 room 204, #2 office 14": a number mark, not a word.
    if (c == '#' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1]))) {
      ++i;
      while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
      continue;
    }
    // "a.k.a." is one word, not three sentences.
    if ((c == 'a' || c == 'A') && (i == 0 || !IsWordByte(static_cast<unsigned char>(text[i - 1]))) &&
        absl::AsciiStrToLower(text.substr(i, 5)) == "a.k.a") {
      AddWord("aka", static_cast<int>(i), static_cast<int>(i + 5), &current.tokens);
      i += 5;
      if (i < text.size() && text[i] == '.') ++i;
      continue;
    }
    // Dashes between spaces: "Left - room A", "laptop -> table" are labels
    // (a colon); "the kitchen — the big one — is" an aside (a comma).
    {
      // A bullet ("- the kitchen") starts a line and has no word before it.
      const bool space_before = i > 0 && text[i - 1] == ' ' && !current.tokens.empty() &&
                                !current.tokens.back().is_punctuation;
      size_t dash = 0;
      if (text.substr(i, 2) == "->") dash = 2;
      else if (c == '-') dash = 1;
      else if (text.substr(i, 3) == "\xE2\x80\x93" || text.substr(i, 3) == "\xE2\x80\x94") dash = 3;
      // "1 - server closet" on a line of its own: an item marker, dropped.
      if (dash == 1 && space_before && current.tokens.back().is_number &&
          (current.tokens.back().begin == 0 ||
           text[current.tokens.back().begin - 1] == '\n') &&
          i + 1 < text.size() && text[i + 1] == ' ') {
        current.tokens.pop_back();
        i += dash;
        continue;
      }
      if (dash > 0 && space_before && (i + dash >= text.size() || text[i + dash] == ' ')) {
        current.tokens.push_back(Punctuation(dash == 3 ? ',' : ':', i));
        if (dash != 3) next_marker = 1;
        i += dash;
        continue;
      }
    }
    if (IsWordByte(c) || (c == '.' && i > 0 && i + 1 < text.size() &&
                          std::isdigit(static_cast<unsigned char>(text[i - 1])) &&
                          std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      size_t end = i;
      while (end < text.size()) {
        const unsigned char d = static_cast<unsigned char>(text[end]);
        const bool decimal = d == '.' && end > i && end + 1 < text.size() &&
                             std::isdigit(static_cast<unsigned char>(text[end - 1])) &&
                             std::isdigit(static_cast<unsigned char>(text[end + 1]));
        if (!IsWordByte(d) && !decimal) break;
        ++end;
      }
      std::string word(text.substr(i, end - i));
      // Quotes and hyphens at a word's edges are not part of it.
      size_t lead = 0;
      while (lead < word.size() && (word[lead] == '\'' || word[lead] == '-')) ++lead;
      size_t trail = word.size();
      while (trail > lead && (word[trail - 1] == '\'' || word[trail - 1] == '-')) --trail;
      // A possessive plural keeps its apostrophe ("the nurses' station");
      // a quote closing a quoted word does not.
      if (lead == 0 && trail + 1 == word.size() && word[trail] == '\'' && trail >= 2 &&
          (word[trail - 1] == 's' || word[trail - 1] == 'S') && end + 1 < text.size() &&
          text[end] == ' ' && std::isalpha(static_cast<unsigned char>(text[end + 1]))) {
        ++trail;
      }
      if (trail > lead) {
        AddWord(word.substr(lead, trail - lead), static_cast<int>(i + lead),
                static_cast<int>(i + trail), &current.tokens);
      }
      i = end;
      continue;
    }
    // "1. the kitchen 2. the lab" or "1) ... 2) ...": an item marker is a
    // comma between items, not the end of a sentence. The first item needs
    // the start of the message, of a line or a colon before it.
    // A number alone at the start of a line ("2) Left side ...") marks an
    // item whatever came before it.
    const bool line_start = !current.tokens.empty() && current.tokens.back().is_number &&
                            (current.tokens.back().begin == 0 ||
                             text[current.tokens.back().begin - 1] == '\n');
    if (line_start && c == ')' && current.tokens.back().end == static_cast<int>(i) &&
        current.tokens.back().value >= 1 && current.tokens.back().value <= 1000) {
      next_marker = static_cast<int>(current.tokens.back().value);
    }
    if ((c == '.' || c == ')') && !current.tokens.empty() && current.tokens.back().is_number &&
        current.tokens.back().value == next_marker &&
        current.tokens.back().end == static_cast<int>(i) &&
        (i + 1 >= text.size() || text[i + 1] == ' ' || text[i + 1] == '\n')) {
      const int number_begin = current.tokens.back().begin;  // the token goes below
      // Before the marker: the start, a colon, or a line break after one.
      const size_t n = current.tokens.size();
      const bool first_item =
          n == 1 || current.tokens[n - 2].text == ":" ||
          (n >= 3 && current.tokens[n - 2].text == "," && current.tokens[n - 3].text == ":");
      if (next_marker > 1 || first_item) {
        current.tokens.pop_back();
        if (!current.tokens.empty() && !current.tokens.back().is_punctuation) {
          current.tokens.push_back(Punctuation(',', number_begin));
        }
        ++next_marker;
        ++i;
        continue;
      }
    }
    if (c == ',' || c == ':') {
      current.tokens.push_back(Punctuation(static_cast<char>(c), i));
      // A colon may open a new numbered list.
      if (c == ':') next_marker = 1;
    } else if (c == '=') {
      // "Room A = John's office".
      AddWord("aka", static_cast<int>(i), static_cast<int>(i + 1), &current.tokens);
    } else if (c == '(' || c == ')') {
      // "room A (John's office)": read by the list rules.
      current.tokens.push_back(Punctuation(static_cast<char>(c), i));
    } else if (c == ';' && has_colon() && ListItemAfterSemicolon(text, i + 1)) {
      // "Left: the kitchen; the lab; the gym".
      current.tokens.push_back(Punctuation(',', i));
    } else if (c == '\n' && ListItemFollows(text, i + 1)) {
      // One item per line.
      current.tokens.push_back(Punctuation(',', i));
    } else if (c == '.' && IsAbbreviation(text, i)) {
      // "Dr. Smith": the dot is part of the title, and of its name.
      static const std::set<std::string> kTitles = {"dr", "mr", "mrs", "ms", "prof", "st"};
      if (!current.tokens.empty() && current.tokens.back().end == static_cast<int>(i) &&
          kTitles.count(current.tokens.back().lower)) {
        current.tokens.back().text += '.';
        current.tokens.back().end += 1;
      }
    } else if (c == '.' || c == '!' || c == '?' || c == ';' || c == '\n' || c == '|') {
      finish(static_cast<int>(i + 1), c == '?');
    }
    ++i;
  }
  finish(static_cast<int>(text.size()), false);
  return sentences;
}

}  // namespace hyselam::language
