#include "server/objects/object_map.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "server/common/text.h"
#include "server/common/time_util.h"

namespace hyselam::objects {
namespace {

std::string Singular(std::string word) {
  if (word.size() > 4 && absl::EndsWith(word, "ies")) return word.substr(0, word.size() - 3) + "y";
  if (word.size() > 4 && (absl::EndsWith(word, "ches") || absl::EndsWith(word, "shes") ||
                          absl::EndsWith(word, "xes"))) {
    return word.substr(0, word.size() - 2);
  }
  if (word.size() > 3 && absl::EndsWith(word, "s") && !absl::EndsWith(word, "ss")) {
    return word.substr(0, word.size() - 1);
  }
  return word;
}

std::string Key(absl::string_view word) { return NameKey(word); }

v1::GenericObject Entry(const char* type, std::vector<const char*> synonyms,
                        std::vector<const char*> categories) {
  v1::GenericObject entry;
  entry.set_type(type);
  for (const char* s : synonyms) entry.add_synonyms(s);
  for (const char* c : categories) entry.add_categories(c);
  entry.set_learned(true);
  return entry;
}

bool IsSupport(v1::RelationWord word) {
  switch (word) {
    case v1::RELATION_AT:
    case v1::RELATION_ON:
    case v1::RELATION_OVER:
    case v1::RELATION_IN:
    case v1::RELATION_INSIDE:
    case v1::RELATION_TOP:
    case v1::RELATION_UNDER:
      return true;
    default:
      return false;
  }
}

// Things that stay where they are.
bool Fixed(const std::string& type) {
  static const std::set<std::string> kFixed = {
      "table", "desk", "shelf", "cabinet", "fridge", "sink", "counter", "wardrobe", "bed",
      "sofa", "whiteboard", "window", "door", "oven", "stove", "bathtub", "toilet",
      "bookcase", "cupboard", "dishwasher", "radiator", "wall", "printer"};
  return kFixed.count(type) > 0;
}

std::string PlaceText(const v1::Place& place) { return map::PlaceInWords(place); }

}  // namespace

Dictionary::Dictionary(std::vector<v1::GenericObject> entries) : entries_(std::move(entries)) {
  for (size_t i = 0; i < entries_.size(); ++i) {
    by_word_[Key(entries_[i].type())] = i;
    by_word_[Key(Singular(absl::AsciiStrToLower(entries_[i].type())))] = i;
    for (const std::string& synonym : entries_[i].synonyms()) {
      by_word_.emplace(Key(synonym), i);
      by_word_.emplace(Key(Singular(absl::AsciiStrToLower(synonym))), i);
    }
    for (const std::string& category : entries_[i].categories()) {
      by_category_[Key(category)].push_back(entries_[i].type());
      by_category_[Key(Singular(absl::AsciiStrToLower(category)))].push_back(entries_[i].type());
    }
  }
}

std::vector<v1::GenericObject> Dictionary::Builtin() {
  return {
      Entry("computer", {"PC", "desktop", "workstation", "desktop computer"}, {"electronics"}),
      Entry("laptop", {"notebook computer", "macbook"}, {"computer", "electronics"}),
      Entry("monitor", {"screen", "display", "PC monitor", "computer screen"}, {"electronics"}),
      Entry("keyboard", {}, {"electronics"}),
      Entry("mouse", {"computer mouse"}, {"electronics"}),
      Entry("printer", {"printing machine", "3D printer"}, {"electronics", "appliance"}),
      Entry("scanner", {}, {"electronics"}),
      Entry("projector", {"beamer"}, {"electronics"}),
      Entry("phone", {"telephone", "mobile", "smartphone", "cell phone", "mobile phone"},
            {"electronics"}),
      Entry("tv", {"television", "TV screen"}, {"electronics"}),
      Entry("lamp", {"light", "desk lamp", "light lamp"}, {"furniture"}),
      Entry("table", {"dining table", "coffee table"}, {"furniture"}),
      Entry("desk", {"writing desk"}, {"furniture"}),
      Entry("chair", {"stool", "seat", "armchair"}, {"furniture"}),
      Entry("sofa", {"couch", "settee"}, {"furniture"}),
      Entry("shelf", {"bookshelf", "shelves", "bookcase", "rack"}, {"furniture"}),
      Entry("cabinet", {"cupboard", "locker", "drawer unit"}, {"furniture"}),
      Entry("drawer", {}, {"furniture"}),
      Entry("bed", {}, {"furniture"}),
      Entry("whiteboard", {"board", "blackboard"}, {"furniture"}),
      Entry("fridge", {"refrigerator", "freezer"}, {"appliance", "kitchen"}),
      Entry("microwave", {"microwave oven"}, {"appliance", "kitchen"}),
      Entry("coffee machine", {"coffee maker", "espresso machine"}, {"appliance", "kitchen"}),
      Entry("kettle", {}, {"appliance", "kitchen"}),
      Entry("toaster", {}, {"appliance", "kitchen"}),
      Entry("sink", {}, {"kitchen"}),
      Entry("mug", {"coffee mug"}, {"kitchenware", "tableware"}),
      Entry("cup", {"teacup"}, {"kitchenware", "tableware"}),
      Entry("glass", {"tumbler"}, {"kitchenware", "tableware"}),
      Entry("bottle", {"water bottle"}, {"kitchenware"}),
      Entry("plate", {"dish"}, {"kitchenware", "tableware"}),
      Entry("pen", {"ballpoint", "biro"}, {"office supplies", "stationery"}),
      Entry("pencil", {}, {"office supplies", "stationery"}),
      Entry("stapler", {}, {"office supplies", "stationery"}),
      Entry("scissors", {}, {"office supplies", "stationery"}),
      Entry("notebook", {"notepad", "exercise book"}, {"office supplies", "stationery"}),
      Entry("book", {"novel", "manual"}, {"books"}),
      Entry("paper", {"papers", "document", "documents"}, {"office supplies"}),
      Entry("keys", {"key", "keyring"}, {"personal items"}),
      Entry("bag", {"backpack", "rucksack", "handbag"}, {"personal items"}),
      Entry("wallet", {"purse"}, {"personal items"}),
      Entry("box", {"carton", "crate"}, {"containers"}),
      Entry("bin", {"trash can", "wastebasket", "rubbish bin", "dustbin"}, {"containers"}),
      Entry("plant", {"flower", "cactus", "pot plant"}, {"plants"}),
      Entry("charger", {"charging station", "dock"}, {"electronics"}),
      Entry("robot arm", {"arm", "manipulator"}, {"robots"}),
  };
}

const v1::GenericObject* Dictionary::Find(absl::string_view word) const {
  auto it = by_word_.find(Key(word));
  if (it == by_word_.end()) it = by_word_.find(Key(Singular(absl::AsciiStrToLower(word))));
  return it == by_word_.end() ? nullptr : &entries_[it->second];
}

std::vector<std::string> Dictionary::TypesFor(absl::string_view word) const {
  std::vector<std::string> types;
  if (const v1::GenericObject* entry = Find(word)) types.push_back(entry->type());
  auto category = by_category_.find(Key(word));
  if (category == by_category_.end()) {
    category = by_category_.find(Key(Singular(absl::AsciiStrToLower(word))));
  }
  if (category != by_category_.end()) {
    for (const std::string& type : category->second) {
      if (std::find(types.begin(), types.end(), type) == types.end()) types.push_back(type);
    }
  }
  if (types.empty()) types.push_back(Singular(absl::AsciiStrToLower(std::string(word))));
  return types;
}

std::string TypeOf(const Dictionary& dictionary, const v1::ObjectFact& fact) {
  if (const v1::GenericObject* entry = dictionary.Find(fact.object())) return entry->type();
  if (const v1::GenericObject* entry = dictionary.Find(fact.type())) return entry->type();
  return Singular(absl::AsciiStrToLower(fact.type().empty() ? fact.object() : fact.type()));
}

std::string RelationText(v1::RelationWord word) {
  switch (word) {
    case v1::RELATION_ON: return "on";
    case v1::RELATION_OVER: return "over";
    case v1::RELATION_IN: return "in";
    case v1::RELATION_INSIDE: return "inside";
    case v1::RELATION_AT: return "in";
    case v1::RELATION_LEFT: return "to the left of";
    case v1::RELATION_RIGHT: return "to the right of";
    case v1::RELATION_TOP: return "on top of";
    case v1::RELATION_NEXT_TO: return "next to";
    case v1::RELATION_NEAR: return "near";
    case v1::RELATION_UNDER: return "under";
    case v1::RELATION_BEHIND: return "behind";
    case v1::RELATION_IN_FRONT_OF: return "in front of";
    default: return "with";
  }
}

v1::RelationWord SupportOf(const v1::ObjectInstance& object, std::string* target_id,
                           bool* is_place) {
  // The support relation first; otherwise any relation places it.
  for (int pass = 0; pass < 2; ++pass) {
    for (const v1::Relation& relation : object.relations()) {
      if (pass == 0 && !IsSupport(relation.word())) continue;
      *is_place = relation.target_case() == v1::Relation::kPlaceId;
      *target_id = *is_place ? relation.place_id() : relation.object_id();
      if (!target_id->empty()) return relation.word();
    }
  }
  target_id->clear();
  return v1::RELATION_WORD_UNSPECIFIED;
}

Location LocationOf(const map::MapSnapshot& snapshot, const v1::ObjectInstance& object) {
  Location location;
  location.object = &object;
  std::string sentence = "the " + object.name() + " is";
  const v1::ObjectInstance* current = &object;
  std::set<std::string> seen{object.id()};
  bool said = false;
  while (current != nullptr) {
    std::string target;
    bool is_place = false;
    const v1::RelationWord word = SupportOf(*current, &target, &is_place);
    if (target.empty()) break;
    v1::Relation relation;
    relation.set_word(word);
    if (is_place) relation.set_place_id(target);
    else relation.set_object_id(target);
    location.relations.push_back(relation);
    if (is_place) {
      location.place = snapshot.FindPlace(target);
      if (location.place != nullptr) {
        absl::StrAppend(&sentence, " in ", PlaceText(*location.place));
        said = true;
      }
      break;
    }
    const v1::ObjectInstance* next = snapshot.FindObject(target);
    if (next == nullptr || !seen.insert(target).second) break;
    absl::StrAppend(&sentence, " ", RelationText(word), " the ", next->name());
    said = true;
    location.chain.push_back(next);
    current = next;
  }
  location.sentence = said ? sentence : "I know of the " + object.name() + ", but not where it is";
  return location;
}

namespace {

// True when the words of `tail` (two or more, articles aside) end `name`.
bool EndsWithWords(absl::string_view name, absl::string_view tail) {
  std::vector<std::string> a = absl::StrSplit(absl::AsciiStrToLower(StripArticle(name)), ' ',
                                              absl::SkipEmpty());
  std::vector<std::string> b = absl::StrSplit(absl::AsciiStrToLower(StripArticle(tail)), ' ',
                                              absl::SkipEmpty());
  if (b.size() < 2 || b.size() > a.size()) return false;
  return std::equal(b.rbegin(), b.rend(), a.rbegin());
}

}  // namespace

std::vector<Location> Locate(const map::MapSnapshot& snapshot, const Dictionary& dictionary,
                             absl::string_view what) {
  const std::string key = Key(what);
  const std::vector<std::string> types = dictionary.TypesFor(what);
  std::vector<std::pair<int, const v1::ObjectInstance*>> scored;
  for (const auto& [id, object] : snapshot.objects()) {
    int score = 0;
    if (Key(object.name()) == key || Key(Singular(absl::AsciiStrToLower(object.name()))) ==
                                         Key(Singular(absl::AsciiStrToLower(std::string(what))))) {
      score = 3;
    } else if (EndsWithWords(object.name(), what) || EndsWithWords(what, object.name())) {
      // "the bluetooth speaker" for "somebody's bluetooth speaker", "the
      // old projector" for "the projector".
      score = 2;
    } else if (!types.empty() && object.type() == types.front()) {
      score = 2;
    } else if (std::find(types.begin(), types.end(), object.type()) != types.end()) {
      score = 1;
    }
    if (score > 0) scored.push_back({score, &object});
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Location> locations;
  for (const auto& [score, object] : scored) locations.push_back(LocationOf(snapshot, *object));
  return locations;
}

std::vector<const v1::ObjectInstance*> ObjectsIn(const map::MapSnapshot& snapshot,
                                                 const std::string& place_id) {
  std::vector<const v1::ObjectInstance*> out;
  for (const auto& [id, object] : snapshot.objects()) {
    const Location location = LocationOf(snapshot, object);
    if (location.place != nullptr && location.place->id() == place_id) out.push_back(&object);
  }
  return out;
}

bool MakesCycle(const map::MapSnapshot& snapshot, const std::string& object_id,
                const std::vector<v1::Relation>& relations,
                const std::vector<v1::ObjectInstance>& pending_changes) {
  auto find = [&](const std::string& id) -> const v1::ObjectInstance* {
    for (const v1::ObjectInstance& o : pending_changes) {
      if (o.id() == id) return &o;
    }
    return snapshot.FindObject(id);
  };
  for (const v1::Relation& relation : relations) {
    if (!IsSupport(relation.word()) || relation.target_case() != v1::Relation::kObjectId) continue;
    std::string current = relation.object_id();
    std::set<std::string> seen;
    while (!current.empty()) {
      if (current == object_id) return true;
      if (!seen.insert(current).second) break;
      const v1::ObjectInstance* next = find(current);
      if (next == nullptr) break;
      current.clear();
      for (const v1::Relation& r : next->relations()) {
        if (IsSupport(r.word()) && r.target_case() == v1::Relation::kObjectId) {
          current = r.object_id();
          break;
        }
      }
    }
  }
  return false;
}

FillResult FillMap(const map::MapSnapshot& snapshot, const Dictionary& dictionary,
                   const std::vector<v1::ObjectFact>& facts, const std::string& speaker,
                   const std::function<std::string()>& new_id) {
  FillResult result;
  std::map<std::string, v1::ObjectInstance> changed;  // by id: this call's writes
  auto all_objects = [&]() {
    std::vector<const v1::ObjectInstance*> all;
    for (const auto& [id, o] : changed) all.push_back(&o);
    for (const auto& [id, o] : snapshot.objects()) {
      if (!changed.count(id)) all.push_back(&o);
    }
    return all;
  };
  // The place an object is in, looking through this call's writes too.
  std::function<std::string(const v1::ObjectInstance&, int)> place_of =
      [&](const v1::ObjectInstance& object, int depth) -> std::string {
    if (depth > 32) return "";
    std::string target;
    bool is_place = false;
    SupportOf(object, &target, &is_place);
    if (target.empty()) return "";
    if (is_place) return target;
    auto it = changed.find(target);
    const v1::ObjectInstance* next = it != changed.end() ? &it->second : snapshot.FindObject(target);
    return next == nullptr ? "" : place_of(*next, depth + 1);
  };
  auto resolve_place = [&](const std::string& name, std::string* id) {
    std::vector<const v1::Place*> found = snapshot.FindPlacesByName(name);
    if (found.size() == 1) {
      *id = found.front()->id();
      return true;
    }
    if (found.size() > 1) {
      result.conflicts.push_back(absl::StrCat("'", name, "' names ", found.size(),
                                              " places: say which one the object is in"));
    }
    return false;
  };
  // An object of this name in this place (or anywhere, when `place` is
  // empty and only one exists).
  auto find_object = [&](const std::string& name, const std::string& place) -> v1::ObjectInstance* {
    std::vector<const v1::ObjectInstance*> same;
    for (const v1::ObjectInstance* o : all_objects()) {
      if (Key(o->name()) == Key(name)) same.push_back(o);
    }
    const v1::ObjectInstance* chosen = nullptr;
    if (!place.empty()) {
      for (const v1::ObjectInstance* o : same) {
        if (place_of(*o, 0) == place) chosen = o;
      }
    } else if (same.size() == 1) {
      chosen = same.front();
    }
    if (chosen == nullptr) return nullptr;
    auto it = changed.find(chosen->id());
    if (it == changed.end()) it = changed.emplace(chosen->id(), *chosen).first;
    return &it->second;
  };
  auto create = [&](const v1::ObjectFact& fact) -> v1::ObjectInstance* {
    v1::ObjectInstance object;
    object.set_id(new_id());
    object.set_map_id(snapshot.id());
    object.set_name(fact.object());
    const std::string type = TypeOf(dictionary, fact);
    object.set_type(type);
    for (const std::string& attribute : fact.attributes()) object.add_attributes(attribute);
    object.set_movable(Fixed(type) ? 0 : 1);
    object.set_speaker(speaker);
    *object.mutable_created() = NowTimestamp();
    *object.mutable_updated() = object.created();
    if (dictionary.Find(type) == nullptr) {
      bool known = false;
      for (const v1::GenericObject& entry : result.new_entries) known |= entry.type() == type;
      if (!known) {
        v1::GenericObject entry;
        entry.set_type(type);
        entry.set_learned(false);  // NewObject: nobody has taught it yet
        *entry.mutable_created() = NowTimestamp();
        result.new_entries.push_back(entry);
      }
    }
    const std::string id = object.id();
    return &changed.emplace(id, std::move(object)).first->second;
  };

  // The place this message talks about: objects said to be in it, and the
  // supports they stand on.
  std::string context_place;
  // Objects whose place is pending: facts relating to them wait with them.
  std::set<std::string> waiting;
  for (const v1::ObjectFact& fact : facts) {
    if (!fact.target_is_place() && waiting.count(Key(fact.target()))) {
      waiting.insert(Key(fact.object()));
      result.pending.push_back(fact);
      continue;
    }
    const int copies = std::clamp(fact.count(), 1, 20);
    v1::Relation relation;
    relation.set_word(fact.relation());
    std::string place_for_lookup;
    if (fact.target_is_place()) {
      std::string place_id;
      if (!resolve_place(fact.target(), &place_id)) {
        waiting.insert(Key(fact.object()));
        result.pending.push_back(fact);
        continue;
      }
      relation.set_word(v1::RELATION_AT);
      relation.set_place_id(place_id);
      place_for_lookup = place_id;
      context_place = place_id;
    } else if (!fact.target().empty()) {
      v1::ObjectInstance* target = find_object(fact.target(), context_place);
      if (target == nullptr) target = find_object(fact.target(), "");
      if (target == nullptr) {
        v1::ObjectFact made;
        made.set_object(fact.target());
        std::vector<std::string> words = absl::StrSplit(fact.target(), ' ');
        made.set_type(words.back());
        target = create(made);
        if (!context_place.empty()) {
          v1::Relation at;
          at.set_word(v1::RELATION_AT);
          at.set_place_id(context_place);
          *target->add_relations() = at;
        }
      }
      relation.set_object_id(target->id());
      place_for_lookup = place_of(*target, 0);
    }
    for (int copy = 0; copy < copies; ++copy) {
      v1::ObjectInstance* object = copies == 1 ? find_object(fact.object(), place_for_lookup)
                                               : nullptr;
      if (object == nullptr) object = create(fact);
      if (relation.target_case() == v1::Relation::kObjectId && relation.object_id() == object->id()) {
        result.conflicts.push_back(absl::StrCat("the ", fact.object(), " cannot be ",
                                                RelationText(fact.relation()), " itself"));
        continue;
      }
      if (relation.target_case() != v1::Relation::TARGET_NOT_SET) {
        std::vector<v1::ObjectInstance> pending;
        for (const auto& [id, o] : changed) pending.push_back(o);
        if (MakesCycle(snapshot, object->id(), {relation}, pending)) {
          result.conflicts.push_back(absl::StrCat(
              "the ", fact.object(), " cannot be ", RelationText(fact.relation()), " the ",
              fact.target(), ": that ", fact.target(), " is already ",
              RelationText(fact.relation()), " it"));
          continue;
        }
        // A new support replaces the old one; other relations add up.
        auto* relations = object->mutable_relations();
        for (int i = relations->size() - 1; i >= 0; --i) {
          const v1::Relation& old = relations->Get(i);
          const bool same_kind = IsSupport(old.word()) && IsSupport(relation.word());
          const bool same = old.word() == relation.word() && old.place_id() == relation.place_id() &&
                            old.object_id() == relation.object_id();
          if (same_kind || same) relations->DeleteSubrange(i, 1);
        }
        *relations->Add() = relation;
      }
      *object->mutable_updated() = NowTimestamp();
      object->set_speaker(speaker);
      std::string where;
      if (relation.target_case() == v1::Relation::kPlaceId) {
        where = absl::StrCat(" in ", PlaceText(*snapshot.FindPlace(relation.place_id())));
      } else if (relation.target_case() == v1::Relation::kObjectId) {
        where = absl::StrCat(" ", RelationText(fact.relation()), " the ", fact.target());
      }
      result.stored.push_back(absl::StrCat("the ", fact.object(), where));
    }
  }
  for (auto& [id, object] : changed) result.objects.push_back(std::move(object));
  return result;
}

absl::StatusOr<const v1::ObjectInstance*> ResolveObject(const map::MapSnapshot& snapshot,
                                                       absl::string_view ref) {
  if (ref.empty()) return absl::InvalidArgumentError("no object given");
  if (const v1::ObjectInstance* object = snapshot.FindObject(ref)) return object;
  std::vector<const v1::ObjectInstance*> named;
  for (const auto& [id, object] : snapshot.objects()) {
    if (Key(object.name()) == Key(ref)) named.push_back(&object);
  }
  if (named.empty()) {
    return absl::NotFoundError(absl::StrCat("no object '", ref, "' on map ",
                                            snapshot.info().name()));
  }
  if (named.size() > 1) {
    std::vector<std::string> candidates;
    for (const v1::ObjectInstance* object : named) {
      candidates.push_back(absl::StrCat(object->id(), " (", LocationOf(snapshot, *object).sentence, ")"));
    }
    return absl::InvalidArgumentError(absl::StrCat("'", ref, "' names ", named.size(),
                                                   " objects: ", absl::StrJoin(candidates, ", ")));
  }
  return named.front();
}

std::vector<const v1::ObjectInstance*> ObjectsOfType(const map::MapSnapshot& snapshot,
                                                     const Dictionary& dictionary,
                                                     absl::string_view type) {
  const std::vector<std::string> types = dictionary.TypesFor(type);
  std::vector<const v1::ObjectInstance*> out;
  for (const auto& [id, object] : snapshot.objects()) {
    if (std::find(types.begin(), types.end(), object.type()) != types.end()) {
      out.push_back(&object);
    }
  }
  return out;
}

std::vector<const v1::ObjectInstance*> ObjectsNear(const map::MapSnapshot& snapshot, Vec2 p,
                                                   double radius) {
  std::vector<const v1::ObjectInstance*> out;
  for (const auto& [id, object] : snapshot.objects()) {
    bool near = false;
    if (object.has_position()) {
      near = Distance(map::ToVec2(object.position()), p) <= radius;
    } else {
      const Location location = LocationOf(snapshot, object);
      if (location.place != nullptr) {
        near = Distance(map::ToVec2(location.place->center()), p) <= radius ||
               PointInPolygon(map::ToVecs(location.place->polygon()), p);
      }
    }
    if (near) out.push_back(&object);
  }
  return out;
}

absl::Status ValidateRelations(const map::MapSnapshot& snapshot, const std::string& object_id,
                               const std::vector<v1::Relation>& relations) {
  for (const v1::Relation& relation : relations) {
    if (relation.word() == v1::RELATION_WORD_UNSPECIFIED ||
        !v1::RelationWord_IsValid(relation.word())) {
      return absl::InvalidArgumentError("a relation has no relation word");
    }
    switch (relation.target_case()) {
      case v1::Relation::kPlaceId:
        if (snapshot.FindPlace(relation.place_id()) == nullptr) {
          return absl::NotFoundError(absl::StrCat("unknown place ", relation.place_id()));
        }
        break;
      case v1::Relation::kObjectId:
        if (relation.object_id() == object_id) {
          return absl::InvalidArgumentError("an object cannot be related to itself");
        }
        if (snapshot.FindObject(relation.object_id()) == nullptr) {
          return absl::NotFoundError(absl::StrCat("unknown object ", relation.object_id()));
        }
        break;
      default:
        return absl::InvalidArgumentError("a relation has no target place or object");
    }
  }
  if (MakesCycle(snapshot, object_id, relations)) {
    return absl::InvalidArgumentError(
        "those relations make a cycle: an object cannot rest, even indirectly, on itself");
  }
  return absl::OkStatus();
}

}  // namespace hyselam::objects
