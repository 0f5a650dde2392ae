#include "server/language/notation.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "server/language/lexicon.h"
#include "server/language/name_likelihood.h"

namespace hyselam::language {
namespace {

constexpr size_t kMaxNodes = 4096;  // a data block bigger than a floor's is prose

// A value of the data: a scalar, fields in order, or a list.
struct Node {
  std::string scalar;
  bool has_scalar = false;
  std::vector<std::pair<std::string, Node>> fields;
  std::vector<Node> items;

  Node* Field(const std::string& key) {
    for (auto& [k, v] : fields) {
      if (k == key) return &v;
    }
    fields.emplace_back(key, Node());
    return &fields.back().second;
  }
};

// What a key means.
enum class Role {
  kUnknown,
  kCount,  // "right.count = 1": how many, no room
  kLeft,
  kRight,
  kName,
  kAlias,
  kSize,
  kObject,
  kSupport,
  kObjectRoom,
  kHere,
  kIndex,
  kSide,
  kNotes,
  kRooms,
  kIgnore,
};

struct KeyMeaning {
  Role role = Role::kUnknown;
  int index = -1;  // "left.2", "left1": the number in the key
};

std::string NormaliseKey(absl::string_view key) {
  std::string out;
  for (char c : key) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : ' ';
  }
  std::vector<absl::string_view> words = absl::StrSplit(out, ' ', absl::SkipEmpty());
  return absl::StrJoin(words, " ");
}

KeyMeaning MeaningOf(absl::string_view raw) {
  const std::string key = NormaliseKey(raw);
  KeyMeaning m;
  if (key.empty()) return m;
  std::vector<std::string> words = absl::StrSplit(key, ' ', absl::SkipEmpty());
  // A number in the key: "left 2", "left2", "l1", "r 3".
  for (std::string& w : words) {
    size_t d = 0;
    while (d < w.size() && !std::isdigit(static_cast<unsigned char>(w[d]))) ++d;
    if (d < w.size() && std::all_of(w.begin() + d, w.end(), ::isdigit) && w.size() - d <= 3) {
      int n = 0;
      if (absl::SimpleAtoi(w.substr(d), &n)) m.index = n;
      w = w.substr(0, d);
    }
  }
  auto has = [&](absl::string_view w) {
    return std::find(words.begin(), words.end(), w) != words.end();
  };
  const std::string joined = absl::StrJoin(words, " ");
  if (has("left") || has("l") || has("lhs") || has("leftside") || joined == "left side") {
    m.role = Role::kLeft;
  } else if (has("right") || has("r") || has("rhs") || has("rightside")) {
    m.role = Role::kRight;
  } else if (has("aka") || has("alias") || has("aliases") || has("nickname") ||
             has("nicknames") || joined == "also called" || joined == "also known as" ||
             joined == "other name" || joined == "other names" || joined == "a k a" ||
             joined == "also" || has("alt")) {
    m.role = Role::kAlias;
  } else if (has("count") || has("number") || has("total") || has("rooms count") ||
             joined == "how many") {
    m.role = Role::kCount;
  } else if (has("size") || has("sizes") || has("dims") || has("dimensions") || has("area") ||
             has("m2") || has("sqm")) {
    m.role = Role::kSize;
  } else if (has("object") || has("objects") || has("item") || has("items") || has("thing") ||
             has("things") || has("what") || has("obj") || has("contents") || has("stuff") ||
             has("inventory")) {
    m.role = Role::kObject;
  } else if (has("on") || has("where") || has("support") || has("placement") || has("sits") ||
             has("under") || has("spot")) {
    m.role = Role::kSupport;
  } else if (has("in") || joined == "room of" || has("inside")) {
    m.role = Role::kObjectRoom;
  } else if (has("rooms") || has("doors") || has("layout")) {
    m.role = Role::kRooms;
  } else if (has("name") || has("title") || has("label") || has("id") || has("code") ||
             has("room")) {
    m.role = Role::kName;
  } else if (has("location") || has("position") || has("robot") || has("start") ||
             has("pose") || has("here") || has("current") || has("at") || has("corridor") ||
             has("hallway")) {
    m.role = Role::kHere;
  } else if (has("order") || has("index") || has("no") || has("number") || has("door") ||
             has("pos") || has("idx") || has("n") || has("nr") || key == "#") {
    m.role = Role::kIndex;
  } else if (has("side")) {
    m.role = Role::kSide;
  } else if (has("notes") || has("note") || has("remarks") || has("remark") || has("comment") ||
             has("comments") || has("details") || has("info") || has("description") ||
             has("misc") || has("finding") || has("findings") || has("observation") ||
             has("observations")) {
    m.role = Role::kNotes;
  } else if (has("floor") || has("level") || has("building") || has("map") || has("version")) {
    m.role = Role::kIgnore;
  }
  return m;
}

std::string Trim(absl::string_view s) {
  std::string out(absl::StripAsciiWhitespace(s));
  // Quotes and trailing commas of data.
  while (!out.empty() && (out.back() == ',' || out.back() == ';')) out.pop_back();
  out = std::string(absl::StripAsciiWhitespace(out));
  if (out.size() >= 2 && ((out.front() == '"' && out.back() == '"') ||
                          (out.front() == '\'' && out.back() == '\''))) {
    out = out.substr(1, out.size() - 2);
  }
  return std::string(absl::StripAsciiWhitespace(out));
}

// ---------------------------------------------------------------------------
// Parsers into Node.

// JSON, read in order (what people write first comes first: the objects of
// a note keep their fields' order) and loosely: 'single quotes', trailing
// commas and bare keys are fine. A bounded number of nodes and depth, so
// hostile input costs little.
class JsonReader {
 public:
  explicit JsonReader(absl::string_view text) : text_(text) {}

  std::optional<Node> Read() {
    Node node;
    SkipSpace();
    if (at_ >= text_.size() || (text_[at_] != '{' && text_[at_] != '[')) return std::nullopt;
    if (!Value(&node, 0)) return std::nullopt;
    SkipSpace();
    if (at_ != text_.size()) return std::nullopt;
    return node;
  }

 private:
  static constexpr int kMaxDepth = 32;

  // Spaces, and the comments of Python, YAML and JavaScript ("# metres",
  // "// nearest first"): notes pasted from code carry them.
  void SkipSpace() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (absl::ascii_isspace(static_cast<unsigned char>(c))) {
        ++at_;
      } else if (c == '#' || (c == '/' && at_ + 1 < text_.size() && text_[at_ + 1] == '/')) {
        const size_t end = text_.find('\n', at_);
        at_ = end == absl::string_view::npos ? text_.size() : end;
      } else {
        break;
      }
    }
  }
  bool Eat(char c) {
    SkipSpace();
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  bool Value(Node* node, int depth) {
    if (depth > kMaxDepth || budget_-- == 0) return false;
    SkipSpace();
    if (at_ >= text_.size()) return false;
    const char c = text_[at_];
    if (c == '{') {
      ++at_;
      while (!Eat('}')) {
        std::string key;
        if (!String(&key) && !Bare(&key)) return false;
        // HCL and TOML write "key = value", and a block as "key { ... }".
        SkipSpace();
        const bool block = at_ < text_.size() && text_[at_] == '{';
        if (!block && !Eat(':') && !Eat('=')) return false;
        if (!Value(node->Field(key), depth + 1)) return false;
        // Between fields a comma, or (HCL) the end of the line.
        const size_t before = at_;
        if (Eat(',') || Eat(';')) continue;
        SkipSpace();
        const bool new_line = text_.substr(before, at_ - before).find('\n') != absl::string_view::npos;
        if (!new_line && !(at_ < text_.size() && text_[at_] == '}')) return false;
      }
      return true;
    }
    if (c == '[' || c == '(') {
      // A Python tuple, "(4, 5)", is a list too.
      const char close = c == '[' ? ']' : ')';
      ++at_;
      while (!Eat(close)) {
        node->items.emplace_back();
        if (!Value(&node->items.back(), depth + 1)) return false;
        if (!Eat(',') && !(SkipSpace(), at_ < text_.size() && text_[at_] == close)) return false;
      }
      return true;
    }
    std::string scalar;
    if (String(&scalar) || Bare(&scalar)) {
      if (scalar == "null" || scalar == "true" || scalar == "false" || scalar == "None" ||
          scalar == "True" || scalar == "False") {
        return true;
      }
      node->scalar = std::move(scalar);
      node->has_scalar = true;
      return true;
    }
    return false;
  }
  // "text" or 'text', with JSON's escapes.
  bool String(std::string* out) {
    SkipSpace();
    if (at_ >= text_.size() || (text_[at_] != '"' && text_[at_] != '\'')) return false;
    const char quote = text_[at_++];
    while (at_ < text_.size()) {
      const char c = text_[at_++];
      if (c == quote) {
        // An apostrophe inside a word stays ("Ingrid's").
        if (quote == '\'' && at_ < text_.size() && out->size() > 0 &&
            absl::ascii_isalpha(static_cast<unsigned char>(out->back())) &&
            absl::ascii_isalpha(static_cast<unsigned char>(text_[at_]))) {
          out->push_back(c);
          continue;
        }
        return true;
      }
      if (c == '\n') return false;
      if (c == '\\' && at_ < text_.size()) {
        const char e = text_[at_++];
        switch (e) {
          case 'n': case 't': case 'r': out->push_back(' '); break;
          case 'u': {
            unsigned code = 0;
            if (at_ + 4 > text_.size()) return false;
            for (int k = 0; k < 4; ++k) {
              const char h = text_[at_++];
              code <<= 4;
              if (h >= '0' && h <= '9') code |= h - '0';
              else if (h >= 'a' && h <= 'f') code |= h - 'a' + 10;
              else if (h >= 'A' && h <= 'F') code |= h - 'A' + 10;
              else return false;
            }
            AppendUtf8(code, out);
            break;
          }
          default: out->push_back(e);
        }
        continue;
      }
      out->push_back(c);
    }
    return false;
  }
  // A number, true/false/null, or a key written without quotes.
  bool Bare(std::string* out) {
    SkipSpace();
    const size_t start = at_;
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
          c == '.' || c == '+') {
        ++at_;
        continue;
      }
      break;
    }
    if (at_ == start) return false;
    *out = std::string(text_.substr(start, at_ - start));
    return true;
  }
  static void AppendUtf8(unsigned code, std::string* out) {
    // Surrogates stay out: a lone half is no character.
    if (code >= 0xD800 && code <= 0xDFFF) return;
    if (code < 0x80) {
      out->push_back(static_cast<char>(code));
    } else if (code < 0x800) {
      out->push_back(static_cast<char>(0xC0 | (code >> 6)));
      out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
    } else {
      out->push_back(static_cast<char>(0xE0 | (code >> 12)));
      out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
    }
  }

  absl::string_view text_;
  size_t at_ = 0;
  size_t budget_ = kMaxNodes;
};

std::optional<Node> ParseJson(absl::string_view text) { return JsonReader(text).Read(); }

// ---------------------------------------------------------------------------
// The floor the data tells, and its sentences.

struct NoteRoom {
  std::string name, alias, size;
  int index = -1;
  int order = 0;  // as listed
};

struct NoteObject {
  std::string what, support, room;
};

struct FloorNote {
  std::string here;
  std::vector<NoteRoom> left, right;
  std::vector<std::pair<std::string, std::string>> aliases;  // name, alias
  std::vector<std::pair<std::string, std::string>> sizes;    // name, size
  std::vector<NoteObject> objects;
  std::vector<std::pair<std::string, std::string>> notes;    // name, note
  bool any = false;
};

std::string ScalarOf(const Node& n) {
  if (n.has_scalar) return Trim(n.scalar);
  // A size as [5, 4].
  if (n.items.size() == 2 && n.items[0].has_scalar && n.items[1].has_scalar) {
    return absl::StrCat(n.items[0].scalar, " by ", n.items[1].scalar, " meters");
  }
  // A size as {width = 5, depth = 4}: two numbers, in the order given.
  std::vector<std::string> numbers;
  for (const auto& [key, value] : n.fields) {
    double number = 0;
    if (value.has_scalar && absl::SimpleAtod(value.scalar, &number)) numbers.push_back(value.scalar);
  }
  if (numbers.size() == 2 && n.fields.size() == 2) {
    return absl::StrCat(numbers[0], " by ", numbers[1], " meters");
  }
  return "";
}

void ReadObjects(const Node& n, const std::string& room, FloorNote* floor);

// "Door order (nearest first)" -> "Door order".
std::string WithoutBrackets(absl::string_view s) {
  std::string out;
  int depth = 0;
  for (char c : s) {
    if (c == '(') ++depth;
    else if (c == ')' && depth > 0) --depth;
    else if (depth == 0) out += c;
  }
  return std::string(absl::StripAsciiWhitespace(out));
}

// The name a cell or a value starts with: up to a remark after it
// ("Compass Room (the juniors call it the Big Tent). Biggest one").
std::string CellName(const std::string& cell) {
  size_t end = cell.size();
  for (absl::string_view stop : {". ", "; ", ", ", " (", " - ", " \xe2\x80\x94 ", " \xe2\x80\x93 "}) {
    end = std::min(end, cell.find(std::string(stop)));
  }
  // "Dr. Okafor's Office", "St. Anne's Room": a title's stop.
  while (end < cell.size() && cell[end] == '.') {
    size_t word = end;
    while (word > 0 && absl::ascii_isalpha(static_cast<unsigned char>(cell[word - 1]))) --word;
    if (end - word == 0 || end - word > 3 ||
        !absl::ascii_isupper(static_cast<unsigned char>(cell[word]))) {
      break;
    }
    end = std::min(cell.find(". ", end + 1), cell.size());
    for (const char* stop : {"; ", ", ", " (", " - "}) end = std::min(end, cell.find(stop));
  }
  return cell.substr(0, end);
}

// A cell's name, and the remarks after it: words in brackets after the
// name, and sentences after it ("the den (aka the cave)", "Map Archive.
// Last on the left").
std::string NameAndNotes(const std::string& cell, std::vector<std::string>* notes) {
  const std::string head = CellName(cell);
  const std::string name = Trim(WithoutBrackets(head));  // "(none)" names none
  const size_t open = cell.find('(', head.size());
  const size_t close = cell.find(')', open == std::string::npos ? cell.size() : open);
  size_t after = head.size();
  if (open != std::string::npos && close != std::string::npos &&
      absl::StripAsciiWhitespace(cell.substr(head.size(), open - head.size())).empty()) {
    const std::string note = Trim(cell.substr(open + 1, close - open - 1));
    if (!note.empty()) notes->push_back(note);
    after = close + 1;
  }
  if (after < cell.size()) {
    std::string rest(absl::StripAsciiWhitespace(cell.substr(after)));
    while (!rest.empty() && (rest[0] == '.' || rest[0] == ';' || rest[0] == '-' || rest[0] == ',')) {
      rest = std::string(absl::StripAsciiWhitespace(rest.substr(1)));
    }
    if (absl::StartsWith(rest, "\xe2\x80\x94") || absl::StartsWith(rest, "\xe2\x80\x93")) {
      rest = std::string(absl::StripAsciiWhitespace(rest.substr(3)));
    }
    if (!rest.empty() && rest.back() == '.') rest.pop_back();
    if (!rest.empty()) notes->push_back(rest);
  }
  return name;
}

NoteRoom ReadRoom(const Node& n, FloorNote* floor) {
  NoteRoom room;
  // "left.2 = Marlowe Room" with "left.2.aka = The Library": a name and
  // fields.
  std::vector<std::string> notes;
  if (n.has_scalar) room.name = NameAndNotes(Trim(n.scalar), &notes);
  for (const auto& [key, value] : n.fields) {
    const KeyMeaning m = MeaningOf(key);
    switch (m.role) {
      case Role::kName: room.name = ScalarOf(value); break;
      case Role::kAlias:
        room.alias = ScalarOf(value);
        if (room.alias.empty() && !value.items.empty()) room.alias = ScalarOf(value.items[0]);
        break;
      case Role::kSize: room.size = ScalarOf(value); break;
      case Role::kIndex: {
        int i = 0;
        if (absl::SimpleAtoi(ScalarOf(value), &i)) room.index = i;
        break;
      }
      default: break;
    }
  }
  if (!room.name.empty()) {
    for (std::string& note : notes) floor->notes.emplace_back(room.name, std::move(note));
  }
  for (const auto& [key, value] : n.fields) {
    const KeyMeaning m = MeaningOf(key);
    if (m.role == Role::kObject) ReadObjects(value, room.name, floor);
    if (m.role == Role::kNotes && !room.name.empty()) {
      floor->notes.emplace_back(room.name, ScalarOf(value));
    }
  }
  return room;
}

void ReadObject(const Node& n, const std::string& room, FloorNote* floor) {
  NoteObject o;
  o.room = room;
  if (n.has_scalar) {
    o.what = Trim(n.scalar);
  }
  for (const auto& [key, value] : n.fields) {
    const KeyMeaning m = MeaningOf(key);
    const std::string v = ScalarOf(value);
    const std::string k = NormaliseKey(key);
    // "room" and "place" say where the object is, whatever their order.
    if (k == "room" || k == "place" || k == "in room") continue;
    switch (m.role) {
      case Role::kObject: o.what = v; break;
      case Role::kName:
        if (o.what.empty()) o.what = v;
        break;
      case Role::kSupport: o.support = v; break;
      case Role::kObjectRoom: case Role::kHere: o.room = v; break;
      default:
        // "room": in an object it is where the object is.
        if (NormaliseKey(key) == "room" || NormaliseKey(key) == "place") o.room = v;
        break;
    }
  }
  for (const auto& [key, value] : n.fields) {
    const std::string k = NormaliseKey(key);
    if (k == "room" || k == "place" || k == "in room") o.room = ScalarOf(value);
    if (k == "name" && o.what.empty()) o.what = ScalarOf(value);
  }
  if (!o.what.empty()) floor->objects.push_back(o);
}

void ReadObjects(const Node& n, const std::string& room, FloorNote* floor) {
  if (!n.items.empty()) {
    for (const Node& item : n.items) ReadObject(item, room, floor);
  } else {
    ReadObject(n, room, floor);
  }
}

void ReadSide(const Node& n, std::vector<NoteRoom>* side, FloorNote* floor) {
  int order = 0;
  if (!n.items.empty()) {
    for (const Node& item : n.items) {
      NoteRoom room = ReadRoom(item, floor);
      room.order = order++;
      if (!room.name.empty()) side->push_back(room);
    }
    return;
  }
  if (n.has_scalar) {
    // "left: A, B and C" as one value.
    for (absl::string_view part : absl::StrSplit(n.scalar, absl::ByAnyChar(",;|"))) {
      NoteRoom room;
      room.name = Trim(part);
      room.order = order++;
      if (!room.name.empty()) side->push_back(room);
    }
  }
  // "left": {"1": "A", "2": {"name": "B"}}
  for (const auto& [key, value] : n.fields) {
    const KeyMeaning m = MeaningOf(key);
    // "right.count = 1": how many rooms, not one of them.
    if (m.role == Role::kCount) continue;
    int index = m.index;
    if (index < 0) absl::SimpleAtoi(NormaliseKey(key), &index);
    NoteRoom room = ReadRoom(value, floor);
    room.index = index >= 0 ? index : room.index;
    room.order = order++;
    if (!room.name.empty()) side->push_back(room);
  }
}

void ReadFloor(const Node& root, FloorNote* floor, int depth = 0) {
  if (depth > 6) return;
  // A list of rooms, each with a side: [{"side": "left", "name": ...}].
  for (const Node& item : root.items) {
    std::string side;
    for (const auto& [key, value] : item.fields) {
      if (MeaningOf(key).role == Role::kSide) side = NormaliseKey(ScalarOf(value));
    }
    NoteRoom room = ReadRoom(item, floor);
    if (room.name.empty()) continue;
    room.order = static_cast<int>(floor->left.size() + floor->right.size());
    if (side == "left" || side == "l") floor->left.push_back(room), floor->any = true;
    if (side == "right" || side == "r") floor->right.push_back(room), floor->any = true;
  }
  for (const auto& [key, value] : root.fields) {
    const KeyMeaning m = MeaningOf(key);
    switch (m.role) {
      case Role::kLeft:
      case Role::kRight: {
        std::vector<NoteRoom>* side = m.role == Role::kLeft ? &floor->left : &floor->right;
        const size_t before = side->size();
        if (m.index >= 0) {
          // "left.2 = Marlowe Room"
          NoteRoom room = ReadRoom(value, floor);
          room.index = m.index;
          room.order = static_cast<int>(side->size());
          if (!room.name.empty()) side->push_back(room);
        } else {
          ReadSide(value, side, floor);
        }
        // A side with no room read ("Left side:" over lines the data
        // cannot hold) leaves the lines to the reader.
        floor->any |= side->size() > before;
        break;
      }
      case Role::kHere:
        if (value.has_scalar) floor->here = Trim(value.scalar);
        floor->any |= value.has_scalar;
        // "[[corridor.left]]": the corridor's sides, one level down.
        if (!value.fields.empty()) ReadFloor(value, floor, depth + 1);
        break;
      case Role::kAlias:
        for (const auto& [name, alias] : value.fields) {
          floor->aliases.emplace_back(Trim(name), ScalarOf(alias));
        }
        for (const Node& pair : value.items) {
          if (pair.items.size() == 2) {
            floor->aliases.emplace_back(ScalarOf(pair.items[0]), ScalarOf(pair.items[1]));
          }
        }
        floor->any = true;
        break;
      case Role::kSize:
        for (const auto& [name, size] : value.fields) {
          floor->sizes.emplace_back(Trim(name), ScalarOf(size));
        }
        floor->any = true;
        break;
      case Role::kObject:
        ReadObjects(value, "", floor);
        floor->any = true;
        break;
      case Role::kRooms:
        ReadFloor(value, floor, depth + 1);
        break;
      default:
        break;
    }
  }
}

// The sentences of a floor note.
std::string Render(FloorNote floor) {
  std::vector<std::string> out;
  auto quote = [](const std::string& name) { return absl::StrCat("\"", name, "\""); };
  if (!floor.here.empty()) {
    // "corridor (robot at the end, facing along it)": the corridor.
    std::string here = floor.here;
    const size_t paren = here.find('(');
    if (paren != std::string::npos) here = std::string(absl::StripAsciiWhitespace(here.substr(0, paren)));
    std::string lower = absl::AsciiStrToLower(here);
    for (char& c : lower) if (c == '_') c = ' ';
    for (absl::string_view word : {"corridor", "hallway", "hall", "passage"}) {
      if (absl::StrContains(lower, word)) {
        lower = std::string(word);
        break;
      }
    }
    out.push_back(absl::StrCat("You are in the ", lower, "."));
  }
  for (auto* side : {&floor.left, &floor.right}) {
    if (side->empty()) continue;
    const bool indexed = std::all_of(side->begin(), side->end(),
                                     [](const NoteRoom& r) { return r.index >= 0; });
    std::stable_sort(side->begin(), side->end(), [&](const NoteRoom& a, const NoteRoom& b) {
      return indexed ? a.index < b.index : a.order < b.order;
    });
    std::vector<std::string> names;
    for (const NoteRoom& r : *side) names.push_back(quote(r.name));
    std::string list = names.size() == 1
                           ? names[0]
                           : absl::StrCat(absl::StrJoin(names.begin(), names.end() - 1, ", "),
                                          " and ", names.back());
    out.push_back(absl::StrCat(side == &floor.left ? "On your left, in order: "
                                                   : "On your right, in order: ",
                               list, "."));
    for (const NoteRoom& r : *side) {
      if (!r.alias.empty()) floor.aliases.emplace_back(r.name, r.alias);
      if (!r.size.empty()) floor.sizes.emplace_back(r.name, r.size);
    }
  }
  for (const auto& [name, alias] : floor.aliases) {
    if (name.empty() || alias.empty()) continue;
    out.push_back(absl::StrCat(quote(name), " is also known as ", quote(alias), "."));
  }
  for (const auto& [name, size] : floor.sizes) {
    if (name.empty() || size.empty()) continue;
    out.push_back(absl::StrCat(quote(name), " is ", size, "."));
  }
  for (const NoteObject& o : floor.objects) {
    std::string support = o.support;
    static const std::vector<std::string> kRelations = {
        "on ", "in ", "under ", "inside ", "next to ", "beside ", "behind ", "above ", "by ",
        "at ", "near ", "stacked ", "lying ", "sitting ", "left ", "kept ", "hanging ",
        "in front of ", "against ", "underneath ", "beneath ", "atop ", "upon "};
    std::string lower = absl::AsciiStrToLower(support);
    // "stacked in the corner": the relation, without the verb.
    for (absl::string_view verb : {"stacked ", "lying ", "sitting ", "kept ", "hanging ",
                                   "left ", "stored ", "placed ", "standing ", "resting "}) {
      if (absl::StartsWith(lower, verb)) {
        support = support.substr(verb.size());
        lower = lower.substr(verb.size());
      }
    }
    bool has_relation = support.empty();
    for (const std::string& r : kRelations) has_relation |= absl::StartsWith(lower, r);
    if (!has_relation) support = "on the " + support;
    std::string sentence = absl::StrCat("There is a ", o.what);
    if (!support.empty()) absl::StrAppend(&sentence, " ", support);
    if (!o.room.empty()) absl::StrAppend(&sentence, " in ", quote(o.room));
    out.push_back(sentence + ".");
  }
  for (const auto& [name, note] : floor.notes) {
    if (note.empty()) continue;
    out.push_back(absl::StrCat(quote(name), ": ", note, "."));
  }
  return absl::StrJoin(out, " ");
}

// ---------------------------------------------------------------------------
// Blocks of the message.

struct Line {
  absl::string_view text;
  int begin = 0;
  int indent = 0;
};

std::vector<Line> Lines(absl::string_view message) {
  std::vector<Line> lines;
  size_t at = 0;
  while (at <= message.size()) {
    size_t end = message.find('\n', at);
    if (end == absl::string_view::npos) end = message.size();
    Line line;
    line.text = message.substr(at, end - at);
    if (!line.text.empty() && line.text.back() == '\r') line.text.remove_suffix(1);
    line.begin = static_cast<int>(at);
    while (line.indent < static_cast<int>(line.text.size()) &&
           (line.text[line.indent] == ' ' || line.text[line.indent] == '\t')) {
      ++line.indent;
    }
    lines.push_back(line);
    if (end == message.size()) break;
    at = end + 1;
  }
  return lines;
}

// A comment to drop inside data: "// ...", "# ..." (not "#3").
absl::string_view StripComment(absl::string_view line) {
  size_t cut = line.find("//");
  bool in_quote = false;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') in_quote = !in_quote;
    if (in_quote) continue;
    if (line[i] == '/' && i + 1 < line.size() && line[i + 1] == '/') {
      cut = i;
      break;
    }
    if (line[i] == '#' && (i + 1 >= line.size() || !std::isdigit(static_cast<unsigned char>(line[i + 1]))) &&
        (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      cut = i;
      break;
    }
    if (i + 1 == line.size()) cut = absl::string_view::npos;
  }
  return cut == absl::string_view::npos ? line : line.substr(0, cut);
}

// "key = value", "key: value", "- key: value", "- value", "key:".
struct KeyValue {
  // A section header of INI or TOML: "[corridor]" (1) or, one item of a
  // list, "[[corridor.left]]" (2); `key` is its path.
  int section = 0;
  bool dash = false;
  std::string key;
  std::string value;
  bool has_value = false;
};

std::optional<KeyValue> ParseKeyValue(absl::string_view raw) {
  absl::string_view line = absl::StripAsciiWhitespace(StripComment(raw));
  if (line.empty()) return std::nullopt;
  KeyValue kv;
  if (line.size() >= 3 && line.front() == '[' && line.back() == ']') {
    const bool list = absl::StartsWith(line, "[[") && absl::EndsWith(line, "]]");
    absl::string_view path = line.substr(list ? 2 : 1, line.size() - (list ? 4 : 2));
    path = absl::StripAsciiWhitespace(path);
    const bool plain = !path.empty() && path.size() <= 32 &&
                       std::all_of(path.begin(), path.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '.' ||
                                c == '_' || c == '-' || c == ' ';
                       });
    // "[x]" of a checklist is not a section.
    if (!plain || path.size() < 2) return std::nullopt;
    kv.section = list ? 2 : 1;
    kv.key = std::string(path);
    return kv;
  }
  if (absl::StartsWith(line, "- ") || line == "-") {
    kv.dash = true;
    line = absl::StripAsciiWhitespace(line.substr(1));
  }
  size_t sep = absl::string_view::npos;
  bool in_quote = false;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') in_quote = !in_quote;
    if (in_quote) continue;
    if (line[i] == '=' || (line[i] == ':' && (i + 1 == line.size() || line[i + 1] == ' '))) {
      sep = i;
      break;
    }
  }
  if (sep == absl::string_view::npos) {
    if (!kv.dash) return std::nullopt;
    kv.value = Trim(line);
    kv.has_value = true;
    return kv;
  }
  kv.key = std::string(absl::StripAsciiWhitespace(line.substr(0, sep)));
  // A key is short: "left.2.aka", "robot position", "- name".
  if (kv.key.empty() || kv.key.size() > 32 || std::count(kv.key.begin(), kv.key.end(), ' ') > 2) {
    return std::nullopt;
  }
  kv.value = std::string(absl::StripAsciiWhitespace(line.substr(sep + 1)));
  kv.has_value = !kv.value.empty();
  return kv;
}

// "floor_7", "const floor", "let note", "self.layout": a variable.
bool IsCodeName(absl::string_view key) {
  for (absl::string_view keyword : {"const ", "let ", "var ", "auto "}) {
    if (absl::StartsWith(key, keyword)) key.remove_prefix(keyword.size());
  }
  if (key.empty() || key.size() > 40 || absl::ascii_isdigit(static_cast<unsigned char>(key[0]))) {
    return false;
  }
  return std::all_of(key.begin(), key.end(), [](char c) {
    return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  });
}

bool IsStructuralKey(const std::string& key) {
  const Role r = MeaningOf(key).role;
  return r == Role::kLeft || r == Role::kRight || r == Role::kAlias || r == Role::kSize ||
         r == Role::kObject || r == Role::kHere || r == Role::kName;
}

// key paths ("left.2.aka", "rooms[0].name") into the tree.
void SetPath(Node* root, const std::string& key, const std::string& value) {
  std::vector<std::string> parts = absl::StrSplit(key, absl::ByAnyChar(".[]"), absl::SkipEmpty());
  Node* node = root;
  for (size_t i = 0; i < parts.size(); ++i) {
    node = node->Field(std::string(absl::StripAsciiWhitespace(parts[i])));
  }
  if (!value.empty()) {
    node->scalar = value;
    node->has_scalar = true;
  }
}

class Normaliser {
 public:
  explicit Normaliser(absl::string_view message) : message_(message), lines_(Lines(message)) {}

  Normalized Run() {
    size_t i = 0;
    std::vector<size_t> prose;
    while (i < lines_.size()) {
      size_t used = 0;
      if ((used = TryJson(i)) || (used = TryHcl(i)) || (used = TryLisp(i)) || (used = TryTable(i)) || (used = TryKeyValues(i)) ||
          (used = TryCalls(i)) || (used = TryHereLine(i)) || (used = TryRecordLine(i))) {
        i += used;
        continue;
      }
      Copy(lines_[i]);
      ++i;
    }
    if (changed_) DropComments();
    out_.changed = changed_;
    return std::move(out_);
  }

 private:
  // In a message with data, "// ..." and "# ..." lines are the writer's
  // notes to themselves ("// index 0 = closest door"): not read.
  void DropComments() {
    Normalized kept;
    size_t at = 0;
    while (at < out_.text.size()) {
      size_t end = out_.text.find('\n', at);
      if (end == std::string::npos) end = out_.text.size();
      absl::string_view line = absl::StripLeadingAsciiWhitespace(
          absl::string_view(out_.text).substr(at, end - at));
      const bool comment = absl::StartsWith(line, "//") ||
                           (absl::StartsWith(line, "#") &&
                            !(line.size() > 1 && std::isdigit(static_cast<unsigned char>(line[1]))));
      if (!comment) {
        for (size_t k = at; k < std::min(end + 1, out_.text.size()); ++k) {
          kept.text += out_.text[k];
          kept.origin.push_back(out_.origin[k]);
        }
      }
      at = end + 1;
    }
    out_.text = std::move(kept.text);
    out_.origin = std::move(kept.origin);
  }

  // "robot.pose = CORRIDOR_START": one line of data about where the robot
  // is.
  size_t TryHereLine(size_t i) {
    std::optional<KeyValue> kv = ParseKeyValue(lines_[i].text);
    if (!kv.has_value() || kv->key.find_first_of("._") == std::string::npos || !kv->has_value) {
      return 0;
    }
    if (MeaningOf(kv->key).role != Role::kHere) return 0;
    FloorNote floor;
    floor.here = Trim(kv->value);
    Write(Render(floor), lines_[i].begin);
    return 1;
  }

  // One line of data: "object: label printer | where: on the filing
  // cabinet | room: Lab 3B" (fields split by "|" or ";"), "alias: Pebble =
  // storage annex".
  size_t TryRecordLine(size_t i) {
    absl::string_view line = absl::StripAsciiWhitespace(lines_[i].text);
    FloorNote floor;
    for (char sep : {'|', ';'}) {
      if (std::count(line.begin(), line.end(), sep) == 0) continue;
      Node record;
      bool object = false;
      for (absl::string_view cell : absl::StrSplit(line, sep)) {
        std::optional<KeyValue> kv = ParseKeyValue(cell);
        if (!kv.has_value() || kv->dash || kv->key.empty() || !kv->has_value ||
            MeaningOf(kv->key).role == Role::kUnknown) {
          return 0;
        }
        object |= MeaningOf(kv->key).role == Role::kObject;
        Node* field = record.Field(kv->key);
        field->scalar = kv->value;
        field->has_scalar = true;
      }
      if (!object) return 0;
      ReadObject(record, "", &floor);
      if (floor.objects.empty()) return 0;
      Write(Render(floor), lines_[i].begin);
      return 1;
    }
    std::optional<KeyValue> kv = ParseKeyValue(line);
    if (!kv.has_value() || kv->dash || MeaningOf(kv->key).role != Role::kAlias) return 0;
    for (absl::string_view link : {" = ", " -> ", " => ", " \xE2\x86\x92 ", " is "}) {
      const size_t at = kv->value.find(std::string(link));
      if (at == std::string::npos) continue;
      const std::string name = Trim(kv->value.substr(0, at));
      const std::string alias = Trim(kv->value.substr(at + link.size()));
      if (name.empty() || alias.empty() || alias.find_first_of("=>") != std::string::npos) {
        return 0;
      }
      floor.aliases.emplace_back(name, alias);
      Write(Render(floor), lines_[i].begin);
      return 1;
    }
    return 0;
  }

  void Copy(const Line& line) {
    for (size_t k = 0; k < line.text.size(); ++k) {
      out_.text += line.text[k];
      out_.origin.push_back(line.begin + static_cast<int>(k));
    }
    Newline(line.begin + static_cast<int>(line.text.size()));
  }
  void Newline(int origin) {
    out_.text += '\n';
    out_.origin.push_back(origin);
  }
  // Written text, each byte traced to the message where the same words are
  // found there (a name's first occurrence at or after `from`).
  void Write(const std::string& text, int from) {
    size_t k = 0;
    while (k < text.size()) {
      if (text[k] == '"') {
        const size_t close = text.find('"', k + 1);
        if (close != std::string::npos) {
          const std::string name = text.substr(k + 1, close - k - 1);
          const size_t at = message_.find(name, static_cast<size_t>(std::max(from, 0)));
          out_.text += '"';
          out_.origin.push_back(-1);
          for (size_t c = 0; c < name.size(); ++c) {
            out_.text += name[c];
            out_.origin.push_back(at == absl::string_view::npos ? -1 : static_cast<int>(at + c));
          }
          out_.text += '"';
          out_.origin.push_back(-1);
          k = close + 1;
          continue;
        }
      }
      out_.text += text[k];
      out_.origin.push_back(-1);
      ++k;
    }
    out_.text += '\n';
    out_.origin.push_back(-1);
    changed_ = true;
  }

  // Lisp's forms: "(defparameter *left-side* '("Room 9.01" "Hypatia
  // Room"))", "(setq aliases '(("Paren Pit" . "Lambda Lab")))", property
  // lists "(:thing "toaster" :on "counter" :in "Kitchenette")".
  size_t TryLisp(size_t i) {
    const absl::string_view first = absl::StripAsciiWhitespace(lines_[i].text);
    bool head = false;
    for (absl::string_view form : {"(defparameter ", "(defvar ", "(defconst ", "(setq ", "(setf ",
                                   "(define ", "(def "}) {
      head |= absl::StartsWith(first, form);
    }
    if (!head) return 0;
    // The form: parentheses balanced, strings and ";" comments respected.
    std::string block;
    int depth = 0;
    bool in_string = false, done = false;
    size_t k = i;
    for (; k < lines_.size() && k < i + 400 && !done; ++k) {
      const absl::string_view text = lines_[k].text;
      for (size_t c = 0; c < text.size(); ++c) {
        const char ch = text[c];
        if (in_string) {
          block += ch;
          if (ch == '\\' && c + 1 < text.size()) block += text[++c];
          else if (ch == '"') in_string = false;
          continue;
        }
        if (ch == ';') break;  // a comment to the line's end
        block += ch;
        if (ch == '"') in_string = true;
        if (ch == '(') ++depth;
        if (ch == ')' && --depth == 0) {
          done = true;
          break;
        }
      }
      block += '\n';
    }
    if (!done) return 0;
    size_t at = 0;
    int budget = static_cast<int>(kMaxNodes);
    std::optional<Sexp> form = ReadSexp(block, &at, 0, &budget);
    if (!form.has_value() || form->items.size() < 3 || !form->items[1].atom) return 0;
    std::string name = form->items[1].text;
    name.erase(std::remove(name.begin(), name.end(), '*'), name.end());
    Node root;
    *root.Field(name) = SexpNode(form->items[2]);
    FloorNote floor;
    ReadFloor(root, &floor);
    if (!floor.any) return 0;
    for (const auto* side : {&floor.left, &floor.right}) {
      for (const NoteRoom& r : *side) lisp_rooms_.insert(absl::AsciiStrToLower(r.name));
    }
    // An alist's pairs may give the other name first.
    for (auto& [room, alias] : floor.aliases) {
      if (!lisp_rooms_.count(absl::AsciiStrToLower(room)) &&
          lisp_rooms_.count(absl::AsciiStrToLower(alias))) {
        std::swap(room, alias);
      }
    }
    Write(Render(floor), lines_[i].begin);
    return k - i;
  }
  struct Sexp {
    bool atom = false;
    bool string = false;
    std::string text;
    std::vector<Sexp> items;
  };
  static std::optional<Sexp> ReadSexp(absl::string_view in, size_t* at, int depth, int* budget) {
    auto skip = [&] {
      while (*at < in.size() && (absl::ascii_isspace(static_cast<unsigned char>(in[*at])) ||
                                 in[*at] == '\'' || in[*at] == '`')) {
        ++*at;
      }
    };
    skip();
    if (*at >= in.size() || depth > 32 || --*budget < 0) return std::nullopt;
    Sexp out;
    if (in[*at] == '(') {
      ++*at;
      while (true) {
        skip();
        if (*at >= in.size()) return std::nullopt;
        if (in[*at] == ')') {
          ++*at;
          return out;
        }
        std::optional<Sexp> item = ReadSexp(in, at, depth + 1, budget);
        if (!item.has_value()) return std::nullopt;
        out.items.push_back(std::move(*item));
      }
    }
    out.atom = true;
    if (in[*at] == '"') {
      out.string = true;
      for (++*at; *at < in.size() && in[*at] != '"'; ++*at) {
        if (in[*at] == '\\' && *at + 1 < in.size()) ++*at;
        out.text += in[*at];
      }
      if (*at >= in.size()) return std::nullopt;
      ++*at;
      return out;
    }
    while (*at < in.size() && !absl::ascii_isspace(static_cast<unsigned char>(in[*at])) &&
           in[*at] != '(' && in[*at] != ')' && in[*at] != '"') {
      out.text += in[*at];
      ++*at;
    }
    if (out.text.empty()) return std::nullopt;
    return out;
  }
  // A property list (":thing "toaster" :on ...") is an object's fields; a
  // dotted pair ("A" . "B") two items; any other list, items.
  static Node SexpNode(const Sexp& e) {
    Node n;
    if (e.atom) {
      n.scalar = e.text;
      n.has_scalar = true;
      return n;
    }
    const bool plist = !e.items.empty() && e.items[0].atom && !e.items[0].string &&
                       absl::StartsWith(e.items[0].text, ":");
    if (plist) {
      for (size_t k = 0; k + 1 < e.items.size(); k += 2) {
        *n.Field(std::string(absl::StripPrefix(e.items[k].text, ":"))) = SexpNode(e.items[k + 1]);
      }
      return n;
    }
    for (const Sexp& item : e.items) {
      if (item.atom && !item.string && item.text == ".") continue;
      n.items.push_back(SexpNode(item));
    }
    return n;
  }

  // A JSON object or list, over one or more lines; also "left = [...]".
  // "resource "room" "kestrel" {", "room {": a block of HCL opens the line.
  static bool HclBlockHeader(absl::string_view line) {
    line = absl::StripAsciiWhitespace(line);
    if (line.size() < 3 || line.back() != '{' || !absl::ascii_isalpha(static_cast<unsigned char>(line[0]))) {
      return false;
    }
    line.remove_suffix(1);
    for (char c : line) {
      if (c == '=' || c == ':' || c == '{' || c == '}' || c == '[' || c == ',') return false;
    }
    const std::vector<absl::string_view> words = absl::StrSplit(line, ' ', absl::SkipEmpty());
    return !words.empty() && words.size() <= 4;
  }

  // Blocks of HCL one after another (a Terraform file of rooms): read as a
  // list of objects.
  size_t TryHcl(size_t i) {
    if (!HclBlockHeader(lines_[i].text)) return 0;
    std::string list = "[";
    size_t k = i;
    size_t end = i;
    int blocks = 0;
    while (k < lines_.size() && blocks < 200) {
      absl::string_view line = absl::StripAsciiWhitespace(lines_[k].text);
      if (line.empty() || line[0] == '#' || absl::StartsWith(line, "//")) {
        ++k;
        continue;
      }
      if (!HclBlockHeader(line)) break;
      int depth = 0;
      std::string block;
      size_t j = k;
      bool closed = false;
      for (; j < lines_.size() && j < k + 400 && !closed; ++j) {
        absl::string_view text = lines_[j].text;
        if (j == k) text = text.substr(text.find('{'));
        bool in_string = false;
        for (size_t c = 0; c < text.size(); ++c) {
          const char ch = text[c];
          if (in_string) {
            block += ch;
            if (ch == '"') in_string = false;
            continue;
          }
          if (ch == '#' || (ch == '/' && c + 1 < text.size() && text[c + 1] == '/')) break;
          block += ch;
          if (ch == '"') in_string = true;
          if (ch == '{' || ch == '[') ++depth;
          if ((ch == '}' || ch == ']') && --depth == 0) {
            closed = true;
            break;
          }
        }
        block += '\n';
      }
      if (!closed) return 0;
      absl::StrAppend(&list, blocks > 0 ? ",\n" : "", block);
      ++blocks;
      k = j;
      end = j;
    }
    list += "]";
    std::optional<Node> node = ParseJson(list);
    if (!node.has_value()) return 0;
    FloorNote floor;
    ReadFloor(*node, &floor);
    if (!floor.any) return 0;
    Write(Render(floor), lines_[i].begin);
    return end - i;
  }

  size_t TryJson(size_t i) {
    absl::string_view first = absl::StripAsciiWhitespace(lines_[i].text);
    std::string prefix_key;
    size_t open = 0;
    if (first.empty()) return 0;
    if (first[0] != '{' && first[0] != '[') {
      // "left = [ ... ]", "right: [...]"
      const size_t eq = first.find_first_of("=:");
      if (eq == absl::string_view::npos || eq + 1 >= first.size()) return 0;
      absl::string_view rest = absl::StripLeadingAsciiWhitespace(first.substr(eq + 1));
      if (rest.empty() || (rest[0] != '[' && rest[0] != '{')) return 0;
      prefix_key = std::string(absl::StripAsciiWhitespace(first.substr(0, eq)));
      if (!IsStructuralKey(prefix_key)) {
        // "floor_7 = {", "const floor = {": a whole note given a name in
        // code; the name says nothing of the floor.
        if (rest[0] != '{' || first[eq] != '=' || !IsCodeName(prefix_key)) return 0;
        prefix_key.clear();
      }
      open = static_cast<size_t>(rest.data() - lines_[i].text.data());
    } else {
      open = static_cast<size_t>(first.data() - lines_[i].text.data());
    }
    // The block: brackets balanced, strings respected.
    int depth = 0;
    bool in_string = false;
    std::string block;
    size_t k = i;
    size_t pos = open;
    for (; k < lines_.size() && k < i + 400; ++k, pos = 0) {
      absl::string_view text = lines_[k].text;
      bool done = false;
      for (size_t c = pos; c < text.size(); ++c) {
        const char ch = text[c];
        block += ch;
        if (in_string) {
          if (ch == '\\') {
            if (c + 1 < text.size()) block += text[++c];
          } else if (ch == '"') {
            in_string = false;
          }
          continue;
        }
        if (ch == '"') in_string = true;
        // A comment's brackets are no structure.
        if (ch == '#' && (c == 0 || absl::ascii_isspace(static_cast<unsigned char>(text[c - 1])))) {
          block.append(text.data() + c + 1, text.size() - c - 1);
          break;
        }
        if (ch == '{' || ch == '[') ++depth;
        if (ch == '}' || ch == ']') {
          if (--depth == 0) {
            done = true;
            break;
          }
        }
      }
      block += '\n';
      if (done) break;
    }
    if (depth != 0 || k >= lines_.size()) return 0;
    std::optional<Node> node = ParseJson(block);
    if (!node.has_value()) return 0;
    Node root;
    if (!prefix_key.empty()) {
      *root.Field(prefix_key) = *node;
    } else {
      root = *node;
    }
    FloorNote floor;
    ReadFloor(root, &floor);
    if (!floor.any) return 0;
    Write(Render(floor), lines_[i].begin);
    return k - i + 1;
  }

  // Rows with a header. Long layout: a side column and a name column
  // ("| Side | # | Room | Notes |", "side,order,room", tab-separated). Wide
  // layout: one column per side, a row per position ("# | Left | Right").
  size_t TryTable(size_t i) {
    auto cells = [](absl::string_view line, char sep) {
      absl::string_view t = absl::StripAsciiWhitespace(line);
      if (sep == '|') {
        t = absl::StripPrefix(t, "|");
        t = absl::StripSuffix(t, "|");
      }
      std::vector<std::string> out;
      for (absl::string_view c : absl::StrSplit(t, sep)) out.push_back(Trim(c));
      return out;
    };
    absl::string_view head = absl::StripAsciiWhitespace(lines_[i].text);
    char sep = 0;
    const size_t pipes = std::count(head.begin(), head.end(), '|');
    // "left | right": two sides need no more columns.
    const bool two_sides =
        pipes == 1 && [&] {
          const std::vector<std::string> two = absl::StrSplit(head, '|');
          const Role a = MeaningOf(two[0]).role, b = MeaningOf(two[1]).role;
          return (a == Role::kLeft && b == Role::kRight) || (a == Role::kRight && b == Role::kLeft);
        }();
    if (pipes >= (absl::StartsWith(head, "|") ? 3u : 2u) || two_sides) {
      sep = '|';
    } else if (std::count(head.begin(), head.end(), '\t') >= 1) {
      sep = '\t';
    } else if (std::count(head.begin(), head.end(), ',') >= 2) {
      sep = ',';
    }
    // Plain text aligned in columns ("#   LEFT SIDE      RIGHT SIDE"): a
    // column starts where its header label starts, after two spaces or more.
    std::vector<size_t> starts;
    if (sep == 0) {
      starts = AlignedColumns(lines_[i].text);
      if (starts.size() < 2) return 0;
      sep = ' ';
    }
    auto split = [&](absl::string_view line) {
      if (sep != ' ') return cells(line, sep);
      std::vector<std::string> out;
      for (size_t c = 0; c < starts.size(); ++c) {
        const size_t from = starts[c];
        const size_t to = c + 1 < starts.size() ? starts[c + 1] : line.size();
        out.push_back(from < line.size() ? Trim(line.substr(from, to - from)) : "");
      }
      return out;
    };
    std::vector<std::string> header = split(lines_[i].text);
    // A header is a few short labels, not a sentence with commas (nor a
    // list of thousands); "(nearest first)" only explains its label.
    constexpr size_t kMaxColumns = 24;
    if (header.size() > kMaxColumns) return 0;
    for (std::string& h : header) {
      h = WithoutBrackets(h);
      if (absl::EndsWith(h, ".")) h.pop_back();  // "Pos.", "No."
      if (std::count(h.begin(), h.end(), ' ') > 2 || h.find_first_of(".;:!?()") != std::string::npos) {
        return 0;
      }
    }
    std::vector<Role> roles;
    bool name_column = false, side_column = false;
    int left_column = -1, right_column = -1;
    for (const std::string& h : header) {
      KeyMeaning m = MeaningOf(h);
      Role r = m.role;
      if (r == Role::kLeft && left_column < 0) left_column = static_cast<int>(roles.size());
      if (r == Role::kRight && right_column < 0) right_column = static_cast<int>(roles.size());
      if (r == Role::kLeft || r == Role::kRight) r = Role::kSide;  // "left/right"
      if (NormaliseKey(h) == "room" || NormaliseKey(h) == "room name") r = Role::kName;
      if (r == Role::kObject) r = Role::kNotes;
      roles.push_back(r);
      name_column |= r == Role::kName;
      side_column |= r == Role::kSide;
    }
    // "| ID | Room |": a code column beside the name column is a label,
    // not the room's name.
    if (std::count(roles.begin(), roles.end(), Role::kName) > 1) {
      for (size_t c = 0; c < roles.size(); ++c) {
        const std::string key = NormaliseKey(header[c]);
        if (roles[c] == Role::kName && !absl::StrContains(key, "room") &&
            !absl::StrContains(key, "name")) {
          roles[c] = Role::kIgnore;
        }
      }
    }
    // "| Door / room | Position |" with cells "left, 1st": a column whose
    // cells open with a side is the side column, whatever its header.
    if (!side_column && left_column < 0 && right_column < 0) {
      const int chosen = SideColumnByContent(i, split, header.size());
      if (chosen >= 0) {
        roles[static_cast<size_t>(chosen)] = Role::kSide;
        side_column = true;
      }
    }
    // Wide: the sides' own columns hold the names.
    const bool wide = !name_column && left_column >= 0 && right_column >= 0;
    // A long table's names are in the column whose cells read as names,
    // whatever its header says ("| Ctrl | Code | Side | Door | Feature |":
    // "Code" holds control numbers, "Feature" the rooms). A column headed
    // "Room" or "Name" keeps its cells unless they are no names at all.
    if (!wide && side_column) {
      const int chosen = NameColumnByContent(i, split, header, roles);
      if (chosen >= 0) {
        for (Role& r : roles) {
          if (r == Role::kName) r = Role::kIgnore;
        }
        roles[static_cast<size_t>(chosen)] = Role::kName;
        name_column = true;
      }
    }
    if (!wide && (!name_column || !side_column)) return 0;
    // Aligned text: only a column per side ("#  LEFT  RIGHT") is safe to
    // tell from a line of a list ("L-01  Conference Room Alder").
    if (sep == ' ' && !wide) return 0;
    const size_t columns = header.size();
    size_t k = i + 1;
    FloorNote floor;
    int order = 0;
    for (; k < lines_.size(); ++k) {
      absl::string_view row = absl::StripAsciiWhitespace(lines_[k].text);
      if (row.empty()) break;
      // An aligned row breaks only at spaces: text across a column start
      // is a sentence, not a row.
      if (sep == ' ' && !RowFitsColumns(lines_[k].text, starts)) break;
      const std::vector<std::string> values = split(lines_[k].text);
      // "|---|---|"
      if (sep == '|' && std::all_of(row.begin(), row.end(), [](char c) {
            return c == '|' || c == '-' || c == ':' || c == ' ';
          })) {
        continue;
      }
      if (values.size() + 1 < columns || values.size() > columns + 1) break;
      if (wide) {
        int index = -1;
        for (size_t c = 0; c < std::min(values.size(), roles.size()); ++c) {
          if (roles[c] == Role::kIndex) index = LeadingNumber(values[c]);
        }
        for (const int c : {left_column, right_column}) {
          if (c >= static_cast<int>(values.size())) continue;
          NoteRoom room = CellRoom(values[c], &floor);
          if (room.name.empty()) continue;
          room.index = index;
          room.order = order;
          (c == left_column ? floor.left : floor.right).push_back(room);
          floor.any = true;
        }
        ++order;
        continue;
      }
      NoteRoom room;
      std::string side;
      for (size_t c = 0; c < std::min(values.size(), roles.size()); ++c) {
        switch (roles[c]) {
          case Role::kSide: side = SideOfCell(values[c]); break;
          case Role::kName: room = CellRoom(values[c], &floor); break;
          case Role::kAlias: room.alias = values[c]; break;
          case Role::kSize: room.size = values[c]; break;
          case Role::kIndex: room.index = LeadingNumber(values[c]); break;
          case Role::kNotes:
            if (!values[c].empty()) floor.notes.emplace_back("", values[c]);
            break;
          default: break;
        }
      }
      for (auto& note : floor.notes) {
        if (note.first.empty()) note.first = room.name;
      }
      room.order = order++;
      if (room.name.empty()) continue;
      if (side == "left" || side == "l") floor.left.push_back(room);
      else if (side == "right" || side == "r") floor.right.push_back(room);
      else continue;
      floor.any = true;
    }
    if (!floor.any) return 0;
    Write(Render(floor), lines_[i].begin);
    return k - i;
  }

  // "left", "l", "right" or "r" when the cell opens with a side ("left,
  // 1st", "Right side", "L"); "" otherwise.
  static std::string SideOfCell(absl::string_view cell) {
    size_t end = 0;
    while (end < cell.size() && absl::ascii_isalpha(static_cast<unsigned char>(cell[end]))) ++end;
    const Role role = end > 0 ? MeaningOf(cell.substr(0, end)).role : Role::kUnknown;
    return role == Role::kLeft ? "left" : role == Role::kRight ? "right" : "";
  }

  // Over the rows under header line `i` (up to 200, to the first blank
  // line or a row of another width; "|---|" rules skipped), counts per
  // column the cells for which `pred` holds; returns the rows read.
  template <typename Split, typename Pred>
  int CountCells(size_t i, const Split& split, size_t columns, std::vector<int>* counts,
                 Pred pred) const {
    int rows = 0;
    for (size_t k = i + 1; k < lines_.size() && rows < 200; ++k) {
      absl::string_view row = absl::StripAsciiWhitespace(lines_[k].text);
      if (row.empty()) break;
      if (std::all_of(row.begin(), row.end(),
                      [](char c) { return c == '|' || c == '-' || c == ':' || c == ' '; })) {
        continue;
      }
      const std::vector<std::string> values = split(lines_[k].text);
      if (values.size() + 1 < columns || values.size() > columns + 1) break;
      ++rows;
      for (size_t c = 0; c < std::min(values.size(), columns); ++c) {
        (*counts)[c] += pred(values[c]) ? 1 : 0;
      }
    }
    return rows;
  }

  // The column whose cells open with a side, in every row but one at most
  // and two rows at least; -1 for none.
  template <typename Split>
  int SideColumnByContent(size_t i, const Split& split, size_t columns) const {
    std::vector<int> sided(columns, 0);
    const int rows = CountCells(i, split, columns, &sided, [](const std::string& cell) {
      // A side and a position at most ("left, 3rd (last)"); "Left side,
      // first room: Dispatch Office" holds the name too.
      const std::string bare = WithoutBrackets(cell);
      return std::count(bare.begin(), bare.end(), ' ') <= 2 &&
             bare.find(':') == std::string::npos && !SideOfCell(cell).empty();
    });
    for (size_t c = 0; c < columns; ++c) {
      if (sided[c] >= 2 && sided[c] >= rows - 1) return static_cast<int>(c);
    }
    return -1;
  }

  // "3", "3rd", "#3", "No. 3": the number a position cell gives; -1 for
  // none.
  static int LeadingNumber(absl::string_view cell) {
    size_t d = 0;
    while (d < cell.size() && !absl::ascii_isdigit(static_cast<unsigned char>(cell[d]))) {
      if (absl::ascii_isalpha(static_cast<unsigned char>(cell[d])) && d >= 3) return -1;
      ++d;
    }
    size_t e = d;
    while (e < cell.size() && e - d < 4 && absl::ascii_isdigit(static_cast<unsigned char>(cell[e]))) ++e;
    int n = -1;
    if (e == d || !absl::SimpleAtoi(cell.substr(d, e - d), &n)) return -1;
    return n;
  }

  // Whether a cell's words can name a room: a word of three letters or
  // more, and not a clause ("Kestrel Room", "Room 1.14"; not "31", "L",
  // "1st", "yes").
  static bool NameLikeCell(const std::string& cell) {
    std::vector<std::string> notes;
    const std::string name = NameAndNotes(cell, &notes);
    bool word = false;
    size_t run = 0;
    for (char c : name) {
      run = absl::ascii_isalpha(static_cast<unsigned char>(c)) ? run + 1 : 0;
      word |= run >= 3;
    }
    return word && NameLikelihood(name) >= kPlainWord;
  }

  // The column of the rows under header line `i` whose cells read as
  // rooms' names, when that is not the column the header calls the name;
  // -1 to keep the header's choice.
  template <typename Split>
  int NameColumnByContent(size_t i, const Split& split, const std::vector<std::string>& header,
                          const std::vector<Role>& roles) const {
    const size_t columns = header.size();
    std::vector<int> named(columns, 0);
    const int rows = CountCells(i, split, columns, &named, NameLikeCell);
    if (rows == 0) return -1;
    auto share = [&](size_t c) { return static_cast<double>(named[c]) / rows; };
    int header_name = -1;
    for (size_t c = 0; c < columns; ++c) {
      if (roles[c] == Role::kName) {
        header_name = static_cast<int>(c);
        break;
      }
    }
    if (header_name >= 0) {
      const std::string key = NormaliseKey(header[static_cast<size_t>(header_name)]);
      const bool said = key == "room" || key == "name" || key == "room name" || key == "rooms";
      if (share(static_cast<size_t>(header_name)) >= (said ? 0.3 : 0.6)) return -1;
    }
    int best = -1;
    for (size_t c = 0; c < columns; ++c) {
      if (roles[c] != Role::kUnknown && roles[c] != Role::kName && roles[c] != Role::kIndex &&
          roles[c] != Role::kNotes) {
        continue;
      }
      if (static_cast<int>(c) == header_name) continue;
      if (share(c) >= 0.6 && (best < 0 || named[c] > named[static_cast<size_t>(best)])) {
        best = static_cast<int>(c);
      }
    }
    return best;
  }

  // Where the columns of an aligned header start: each label after a gap
  // of two spaces or more (or at the line's indent). Empty when the line
  // has fewer than two such columns.
  static std::vector<size_t> AlignedColumns(absl::string_view line) {
    std::vector<size_t> starts;
    size_t k = 0;
    while (k < line.size() && line[k] == ' ') ++k;
    if (k < line.size()) starts.push_back(k);
    while (k < line.size()) {
      size_t gap = k;
      while (gap < line.size() && line[gap] != ' ') ++gap;
      size_t next = gap;
      while (next < line.size() && line[next] == ' ') ++next;
      if (next >= line.size()) break;
      if (next - gap >= 2) starts.push_back(next);
      k = next;
    }
    if (starts.size() < 2) starts.clear();
    return starts;
  }

  // Every column start of `starts` falls on a space of `row` (or past its
  // end), or on the first letter of a word.
  static bool RowFitsColumns(absl::string_view row, const std::vector<size_t>& starts) {
    for (size_t c = 1; c < starts.size(); ++c) {
      const size_t at = starts[c];
      if (at >= row.size()) return true;
      if (row[at - 1] != ' ') return false;
    }
    return true;
  }

  static NoteRoom CellRoom(const std::string& cell, FloorNote* floor) {
    NoteRoom room;
    std::vector<std::string> notes;
    room.name = NameAndNotes(cell, &notes);
    const std::string lower = absl::AsciiStrToLower(room.name);
    if (lower.empty() || lower == "n/a" || lower == "none" || lower == "empty" ||
        std::all_of(lower.begin(), lower.end(), [](char c) { return c == '-' || c == '_'; }) ||
        lower == "\xe2\x80\x94" || lower == "\xe2\x80\x93") {
      room.name.clear();
      return room;
    }
    for (std::string& note : notes) floor->notes.emplace_back(room.name, std::move(note));
    return room;
  }

  // Lines of keys and values (YAML, "key = value", dotted paths), two or
  // more, at least one key about the floor.
  size_t TryKeyValues(size_t i) {
    std::vector<std::pair<size_t, KeyValue>> kvs;
    size_t k = i;
    bool structural = false, sections = false;
    for (; k < lines_.size(); ++k) {
      absl::string_view t = absl::StripAsciiWhitespace(lines_[k].text);
      if (t.empty()) {
        // Blank lines between the sections of one file.
        size_t next = k + 1;
        while (next < lines_.size() && absl::StripAsciiWhitespace(lines_[next].text).empty()) ++next;
        if (sections && next < lines_.size() && ParseKeyValue(lines_[next].text).has_value()) {
          k = next - 1;
          continue;
        }
        break;
      }
      // Whole comment lines inside the data.
      if (absl::StartsWith(t, "#") || absl::StartsWith(t, "//")) {
        if (kvs.empty()) break;
        continue;
      }
      std::optional<KeyValue> kv = ParseKeyValue(lines_[k].text);
      if (!kv.has_value()) break;
      // A value that is a sentence is prose ("Note: the pen is on the desk").
      if (!kv->dash && kv->has_value && std::count(kv->value.begin(), kv->value.end(), ' ') > 8) break;
      structural |= !kv->key.empty() && IsStructuralKey(kv->key);
      sections |= kv->section != 0;
      kvs.emplace_back(k, *kv);
    }
    if (kvs.size() < 2 || !structural) return 0;
    // Flat "key: value" lines are prose the reader reads as they are
    // ("Left: the kitchen, the lab", "Alias: room A is the den"); data has
    // paths, keyed list items or nesting.
    bool data = sections;
    for (const auto& [line, kv] : kvs) {
      // "[x] Door L-1: ..." is a checklist's line, not a path.
      const bool checkbox = kv.key.size() >= 3 && kv.key[0] == '[' &&
                            (kv.key[2] == ']' || (kv.key[1] == ']'));
      if (checkbox) continue;
      data |= kv.key.find_first_of(".[") != std::string::npos;
      data |= kv.dash && !kv.key.empty();
      data |= lines_[line].indent > lines_[kvs.front().first].indent && !kv.dash;
    }
    if (!data) return 0;
    // Into a tree: indentation nests, "- " starts a list item.
    Node root;
    struct Frame {
      int indent;
      Node* node;
    };
    std::vector<Frame> stack = {{-1, &root}};
    for (const auto& [line, kv] : kvs) {
      if (kv.section != 0) {
        // The keys that follow are the section's.
        Node* node = &root;
        for (absl::string_view part : absl::StrSplit(kv.key, '.', absl::SkipEmpty())) {
          node = node->Field(std::string(absl::StripAsciiWhitespace(part)));
        }
        if (kv.section == 2) {
          node->items.emplace_back();
          node = &node->items.back();
        }
        stack = {{-1, node}};
        continue;
      }
      const int indent = lines_[line].indent;
      while (stack.size() > 1 && stack.back().indent >= indent) stack.pop_back();
      Node* parent = stack.back().node;
      if (kv.dash) {
        // A list item of the parent.
        parent->items.emplace_back();
        Node* item = &parent->items.back();
        if (kv.key.empty()) {
          item->scalar = kv.value;
          item->has_scalar = true;
        } else {
          Node* field = item->Field(kv.key);
          if (kv.has_value) {
            field->scalar = Trim(kv.value);
            field->has_scalar = true;
          }
          stack.push_back({indent, item});
          if (!kv.has_value) stack.push_back({indent + 1, field});
        }
        continue;
      }
      const bool path = kv.key.find_first_of(".[") != std::string::npos;
      if (path) {
        SetPath(parent, kv.key, Trim(kv.value));
        continue;
      }
      Node* field = parent->Field(kv.key);
      if (kv.has_value) {
        // "left: [A, B]" on one line.
        if (!kv.value.empty() && (kv.value[0] == '[' || kv.value[0] == '{')) {
          if (std::optional<Node> n = ParseJson(kv.value)) {
            *field = *n;
            continue;
          }
        }
        field->scalar = Trim(kv.value);
        field->has_scalar = true;
      } else {
        stack.push_back({indent, field});
      }
    }
    FloorNote floor;
    ReadFloor(root, &floor);
    if (!floor.any) return 0;
    Write(Render(floor), lines_[i].begin);
    return k - i;
  }

  // "alias("the fishtank", "the aquarium")", "size("X") = 5m x 5m",
  // "place(obj="...", where="...", room="...")".
  size_t TryCalls(size_t i) {
    absl::string_view t = absl::StripAsciiWhitespace(StripComment(lines_[i].text));
    const size_t open = t.find('(');
    const size_t close = t.rfind(')');
    if (open == absl::string_view::npos || close == absl::string_view::npos || close < open ||
        open == 0 || open > 24) {
      return 0;
    }
    const std::string function = NormaliseKey(t.substr(0, open));
    if (function.find(' ') != std::string::npos) return 0;
    std::vector<std::string> args;
    std::vector<std::pair<std::string, std::string>> named;
    bool in_quote = false;
    std::string current;
    auto flush = [&]() {
      std::string a = std::string(absl::StripAsciiWhitespace(current));
      current.clear();
      if (a.empty()) return;
      const size_t eq = a.find('=');
      if (eq != std::string::npos && a.find('"') > eq) {
        named.emplace_back(NormaliseKey(a.substr(0, eq)), Trim(a.substr(eq + 1)));
      } else {
        args.push_back(Trim(a));
      }
    };
    for (size_t c = open + 1; c < close; ++c) {
      if (t[c] == '"') in_quote = !in_quote;
      if (t[c] == ',' && !in_quote) {
        flush();
        continue;
      }
      current += t[c];
    }
    flush();
    std::string after(absl::StripAsciiWhitespace(t.substr(close + 1)));
    // "Contents (left side, nearest first): 1. ...": a heading with a
    // remark in brackets, not a call (a call ends the line, or "= value").
    if (!after.empty() && after[0] != '=' && after[0] != ';') return 0;
    if (!after.empty() && after[0] == '=') after = Trim(after.substr(1));
    const Role role = MeaningOf(function).role;
    const auto quote = [](const std::string& s) { return absl::StrCat("\"", s, "\""); };
    std::string sentence;
    if (role == Role::kAlias && args.size() >= 2) {
      sentence = absl::StrCat(quote(args[0]), " is also known as ", quote(args[1]), ".");
    } else if (role == Role::kSize && !args.empty()) {
      sentence = absl::StrCat(quote(args[0]), " is ", args.size() > 1 ? args[1] : after, ".");
    } else if (function == "place" || function == "put" || role == Role::kObject) {
      NoteObject o;
      for (const auto& [key, value] : named) {
        const Role r = MeaningOf(key).role;
        if (r == Role::kObject || key == "name") o.what = value;
        if (r == Role::kSupport) o.support = value;
        if (r == Role::kObjectRoom || key == "room" || key == "place") o.room = value;
      }
      if (o.what.empty() && !args.empty()) o.what = args[0];
      if (o.what.empty()) return 0;
      FloorNote floor;
      floor.objects.push_back(o);
      sentence = Render(floor);
    } else {
      return 0;
    }
    Write(sentence, lines_[i].begin);
    return 1;
  }

  absl::string_view message_;
  std::vector<Line> lines_;
  std::set<std::string> lisp_rooms_;  // rooms Lisp forms named so far
  Normalized out_;
  bool changed_ = false;
};

}  // namespace

// ---------------------------------------------------------------------------
// Markup pasted from a document: LaTeX lists and HTML. Its commands and
// tags are dropped (list items start lines with "- ", headings and blocks
// end lines); the words are kept, each byte traced to the message.

class MarkupStripper {
 public:
  explicit MarkupStripper(absl::string_view message) : in_(message) {}

  Normalized Run() {
    const bool latex = absl::StrContains(in_, "\\item") || absl::StrContains(in_, "\\begin{") ||
                       absl::StrContains(in_, "\\section");
    const bool html = HasHtml();
    std::vector<Cut> cuts;
    for (const auto& [begin, end] : SpeakerLabels()) cuts.push_back({begin, end, ""});
    for (const Cut& cut : NestedRemarks()) cuts.push_back(cut);
    for (const Cut& cut : SongLines()) cuts.push_back(cut);
    for (const Cut& cut : SequenceLabels()) cuts.push_back(cut);
    for (const Cut& cut : SideFractions()) cuts.push_back(cut);
    if (!latex && !html && cuts.empty()) return out_;
    std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.begin < b.begin; });
    size_t i = 0;
    size_t next_cut = 0;
    while (i < in_.size()) {
      const char c = in_[i];
      while (next_cut < cuts.size() && cuts[next_cut].begin < i) ++next_cut;  // overlapped
      if (next_cut < cuts.size() && i == cuts[next_cut].begin) {
        Emit(cuts[next_cut].with, static_cast<int>(i));
        i = cuts[next_cut++].end;
      } else if (latex && c == '\\') {
        i = LatexCommand(i);
      } else if (latex && (c == '$' || c == '{' || c == '}')) {
        ++i;
      } else if (latex && c == '~') {
        Emit(' ', static_cast<int>(i++));
      } else if (latex && c == '%' && (i == 0 || in_[i - 1] == '\n')) {
        ++i;  // a comment line: its words are the writer's, read as prose
      } else if (html && c == '<') {
        i = HtmlTag(i);
      } else if (html && c == '&') {
        i = HtmlEntity(i);
      } else {
        Emit(c, static_cast<int>(i++));
      }
    }
    out_.changed = true;
    return out_;
  }

 private:
  struct Cut {
    size_t begin, end;  // bytes of the message
    std::string with;   // what stands for them
  };

  // A song's or a poem's parts: labels on their own lines ("Verse 2",
  // "(Chorus)", "Refrain") and a refrain's lines, said again and again
  // ("Early in the morning!"), tell no room.
  std::vector<Cut> SongLines() const {
    struct Line {
      size_t begin, end;
      std::string key;
    };
    std::vector<Line> lines;
    absl::flat_hash_map<std::string, int> seen;
    for (const auto& line : Lines(in_)) {
      const std::string lower = absl::AsciiStrToLower(absl::StripAsciiWhitespace(line.text));
      const size_t begin = static_cast<size_t>(line.begin);
      lines.push_back({begin, begin + line.text.size(), lower});
      if (!lower.empty()) ++seen[lower];
    }
    auto label = [](absl::string_view t) {
      t = absl::StripPrefix(t, "(");
      for (absl::string_view word : {"verse", "chorus", "refrain", "stanza"}) {
        if (!absl::StartsWith(t, word)) continue;
        absl::string_view rest = absl::StripAsciiWhitespace(t.substr(word.size()));
        rest = absl::StripSuffix(rest, ")");
        rest = absl::StripSuffix(rest, ":");
        // "Verse 1", "(Chorus)", "(Chorus, loud, then ...)".
        return rest.empty() || std::all_of(rest.begin(), rest.end(), ::isdigit) ||
               (t.size() > word.size() && (t[word.size()] == ',' || t[word.size()] == ')'));
      }
      return false;
    };
    std::vector<Cut> cuts;
    for (const Line& l : lines) {
      const int words = 1 + static_cast<int>(std::count(l.key.begin(), l.key.end(), ' '));
      const bool refrain = seen[l.key] >= 3 && words >= 3 &&
                           std::none_of(l.key.begin(), l.key.end(), ::isdigit);
      if (!l.key.empty() && (label(l.key) || refrain)) cuts.push_back({l.begin, l.end, ""});
    }
    return cuts;
  }

  // Nested bullets ("- Studio Alpha" over "  - podcast booth + green
  // screen"): a leaf under a room's line is a remark on that room, so it
  // joins the room's line after a dash, where the reader takes remarks.
  // Leaves under a side's heading ("- Left side" over "  - Studio Alpha")
  // are the rooms themselves and stay.
  std::vector<Cut> NestedRemarks() const {
    struct Line {
      size_t begin, content;
      int indent;
      bool bullet, side, colon;  // a bullet's line; a side's heading; ends in ':'
    };
    std::vector<Line> lines;
    for (const auto& line : Lines(in_)) {
      const absl::string_view text = line.text;
      const size_t at = static_cast<size_t>(line.begin);
      Line l{at, at, line.indent, false, false, false};
      size_t k = static_cast<size_t>(line.indent);
      if (k + 1 < text.size() && (text[k] == '-' || text[k] == '*' || text[k] == '+') &&
          text[k + 1] == ' ') {
        l.bullet = true;
        k += 2;
        while (k < text.size() && text[k] == ' ') ++k;
      }
      l.content = at + k;
      const std::string lower = absl::AsciiStrToLower(absl::StripAsciiWhitespace(text.substr(k)));
      std::string words;
      for (char ch : lower.substr(0, 40)) words += absl::ascii_isalpha(static_cast<unsigned char>(ch)) ? ch : ' ';
      const std::vector<absl::string_view> first = absl::StrSplit(words, ' ', absl::SkipEmpty());
      for (size_t w = 0; w < first.size() && w < 3; ++w) {
        for (absl::string_view side : {"left", "right", "port", "starboard", "lhs", "rhs"}) {
          l.side |= first[w] == side;
        }
      }
      l.colon = !lower.empty() && lower.back() == ':';
      lines.push_back(l);
    }
    std::vector<Cut> cuts;
    for (size_t n = 1; n < lines.size(); ++n) {
      const Line& l = lines[n];
      if (!l.bullet) continue;
      // A leaf: the next line is no deeper bullet.
      if (n + 1 < lines.size() && lines[n + 1].bullet && lines[n + 1].indent > l.indent) continue;
      // Its parent: the bullet above with less indent, within the block.
      size_t parent = n;
      for (size_t b = n; b-- > 0;) {
        if (!lines[b].bullet) break;  // so does a blank line
        if (lines[b].indent < l.indent) {
          parent = b;
          break;
        }
      }
      if (parent == n || lines[parent].side || lines[parent].colon) continue;
      // The line break before this leaf, and its indent and bullet, become
      // " - ".
      if (l.begin == 0) continue;
      cuts.push_back({l.begin - 1, l.content, " - "});
    }
    return cuts;
  }

  // "Left 1/2", "Right 3/5": the door's place of the side's count; the
  // count goes ("Left 1" is read as the first on the left).
  std::vector<Cut> SideFractions() const {
    std::vector<Cut> cuts;
    auto digits_at = [&](size_t at, int* value) {
      size_t e = at;
      while (e < in_.size() && e - at < 3 && absl::ascii_isdigit(static_cast<unsigned char>(in_[e]))) ++e;
      if (e == at || !absl::SimpleAtoi(in_.substr(at, e - at), value)) return at;
      return e;
    };
    for (size_t i = 0; i + 4 < in_.size() && cuts.size() < 10000; ++i) {
      if (i > 0 && absl::ascii_isalpha(static_cast<unsigned char>(in_[i - 1]))) continue;
      size_t w = i;
      while (w < in_.size() && absl::ascii_isalpha(static_cast<unsigned char>(in_[w]))) ++w;
      if (w == i) continue;
      const std::string word = absl::AsciiStrToLower(in_.substr(i, w - i));
      if (word != "left" && word != "right" && word != "l" && word != "r" && word != "lhs" &&
          word != "rhs") {
        i = w;
        continue;
      }
      size_t at = w;
      while (at < in_.size() && in_[at] == ' ') ++at;
      int n = 0, m = 0;
      const size_t slash = digits_at(at, &n);
      if (slash == at || slash >= in_.size() || in_[slash] != '/') continue;
      const size_t end = digits_at(slash + 1, &m);
      if (end == slash + 1 || n < 1 || n > m || m > 30) continue;
      if (end < in_.size() && (in_[end] == '/' || absl::ascii_isalnum(static_cast<unsigned char>(in_[end])))) {
        continue;  // "14/10/2024", a date
      }
      cuts.push_back({slash, end, ""});
      i = end;
    }
    return cuts;
  }

  // Lines opened by labels of a sequence with no stop after them ("1
  // Sauna", "2 UPS Room"; "L-a  Wellbeing Room", "L-b  Library Lounge"):
  // the labels number a list, like "1." and "2.", and are no part of the
  // names. Two lines or more, counting up from 1 (or "a") with one prefix.
  std::vector<Cut> SequenceLabels() const {
    struct Label {
      size_t begin, end;
      std::string prefix;  // "L-", "" ; with the kind: '1' numbers, 'a' letters
      int value;
    };
    auto parse = [](absl::string_view token, Label* label) {
      if (token.empty() || token.size() > 6) return false;
      // "6.2", "6.4": a document's section numbers, one section's items
      // (the minor number goes up, not always by one).
      const size_t dot = token.find('.');
      if (dot != absl::string_view::npos && dot > 0 && dot + 1 < token.size() &&
          dot <= 2 && token.size() - dot - 1 <= 2 &&
          std::all_of(token.begin(), token.end(),
                      [](char c) { return c == '.' || absl::ascii_isdigit(static_cast<unsigned char>(c)); }) &&
          std::count(token.begin(), token.end(), '.') == 1) {
        label->prefix = absl::StrCat("section ", token.substr(0, dot));
        return absl::SimpleAtoi(token.substr(dot + 1), &label->value);
      }
      size_t p = 0;
      while (p < token.size() && absl::ascii_isalpha(static_cast<unsigned char>(token[p]))) ++p;
      std::string prefix(token.substr(0, p));
      absl::string_view rest = token.substr(p);
      if (!rest.empty() && (rest[0] == '-' || rest[0] == '.') && p > 0) {
        prefix += rest[0];
        rest.remove_prefix(1);
      }
      if (!rest.empty() && std::all_of(rest.begin(), rest.end(), [](char c) {
            return absl::ascii_isdigit(static_cast<unsigned char>(c));
          })) {
        if (rest.size() > 2 || p > 3) return false;
        label->prefix = prefix + "#";
        return absl::SimpleAtoi(rest, &label->value);
      }
      // "a", "L-a", "Rb": one letter after the prefix (a prefix of one
      // letter and a separator, or none).
      if (rest.empty() && p == 1) {
        label->prefix = "@";
        label->value = absl::ascii_tolower(static_cast<unsigned char>(token[0])) - 'a' + 1;
        return true;
      }
      if (rest.size() == 1 && absl::ascii_islower(static_cast<unsigned char>(rest[0])) &&
          prefix.size() == 2 && !absl::ascii_isalpha(static_cast<unsigned char>(prefix[1]))) {
        label->prefix = prefix + "@";
        label->value = rest[0] - 'a' + 1;
        return true;
      }
      return false;
    };
    // "L-a", "L-b" then "R-a" alone: a run of one label counts when a run of
    // the same shape but another side's letter has two or more.
    auto side_of = [](const std::string& prefix) {
      std::string side = absl::AsciiStrToLower(prefix);
      while (!side.empty() && !absl::ascii_isalpha(static_cast<unsigned char>(side.back()))) {
        side.pop_back();
      }
      return side == "l" || side == "lh" ? 'l' : side == "r" || side == "rh" ? 'r' : 0;
    };
    auto shape = [](const std::string& prefix) {
      std::string out;
      for (char c : prefix) out += absl::ascii_isalpha(static_cast<unsigned char>(c)) ? 'x' : c;
      return out;
    };
    std::vector<std::vector<Label>> runs;
    std::vector<Label> run;
    auto commit = [&] {
      if (!run.empty()) runs.push_back(std::move(run));
      run.clear();
    };
    // Lines of a transcript are read after the speaker's label.
    const std::vector<std::pair<size_t, size_t>> speakers = SpeakerLabels();
    size_t speaker = 0;
    for (const auto& line : Lines(in_)) {
      if (runs.size() >= 10000) break;
      const absl::string_view text = line.text;
      size_t at = 0;
      while (speaker < speakers.size() && speakers[speaker].first < static_cast<size_t>(line.begin)) {
        ++speaker;
      }
      if (speaker < speakers.size() &&
          speakers[speaker].first < static_cast<size_t>(line.begin) + text.size()) {
        at = speakers[speaker].second - static_cast<size_t>(line.begin);
      }
      while (at < text.size() && text[at] == ' ') ++at;
      const size_t space = text.find(' ', at);
      if (space == absl::string_view::npos) continue;
      size_t next = space;
      while (next < text.size() && text[next] == ' ') ++next;
      if (next >= text.size()) continue;
      const unsigned char first = static_cast<unsigned char>(text[next]);
      Label label;
      if (!(absl::ascii_isupper(first) || first == '"') ||
          !parse(text.substr(at, space - at), &label)) {
        continue;
      }
      label.begin = static_cast<size_t>(line.begin) + at;
      label.end = static_cast<size_t>(line.begin) + space;
      const bool section = absl::StartsWith(label.prefix, "section ");
      if (!run.empty() && run.back().prefix == label.prefix &&
          (run.back().value + 1 == label.value || (section && run.back().value < label.value))) {
        run.push_back(label);
      } else {
        commit();
        if (label.value == 1 || section) run.push_back(label);
      }
    }
    commit();
    std::set<std::string> counted;
    for (const auto& r : runs) {
      if (r.size() >= 2 && side_of(r[0].prefix) != 0) counted.insert(shape(r[0].prefix));
    }
    std::vector<Cut> cuts;
    for (const auto& r : runs) {
      const char side = side_of(r[0].prefix);
      if (r.size() < 2 && !(side != 0 && counted.count(shape(r[0].prefix)))) continue;
      for (const Label& l : r) {
        // "L-a", "R2": the side's letter stays, as a key of the list.
        const char* key = side == 'l' ? "Left " : side == 'r' ? "Right " : "";
        // A section's number says nothing of the door's: the line is a
        // list's item.
        if (absl::StartsWith(l.prefix, "section ")) {
          cuts.push_back({l.begin, l.end, "-"});
          continue;
        }
        cuts.push_back({l.begin, l.end, absl::StrCat(key, l.value, *key ? ":" : ".")});
      }
    }
    return cuts;
  }

  // A transcript ("[09:14] Sam: then the lab", "DISPATCH: Second left,
  // ..."): a speaker's label that opens two lines or more says who speaks,
  // not what was said; so do numbered labels ("Clue 4: Fourth to port is
  // ..."). Timestamps go too. The spans to drop, in order.
  std::vector<std::pair<size_t, size_t>> SpeakerLabels() const {
    struct Label {
      size_t begin, stamp_end, end;
      std::string key;
    };
    std::vector<Label> labels;
    absl::flat_hash_map<std::string, int> counts;
    int stamps = 0;
    for (const auto& message_line : Lines(in_)) {
      if (labels.size() >= 10000) break;
      const absl::string_view text = message_line.text;
      const size_t line = static_cast<size_t>(message_line.begin);
      size_t at = 0;
      while (at < text.size() && text[at] == ' ') ++at;
      // "[09:14]", "09:14", "(10:02 am)"
      size_t stamp_end = at;
      if (at < text.size() && (text[at] == '[' || text[at] == '(')) {
        const size_t close = text.find(text[at] == '[' ? ']' : ')', at);
        if (close != absl::string_view::npos && close - at <= 24 &&
            absl::StrContains(text.substr(at, close - at), ':') &&
            absl::ascii_isdigit(static_cast<unsigned char>(text[at + 1]))) {
          stamp_end = close + 1;
        }
      } else {
        size_t d = at;
        while (d < text.size() && (absl::ascii_isdigit(static_cast<unsigned char>(text[d])) || text[d] == ':')) ++d;
        if (d - at >= 4 && d < text.size() && text[d] == ' ' && text.substr(at, d - at).find(':') != absl::string_view::npos) {
          stamp_end = d;
        }
      }
      size_t label_begin = stamp_end;
      while (label_begin < text.size() && text[label_begin] == ' ') ++label_begin;
      const size_t colon = text.find(':', label_begin);
      std::string key;
      size_t label_end = stamp_end;
      // A chat log's nick: "<tuomas> ok robot layout".
      if (label_begin < text.size() && text[label_begin] == '<') {
        const size_t close = text.find('>', label_begin);
        if (close != absl::string_view::npos && close - label_begin >= 2 && close - label_begin <= 24 &&
            close + 1 < text.size() && text[close + 1] == ' ' &&
            std::all_of(text.begin() + label_begin + 1, text.begin() + close, [](char c) {
              return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                     c == '.' || c == '@' || c == '|';
            })) {
          key = absl::AsciiStrToLower(text.substr(label_begin, close + 1 - label_begin));
          label_end = close + 2;
        }
      }
      if (key.empty() && colon != absl::string_view::npos && colon > label_begin && colon - label_begin <= 24 &&
          colon + 1 < text.size() && text[colon + 1] == ' ') {
        const absl::string_view label = text.substr(label_begin, colon - label_begin);
        const bool word_like = std::all_of(label.begin(), label.end(), [](char c) {
          return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == ' ' || c == '-' ||
                 c == '.' || c == '\'' || c == '_' || c == '(' || c == ')';
        });
        const int words = 1 + static_cast<int>(std::count(label.begin(), label.end(), ' '));
        // Not a key of a note ("Left: ...", "Aliases: ..."), nor "Q:".
        if (word_like && words <= 4 && label.size() >= 2 &&
            MeaningOf(label).role == Role::kUnknown) {
          // "Clue 4:", "Stop 2:": numbered labels count as one.
          for (char ch : label) key += absl::ascii_isdigit(static_cast<unsigned char>(ch)) ? '#' : absl::ascii_tolower(static_cast<unsigned char>(ch));
          label_end = colon + 2;
        }
      }
      if (stamp_end > at) ++stamps;
      if (stamp_end > at || !key.empty()) {
        labels.push_back({line + at, line + stamp_end, line + label_end, key});
        if (!key.empty()) ++counts[key];
      }
    }
    std::vector<std::pair<size_t, size_t>> spans;
    for (const Label& l : labels) {
      const bool speaker = !l.key.empty() && counts[l.key] >= 2;
      if (stamps >= 2 || speaker) {
        // A stamp without a repeated speaker drops the stamp alone.
        const size_t end = speaker ? l.end : l.stamp_end;
        if (end > l.begin) spans.emplace_back(l.begin, end);
      }
    }
    return spans;
  }
  bool HasHtml() const {
    for (absl::string_view tag : {"<li", "<dt", "<dd", "<td", "<tr", "<p>", "<ul", "<ol", "<dl",
                                  "<br", "<h1", "<h2", "<h3", "<div", "<table", "<span"}) {
      if (absl::StrContains(in_, tag)) return true;
    }
    return false;
  }
  void Emit(char c, int origin) {
    out_.text += c;
    out_.origin.push_back(origin);
  }
  void Emit(absl::string_view text, int origin) {
    for (char c : text) Emit(c, origin);
  }
  // "\item", "\section*{", "\times", "\,": returns the index after it.
  size_t LatexCommand(size_t i) {
    size_t j = i + 1;
    while (j < in_.size() && std::isalpha(static_cast<unsigned char>(in_[j]))) ++j;
    const absl::string_view name = in_.substr(i + 1, j - i - 1);
    const int at = static_cast<int>(i);
    if (name.empty()) {
      // "\," "\ " "\;": a space; "\%" "\&" "\_": the character.
      if (j < in_.size() && (in_[j] == '%' || in_[j] == '&' || in_[j] == '_' || in_[j] == '#')) {
        Emit(in_[j], at);
      } else {
        Emit(' ', at);
      }
      return std::min(j + 1, in_.size());
    }
    if (j < in_.size() && in_[j] == '*') ++j;
    if (name == "item") {
      Emit("\n- ", at);
    } else if (name == "begin" || name == "end") {
      // "\begin{enumerate}": the environment's name is no text.
      const size_t close = in_.find('}', j);
      j = close == absl::string_view::npos ? j : close + 1;
      Emit('\n', at);
    } else if (name == "times") {
      Emit(" x ", at);
    } else if (name == "section" || name == "subsection" || name == "paragraph" ||
               name == "chapter" || name == "caption") {
      Emit('\n', at);
    } else if (name == "newline" || name == "par") {
      Emit('\n', at);
    }
    return j;
  }
  size_t HtmlTag(size_t i) {
    const size_t close = in_.find('>', i);
    if (close == absl::string_view::npos || close - i > 200) {
      Emit('<', static_cast<int>(i));
      return i + 1;
    }
    absl::string_view tag = in_.substr(i + 1, close - i - 1);
    const bool end_tag = absl::StartsWith(tag, "/");
    if (end_tag) tag.remove_prefix(1);
    size_t n = 0;
    while (n < tag.size() && std::isalnum(static_cast<unsigned char>(tag[n]))) ++n;
    const std::string name = absl::AsciiStrToLower(tag.substr(0, n));
    const int at = static_cast<int>(i);
    if (!end_tag && name == "li") {
      Emit("\n- ", at);
    } else if (end_tag && name == "dt") {
      Emit(": ", at);
    } else if (name == "td" || name == "th") {
      Emit(end_tag ? " " : " | ", at);
    } else if (name == "dt" || name == "dd" || name == "tr" || name == "p" || name == "br" ||
               name == "div" || name == "ul" || name == "ol" || name == "dl" || name == "li" ||
               name == "table" || (name.size() == 2 && name[0] == 'h' && std::isdigit(static_cast<unsigned char>(name[1])))) {
      Emit('\n', at);
    } else {
      Emit(' ', at);  // other tags ("<b>", "<span class=...>") separate words at most
    }
    return close + 1;
  }
  size_t HtmlEntity(size_t i) {
    static const std::pair<absl::string_view, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&nbsp;", ' '}, {"&quot;", '"'},
        {"&#39;", '\''}, {"&apos;", '\''}};
    for (const auto& [entity, c] : kEntities) {
      if (in_.substr(i, entity.size()) == entity) {
        Emit(c, static_cast<int>(i));
        return i + entity.size();
      }
    }
    Emit('&', static_cast<int>(i));
    return i + 1;
  }

  absl::string_view in_;
  Normalized out_;
};

Normalized NormalizeNotation(absl::string_view message) {
  const Normalized markup = MarkupStripper(message).Run();
  const absl::string_view text = markup.changed ? absl::string_view(markup.text) : message;
  Normalized normalized = Normaliser(text).Run();
  if (!normalized.changed) {
    normalized.text = std::string(text);
    normalized.origin.clear();
  } else if (!normalized.text.empty() && normalized.text.back() == '\n' &&
             (text.empty() || text.back() != '\n')) {
    normalized.text.pop_back();
    normalized.origin.pop_back();
  }
  if (markup.changed) {
    // Origins of the notation's text are bytes of the stripped text.
    if (normalized.origin.empty()) {
      normalized.origin = markup.origin;
    } else {
      // (A line's end maps to the byte after it, which may be the end.)
      const size_t stripped = markup.origin.size();
      for (int& o : normalized.origin) {
        if (o < 0) continue;
        o = static_cast<size_t>(o) < stripped ? markup.origin[static_cast<size_t>(o)]
                                              : static_cast<int>(message.size());
      }
    }
    normalized.changed = true;
  }
  return normalized;
}

}  // namespace hyselam::language
