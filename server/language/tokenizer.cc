#include "server/language/tokenizer.h"

#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "server/language/lexicon.h"

namespace hyselam::language {
namespace {

// Digits worth more than a billion are a code ("46744073709551616"), not a
// count, an ordinal or a size, and would not fit the ints those become.
bool PlausibleNumber(double value) { return std::isfinite(value) && std::abs(value) < 1e9; }

// One code point of the message and where it is.
struct CodePoint {
  uint32_t value = 0;
  int begin = 0;
  int end = 0;
};

std::vector<CodePoint> Decode(absl::string_view text) {
  std::vector<CodePoint> out;
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    int length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 1;
    if (i + length > text.size()) length = 1;
    uint32_t value = length == 1 ? c : c & (0xFF >> (length + 1));
    for (int k = 1; k < length; ++k) {
      value = (value << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
    }
    out.push_back({value, static_cast<int>(i), static_cast<int>(i + length)});
    i += length;
  }
  return out;
}

bool IsAsciiAlnum(uint32_t c) { return c < 0x80 && std::isalnum(static_cast<int>(c)); }
bool IsDigit(uint32_t c) { return c >= '0' && c <= '9'; }

// Letters of other scripts (accents, Greek, Cyrillic, CJK) are word
// characters; symbols, emoji and marks are not.
bool IsForeignLetter(uint32_t c) {
  return (c >= 0xC0 && c <= 0x24F && c != 0xD7 && c != 0xF7) || (c >= 0x370 && c <= 0x52F) ||
         (c >= 0x3040 && c <= 0x9FFF) || (c >= 0xAC00 && c <= 0xD7AF);
}

bool IsWordChar(uint32_t c) { return IsAsciiAlnum(c) || IsForeignLetter(c); }

bool IsApostrophe(uint32_t c) { return c == '\'' || c == 0x2019 || c == 0x2018 || c == 0x60; }

bool IsSpace(uint32_t c) {
  return c == ' ' || c == '\t' || c == '\r' || c == 0xA0 || (c >= 0x2000 && c <= 0x200B) ||
         c == 0x3000 || c == 0x202F || c == 0x205F;
}

// Arrows and pointing hands: which way they point, 0 for none.
char ArrowSide(uint32_t c) {
  switch (c) {
    case 0x2190: case 0x2B05: case 0x1F448: case 0x21E6: case 0x27F5: case 0x21D0:
    case 0x2B30: case 0x21A9:
      return 'l';
    case 0x2192: case 0x27A1: case 0x1F449: case 0x21E8: case 0x2794: case 0x279C:
    case 0x27F6: case 0x21D2: case 0x27A4: case 0x21AA:
      return 'r';
    default:
      return 0;
  }
}

bool IsBulletSymbol(uint32_t c) {
  return c == 0x2022 || c == 0xB7 || c == 0x25AA || c == 0x25CF || c == 0x2023 ||
         c == 0x2043 || c == 0x25E6 || c == 0x25A0 || c == 0x25B8 || c == 0x25BA ||
         c == 0x2219 || c == 0x25CB;
}

bool IsDashSymbol(uint32_t c) { return c >= 0x2012 && c <= 0x2015; }

bool IsQuoteSymbol(uint32_t c) {
  return c == '"' || c == 0x201C || c == 0x201D || c == 0x201E || c == 0xAB || c == 0xBB ||
         c == 0x2039 || c == 0x203A;
}

// Abbreviations whose dot is not a sentence end.
const std::set<std::string>& Abbreviations() {
  static const auto* words = new std::set<std::string>{
      "dr", "mr", "mrs", "ms", "prof", "st", "mt", "no", "nr", "approx", "ca", "sq", "ft",
      "vs", "etc", "e.g", "i.e", "a.k.a", "aka", "appr", "dept", "est", "jr", "sr", "rm",
      "bldg", "num", "fig", "cf", "min", "max", "incl", "n.b", "p.s", "r.h.s", "l.h.s", "lt",
      "capt", "sgt", "gen", "col", "rev", "fr", "sen", "gov", "hon", "ing", "mx", "ext",
      "engr", "eng", "maj", "br", "sra", "arch", "insp", "supt", "pr"};
  return *words;
}

const absl::flat_hash_map<std::string, std::vector<std::string>>& Contractions() {
  static const auto* table = new absl::flat_hash_map<std::string, std::vector<std::string>>{
      {"you're", {"you", "are"}},   {"we're", {"we", "are"}},     {"they're", {"they", "are"}},
      {"i'm", {"i", "am"}},         {"it's", {"it", "is"}},       {"that's", {"that", "is"}},
      {"there's", {"there", "is"}}, {"here's", {"here", "is"}},   {"what's", {"what", "is"}},
      {"where's", {"where", "is"}}, {"who's", {"who", "is"}},     {"how's", {"how", "is"}},
      {"which's", {"which", "is"}}, {"isn't", {"is", "not"}},     {"aren't", {"are", "not"}},
      {"don't", {"do", "not"}},     {"doesn't", {"does", "not"}}, {"didn't", {"did", "not"}},
      {"can't", {"can", "not"}},    {"cannot", {"can", "not"}},   {"won't", {"will", "not"}},
      {"wasn't", {"was", "not"}},   {"weren't", {"were", "not"}}, {"haven't", {"have", "not"}},
      {"hasn't", {"has", "not"}},   {"shouldn't", {"should", "not"}},
      {"wouldn't", {"would", "not"}}, {"couldn't", {"could", "not"}},
      {"you've", {"you", "have"}},  {"we've", {"we", "have"}},    {"i've", {"i", "have"}},
      {"they've", {"they", "have"}}, {"you'll", {"you", "will"}}, {"we'll", {"we", "will"}},
      {"i'll", {"i", "will"}},      {"they'll", {"they", "will"}}, {"it'll", {"it", "will"}},
      {"that'll", {"that", "will"}}, {"there'll", {"there", "will"}},
      {"there're", {"there", "are"}}, {"you'd", {"you", "would"}}, {"i'd", {"i", "would"}},
      {"we'd", {"we", "would"}},    {"it'd", {"it", "would"}},    {"let's", {"let's"}},
      {"y'all", {"you"}},           {"ya'll", {"you"}},           {"ain't", {"is", "not"}},
  };
  return *table;
}

const absl::flat_hash_map<std::string, double>& NumberWords() {
  static const auto* table = new absl::flat_hash_map<std::string, double>{
      {"zero", 0},      {"one", 1},        {"two", 2},        {"three", 3},
      {"four", 4},      {"five", 5},       {"six", 6},        {"seven", 7},
      {"eight", 8},     {"nine", 9},       {"ten", 10},       {"eleven", 11},
      {"twelve", 12},   {"thirteen", 13},  {"fourteen", 14},  {"fifteen", 15},
      {"sixteen", 16},  {"seventeen", 17}, {"eighteen", 18},  {"nineteen", 19},
      {"twenty", 20},   {"thirty", 30},    {"forty", 40},     {"fifty", 50},
      {"sixty", 60},    {"seventy", 70},   {"eighty", 80},    {"ninety", 90},
      {"hundred", 100},
  };
  return *table;
}

std::string Lower(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    // U+2018 and U+2019 (E2 80 98/99) and "`" as straight apostrophes.
    if (text[i] == '\xE2' && i + 2 < text.size() && text[i + 1] == '\x80' &&
        (text[i + 2] == '\x98' || text[i + 2] == '\x99')) {
      out += '\'';
      i += 2;
    } else if (text[i] == '`') {
      out += '\'';
    } else {
      out += text[i];
    }
  }
  // Upper-case letters of other scripts stay as written: lookups of names
  // compare them as bytes, which is enough for the closed-class words.
  return absl::AsciiStrToLower(out);
}

class Tokenizer {
 public:
  explicit Tokenizer(absl::string_view text) : text_(text), points_(Decode(text)) {
    tokens_.reserve(text.size() + 8);  // ",,,," is a token a byte; untouched room costs nothing
  }

  std::vector<Token> Run() {
    Scan();
    JoinNumbers();
    Rewrite();
    return std::move(tokens_);
  }

 private:
  void Push(Token token) {
    token.line_start = at_line_start_;
    at_line_start_ = false;
    tokens_.push_back(std::move(token));
  }

  void PushPunct(Punct punct, int begin, int end, char side_hint = 0) {
    Token token;
    token.punct = punct;
    token.text = std::string(text_.substr(begin, end - begin));
    token.lower = token.text;
    token.begin = begin;
    token.end = end;
    token.side_hint = side_hint;
    if (punct == Punct::kNewline) {
      // One newline token per run of line ends.
      if (!tokens_.empty() && tokens_.back().punct == Punct::kNewline) {
        tokens_.back().end = end;
        at_line_start_ = true;
        return;
      }
      Push(std::move(token));
      at_line_start_ = true;
      return;
    }
    Push(std::move(token));
  }

  void PushWord(int begin, int end) {
    // "five-ish", "20ish": a number, then the hedge.
    const std::string whole = Lower(text_.substr(begin, end - begin));
    for (absl::string_view suffix : {"-ish", "ish"}) {
      if (whole.size() <= suffix.size() || !absl::EndsWith(whole, suffix)) continue;
      const std::string stem = whole.substr(0, whole.size() - suffix.size());
      double ignored = 0;
      if (NumberWords().contains(stem) || absl::SimpleAtod(stem, &ignored)) {
        const int cut = end - static_cast<int>(suffix.size());
        PushWord(begin, cut);
        Token hedge;
        hedge.text = "ish";
        hedge.lower = "ish";
        hedge.begin = cut;
        hedge.end = end;
        Push(std::move(hedge));
        return;
      }
    }
    Token token;
    token.text = std::string(text_.substr(begin, end - begin));
    token.lower = Lower(token.text);
    token.begin = begin;
    token.end = end;
    token.capitalized = std::isupper(static_cast<unsigned char>(token.text[0])) != 0;
    token.keycap = keycap_;
    double value = 0;
    std::string numeric = token.lower;
    std::replace(numeric.begin(), numeric.end(), ',', '.');
    if (std::isdigit(static_cast<unsigned char>(numeric[0])) && absl::SimpleAtod(numeric, &value) &&
        PlausibleNumber(value)) {
      token.is_number = true;
      token.digits = true;
      token.value = value;
    } else if (auto it = NumberWords().find(token.lower); it != NumberWords().end()) {
      token.is_number = true;
      token.value = it->second;
    } else if (auto dash = token.lower.find('-'); dash != std::string::npos) {
      // "twenty-five"
      auto tens = NumberWords().find(token.lower.substr(0, dash));
      auto ones = NumberWords().find(token.lower.substr(dash + 1));
      if (tens != NumberWords().end() && ones != NumberWords().end() && tens->second >= 20 &&
          ones->second < 10) {
        token.is_number = true;
        token.value = tens->second + ones->second;
      }
    }
    token.line_start = at_line_start_;
    at_line_start_ = false;
    SplitGlued(std::move(token));
  }

  uint32_t At(size_t i) const { return i < points_.size() ? points_[i].value : 0; }

  void Scan() {
    size_t i = 0;
    while (i < points_.size()) {
      const uint32_t c = points_[i].value;
      const int begin = points_[i].begin;
      if (c == '\n') {
        PushPunct(Punct::kNewline, begin, points_[i].end);
        ++i;
        continue;
      }
      if (IsSpace(c)) {
        ++i;
        continue;
      }
      if (IsWordChar(c)) {
        i = ScanWord(i);
        continue;
      }
      const int end = points_[i].end;
      if (char side = ArrowSide(c)) {
        PushPunct(Punct::kArrow, begin, end, side);
        ++i;
        continue;
      }
      if ((c == '-' || c == '=') && At(i + 1) == '>') {
        // -> => --> ==>
        PushPunct(Punct::kArrow, begin, points_[i + 1].end, c == '-' ? 'r' : 0);
        i += 2;
        continue;
      }
      if (c == '-' && At(i + 1) == '-' && At(i + 2) == '>') {
        PushPunct(Punct::kArrow, begin, points_[i + 2].end, 'r');
        i += 3;
        continue;
      }
      if (c == '<' && (At(i + 1) == '-' || At(i + 1) == '=')) {
        size_t k = i + 1;
        while (At(k) == '-' || At(k) == '=') ++k;
        PushPunct(Punct::kArrow, begin, points_[k - 1].end, 'l');
        i = k;
        continue;
      }
      // "[ ]" and "[x]": a checklist's boxes are bullets.
      if (c == '[' && (At(i + 1) == ' ' || At(i + 1) == 'x' || At(i + 1) == 'X' ||
                       At(i + 1) == 0x2713 || At(i + 1) == 0x2714) &&
          At(i + 2) == ']') {
        PushPunct(Punct::kBullet, begin, points_[i + 2].end);
        i += 3;
        continue;
      }
      if (IsBulletSymbol(c) || ((c == '-' || c == '*' || c == '+') && at_line_start_ &&
                                IsSpace(At(i + 1)))) {
        PushPunct(Punct::kBullet, begin, end);
        ++i;
        continue;
      }
      if (c == '-' || IsDashSymbol(c)) {
        size_t k = i;
        while (At(k) == '-' || IsDashSymbol(At(k))) ++k;
        PushPunct(Punct::kDash, begin, points_[k - 1].end);
        i = k;
        continue;
      }
      if (IsApostrophe(c) || IsQuoteSymbol(c)) {
        PushPunct(Punct::kQuote, begin, end);
        ++i;
        continue;
      }
      switch (c) {
        case ',': PushPunct(Punct::kComma, begin, end); break;
        case ':': PushPunct(Punct::kColon, begin, end); break;
        case ';': PushPunct(Punct::kSemicolon, begin, end); break;
        case '.': case '!': case 0x2026: {
          size_t k = i;
          while (At(k) == '.' || At(k) == '!' || At(k) == 0x2026) ++k;
          PushPunct(Punct::kPeriod, begin, points_[k - 1].end);
          i = k;
          continue;
        }
        case '?': {
          size_t k = i;
          while (At(k) == '?' || At(k) == '!') ++k;
          PushPunct(Punct::kQuestion, begin, points_[k - 1].end);
          i = k;
          continue;
        }
        case '(': case '[': case '{': PushPunct(Punct::kOpen, begin, end); break;
        case ')': case ']': case '}': PushPunct(Punct::kClose, begin, end); break;
        case '=': PushPunct(Punct::kEquals, begin, end); break;
        case '/': case '\\': PushPunct(Punct::kSlash, begin, end); break;
        case '|': PushPunct(Punct::kPipe, begin, end); break;
        case '#': PushPunct(Punct::kHash, begin, end); break;
        case '~': case '&': case '+': case '@': case 0xD7: {
          // Words of their own: "~5 m", "R & D", "5 × 4", "pen @ desk".
          Token token;
          token.text = c == 0xD7 ? "x" : c == '@' ? "at" : std::string(1, static_cast<char>(c));
          token.lower = token.text;
          token.begin = begin;
          token.end = end;
          Push(std::move(token));
          break;
        }
        case 0x2248: case 0x223C: case 0x2243: {
          // "≈ 5 m": about.
          Token token;
          token.text = token.lower = "about";
          token.begin = begin;
          token.end = end;
          token.rewritten = true;
          Push(std::move(token));
          break;
        }
        case '*':
          if (!tokens_.empty() && tokens_.back().is_number) {
            Token token;
            token.text = token.lower = "x";
            token.begin = begin;
            token.end = end;
            Push(std::move(token));
          }
          break;
        default:
          if (c < 0x80 && std::ispunct(static_cast<int>(c))) {
            PushPunct(Punct::kOther, begin, end);
          }
          // Emoji, marks and other symbols carry nothing.
          break;
      }
      ++i;
    }
  }

  // A word: letters and digits, with inner apostrophes, hyphens, dots of
  // codes and abbreviations, and "&" between letters ("R&D").
  size_t ScanWord(size_t i) {
    const size_t start = i;
    while (i < points_.size()) {
      const uint32_t c = points_[i].value;
      if (IsWordChar(c)) {
        ++i;
        continue;
      }
      const uint32_t next = At(i + 1);
      const uint32_t prev = i > start ? At(i - 1) : 0;
      if (IsApostrophe(c) && IsWordChar(next) && c != 0x60) {
        ++i;
        continue;
      }
      // "nurses'": a plural's apostrophe stays with the word.
      if (IsApostrophe(c) && prev == 's' && !IsWordChar(next) && i - start >= 3) {
        ++i;
        break;
      }
      if ((c == '-' || c == 0x2011) && IsWordChar(next) && IsWordChar(prev)) {
        ++i;
        continue;
      }
      if ((c == '.' || c == ',') && IsDigit(prev) && IsDigit(next)) {
        ++i;
        continue;
      }
      // "a.k.a.", "e.g.", "B.12": a dot between single letters or a letter
      // and a digit.
      if (c == '.' && IsWordChar(next) && IsWordChar(prev) && !IsSpace(next)) {
        size_t word_start = i;
        while (word_start > start && IsWordChar(At(word_start - 1))) --word_start;
        size_t word_end = i + 1;
        while (IsWordChar(At(word_end))) ++word_end;
        if (i - word_start <= 1 || word_end - i - 1 <= 1 || IsDigit(next)) {
          ++i;
          continue;
        }
      }
      if (c == '&' && IsAsciiAlnum(prev) && IsAsciiAlnum(next) &&
          std::isupper(static_cast<int>(prev)) && std::isupper(static_cast<int>(next))) {
        ++i;
        continue;
      }
      if (c == 0xB2 || c == 0xB3) {  // m² m³
        ++i;
        continue;
      }
      break;
    }
    int begin = points_[start].begin;
    int end = points_[i - 1].end;
    // A clock time ("22:40") says nothing about places.
    if (At(i) == ':' && IsDigit(At(i + 1)) && IsDigit(points_[i - 1].value) &&
        i - start <= 2) {
      size_t k = i + 1;
      while (IsDigit(At(k))) ++k;
      if (k - i - 1 == 2) return k;
    }
    // "1️⃣": a digit as a keycap is a list marker.
    size_t after = i;
    while (At(after) == 0xFE0F) ++after;
    const bool keycap = At(after) == 0x20E3;
    std::string lower = Lower(text_.substr(begin, end - begin));
    // An abbreviation keeps its dot ("Dr.", "approx.", "No. 3").
    const bool dotted_letters = absl::StrContains(lower, '.') &&
                                std::none_of(lower.begin(), lower.end(), ::isdigit);
    if (At(i) == '.' && (Abbreviations().count(lower) || dotted_letters)) {
      const bool number_word = lower == "no" || lower == "nr" || lower == "num";
      size_t k = i + 1;
      while (IsSpace(At(k))) ++k;
      if (!number_word || IsDigit(At(k))) {
        end = points_[i].end;
        ++i;
      }
    }
    // Underscores split keys: "left_side" -> left side.
    keycap_ = keycap;
    std::string word(text_.substr(begin, end - begin));
    size_t piece = 0;
    for (size_t at = 0; at <= word.size(); ++at) {
      if (at == word.size() || word[at] == '_') {
        if (at > piece) PushWord(begin + static_cast<int>(piece), begin + static_cast<int>(at));
        piece = at + 1;
      }
    }
    if (i < points_.size() && points_[i].value == '_') ++i;
    return i;
  }

  // "5x4", "5x4m", "5mx4m", "4m", "20m2", "12ft": numbers and their units
  // as words of their own.
  void SplitGlued(Token token) {
    std::vector<Token>& out = tokens_;
    {
      if (token.lower.empty() || !std::isdigit(static_cast<unsigned char>(token.lower[0]))) {
        ExpandContraction(std::move(token));
        return;
      }
      std::vector<std::pair<size_t, size_t>> pieces;  // [begin, end) in lower
      const std::string& w = token.lower;
      size_t at = 0;
      bool ok = true;
      while (at < w.size() && ok) {
        size_t k = at;
        if (std::isdigit(static_cast<unsigned char>(w[k]))) {
          while (k < w.size() && (std::isdigit(static_cast<unsigned char>(w[k])) || w[k] == '.' ||
                                  w[k] == ',')) {
            ++k;
          }
        } else {
          while (k < w.size() && !std::isdigit(static_cast<unsigned char>(w[k]))) ++k;
          const std::string unit = w.substr(at, k - at);
          static const std::set<std::string> kUnits = {
              "x", "m", "m2", "m\xC2\xB2", "cm", "mm", "ft", "sqm", "mx", "meters", "metres",
              "meter", "metre", "sqft", "mtrs", "m2x"};
          // "m2" is a unit only after a number.
          if (!kUnits.count(unit) && !(unit == "m" && k < w.size())) ok = false;
        }
        pieces.emplace_back(at, k);
        at = k;
      }
      // Letters followed by digits again ("2m2" is 2 m2): fine. A code such
      // as "3d", "12b" or "1st" is not split.
      if (!ok || pieces.size() == 1) {
        out.push_back(std::move(token));
        return;
      }
      for (auto [b, e] : pieces) {
        std::string part = w.substr(b, e - b);
        std::vector<std::string> words;
        if (part == "mx") words = {"m", "x"};
        else if (part == "m2x") words = {"m2", "x"};
        else if (part == "m\xC2\xB2") words = {"m2"};
        else words = {part};
        for (const std::string& word : words) {
          Token piece;
          piece.text = word;
          piece.lower = word;
          piece.begin = token.begin + static_cast<int>(b);
          piece.end = token.begin + static_cast<int>(e);
          piece.line_start = token.line_start && b == 0;
          double value = 0;
          std::string numeric = word;
          std::replace(numeric.begin(), numeric.end(), ',', '.');
          if (std::isdigit(static_cast<unsigned char>(word[0])) &&
              absl::SimpleAtod(numeric, &value) && PlausibleNumber(value)) {
            piece.is_number = true;
            piece.digits = true;
            piece.value = value;
            piece.text = std::string(text_.substr(piece.begin, piece.end - piece.begin));
          }
          out.push_back(piece);
        }
      }
    }
  }

  void ExpandContraction(Token token) {
    std::vector<Token>& out = tokens_;
    {
      auto it = Contractions().find(token.lower);
      if (it != Contractions().end()) {
        for (size_t k = 0; k < it->second.size(); ++k) {
          Token part = token;
          part.lower = it->second[k];
          part.text = k == 0 && token.capitalized
                          ? std::string(1, static_cast<char>(std::toupper(part.lower[0]))) +
                                part.lower.substr(1)
                          : part.lower;
          part.line_start = token.line_start && k == 0;
          part.capitalized = token.capitalized && k == 0;
          out.push_back(part);
        }
        return;
      }
      // "John's" -> "John" "'s"; the chunker decides whether it is a
      // possessive or "is".
      if (absl::EndsWith(token.lower, "'s") && token.lower.size() > 2) {
        Token stem = token;
        const size_t cut = token.text.size() - 2 -
                           (absl::EndsWith(token.text, "\xE2\x80\x99s") ? 2 : 0);
        stem.text = token.text.substr(0, cut);
        stem.lower = token.lower.substr(0, token.lower.size() - 2);
        stem.end = token.begin + static_cast<int>(cut);
        Token s = token;
        s.text = s.lower = "'s";
        s.begin = stem.end;
        s.capitalized = false;
        s.line_start = false;
        out.push_back(stem);
        out.push_back(s);
        return;
      }
      // Other "'ll", "'re", "'ve", "'d" after a word.
      static const std::vector<std::pair<std::string, std::string>> kSuffixes = {
          {"'ll", "will"}, {"'re", "are"}, {"'ve", "have"}, {"'d", "would"}, {"n't", "not"}};
      bool split = false;
      for (const auto& [suffix, word] : kSuffixes) {
        if (absl::EndsWith(token.lower, suffix) && token.lower.size() > suffix.size() + 1) {
          Token stem = token;
          stem.lower = token.lower.substr(0, token.lower.size() - suffix.size());
          stem.text = token.text.substr(0, token.text.size() - suffix.size());
          Token rest = token;
          rest.text = rest.lower = word;
          rest.capitalized = false;
          rest.line_start = false;
          out.push_back(stem);
          out.push_back(rest);
          split = true;
          break;
        }
      }
      if (!split) out.push_back(std::move(token));
    }
  }

  // "half a" -> 0.5, "one and a half" -> 1.5, "twenty five" -> 25, "four
  // point five" -> 4.5.
  // A word that is one digit after "point": "seven", "oh", "zero", "o".
  bool IsDigitWord(size_t k) const {
    if (k >= tokens_.size()) return false;
    const Token& t = tokens_[k];
    if (t.lower == "oh" || t.lower == "o") return true;
    return t.is_number && !t.digits && t.value < 10 && t.value == static_cast<int>(t.value);
  }
  double DigitOf(size_t k) const {
    const Token& t = tokens_[k];
    return (t.lower == "oh" || t.lower == "o") ? 0 : t.value;
  }

  void JoinNumbers() {
    std::vector<Token> out;
    out.reserve(tokens_.size() + 16);
    auto lower = [&](size_t k) { return k < tokens_.size() ? tokens_[k].lower : std::string(); };
    for (size_t i = 0; i < tokens_.size(); ++i) {
      Token token = std::move(tokens_[i]);
      if (token.lower == "half" && (lower(i + 1) == "a" || lower(i + 1) == "an")) {
        token.is_number = true;
        token.value = 0.5;
        token.end = tokens_[i + 1].end;
        ++i;
      } else if ((token.lower == "a" || token.lower == "an") && lower(i + 1) == "half") {
        token.is_number = true;
        token.value = 0.5;
        token.end = tokens_[i + 1].end;
        ++i;
      } else if (token.is_number && lower(i + 1) == "and" && lower(i + 2) == "a" &&
                 lower(i + 3) == "half") {
        token.value += 0.5;
        token.end = tokens_[i + 3].end;
        i += 3;
      } else if (token.is_number && !token.digits && lower(i + 1) == "point" &&
                 IsDigitWord(i + 2)) {
        // "one point oh seven" is 1.07: each word after "point" is a digit.
        double scale = 0.1;
        size_t k = i + 2;
        for (; IsDigitWord(k); ++k, scale /= 10) token.value += DigitOf(k) * scale;
        token.end = tokens_[k - 1].end;
        i = k - 1;
      } else if (token.is_number && !token.digits && token.value >= 20 && token.value < 100 &&
                 static_cast<int>(token.value) % 10 == 0 && i + 1 < tokens_.size() &&
                 tokens_[i + 1].is_number && !tokens_[i + 1].digits &&
                 tokens_[i + 1].value < 10 && tokens_[i + 1].value > 0) {
        token.value += tokens_[i + 1].value;
        token.end = tokens_[i + 1].end;
        ++i;
      }
      if (token.is_number && !token.digits) {
        // Number words joined ("twenty five") keep the words they span.
        token.text = std::string(text_.substr(token.begin, token.end - token.begin));
      }
      out.push_back(std::move(token));
    }
    tokens_ = std::move(out);
  }

  // Chat spellings and typos of closed-class words, from the lexicon.
  void Rewrite() {
    const Lexicon& lexicon = Lexicon::Get();
    static const std::set<std::string> kCodeHeads = {
        "room", "lab", "office", "block", "wing", "building", "section", "zone", "area",
        "level", "floor", "unit", "suite", "ward", "bay", "studio", "class", "door", "cell",
        "the", "a", "an", "letter", "sector", "hall", "bldg", "box", "dock", "pod", "gate"};
    std::vector<Token> out;
    out.reserve(tokens_.size());
    std::unordered_map<std::string, std::string> typos;
    std::vector<absl::string_view> words;
    words.reserve(tokens_.size());
    for (const Token& token : tokens_) words.push_back(token.lower);
    // Words written with a capital inside a line ("Hopper, Turing and
    // Babbage"): the same word opening a sentence is that name too
    // ("Turing is where ..."), not a typo of "turning".
    std::set<std::string> names;
    for (size_t i = 1; i < tokens_.size(); ++i) {
      const Token& t = tokens_[i];
      const Token& before = tokens_[i - 1];
      if (t.punct == Punct::kNone && t.capitalized && !t.line_start && !before.is_number &&
          (before.punct == Punct::kNone || before.punct == Punct::kComma)) {
        names.insert(t.lower);
      }
    }
    size_t run_end = 0;
    for (size_t i = 0; i < tokens_.size(); ++i) {
      Token& token = tokens_[i];
      if (token.punct != Punct::kNone || token.digits) {
        out.push_back(std::move(token));
        continue;
      }
      // A capitalised word inside a line is a name's: no rewrite, no typo.
      // So is one after a comma ("Hopper, Turing and Babbage"): only a
      // sentence's or a line's first word has a capital of its own.
      const bool name_like =
          token.capitalized && !token.line_start && !out.empty() && !out.back().is_number &&
          (out.back().punct == Punct::kNone || out.back().punct == Punct::kComma ||
           out.back().punct == Punct::kSemicolon);
      // A phrase does not run over punctuation (an apostrophe's word is
      // one token already).
      if (run_end <= i) {
        run_end = i;
        while (run_end < tokens_.size() && tokens_[run_end].punct == Punct::kNone) ++run_end;
      }
      Lexicon::Match match = lexicon.Longest(words, i, run_end);
      const LexiconEntry* rewrite = nullptr;
      if (match.entries != nullptr && !name_like) {
        for (const LexiconEntry& entry : *match.entries) {
          if (entry.word_class == WordClass::kRewrite) rewrite = &entry;
        }
      }
      // A single letter ("u", "r", "n") is a word only in lower case and
      // not after a word that takes letter codes ("room u").
      if (rewrite != nullptr && match.length == 1 && token.lower.size() <= 2 &&
          (token.capitalized || (!out.empty() && kCodeHeads.count(out.back().lower)))) {
        rewrite = nullptr;
      }
      if (rewrite != nullptr) {
        const int end = tokens_[i + match.length - 1].end;
        std::vector<std::string> parts =
            absl::StrSplit(rewrite->value, ' ', absl::SkipEmpty());
        for (size_t k = 0; k < parts.size(); ++k) {
          Token part = token;
          part.lower = part.text = parts[k];
          part.end = end;
          part.rewritten = true;
          part.is_number = false;
          part.capitalized = false;  // a closed-class word, whatever its case
          part.line_start = token.line_start && k == 0;
          out.push_back(part);
        }
        i += match.length - 1;
        continue;
      }
      if (!name_like && lexicon.Find(token.lower) == nullptr && !token.is_number &&
          !(token.capitalized && names.count(token.lower))) {
        // The same word again: its correction is known.
        auto known = typos.find(token.lower);
        if (known == typos.end()) {
          known = typos.emplace(token.lower, lexicon.CorrectTypo(token.lower)).first;
        }
        std::string corrected = known->second;
        if (!corrected.empty()) {
          token.lower = std::move(corrected);
          token.rewritten = true;
        }
      }
      out.push_back(std::move(token));
    }
    tokens_ = std::move(out);
  }

  absl::string_view text_;
  std::vector<CodePoint> points_;
  std::vector<Token> tokens_;
  bool at_line_start_ = true;
  bool keycap_ = false;  // the word being scanned is a keycap digit
};

}  // namespace

std::vector<Token> Tokenize(absl::string_view text) { return Tokenizer(text).Run(); }

}  // namespace hyselam::language
