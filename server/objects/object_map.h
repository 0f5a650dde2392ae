// The objects engine (thesis section 3.2.4): FillMap puts object facts into
// the object map Ms = (O, R), NewObject gives types the dictionary lacks an
// unlearned entry, and the queries answer where things are.
//
// Objects relate to places (always AT) and to other objects (on, over, in,
// inside, left, right, top, next to, near, under, behind, in front of). The
// support relations (on, over, in, inside, top, under, at) form a forest: a
// chain from each object ends at a place or nowhere; a cycle (A on B on A)
// is refused.
//
// Thread-safety: pure functions; Dictionary is immutable after construction.
#ifndef HYSELAM_SERVER_OBJECTS_OBJECT_MAP_H_
#define HYSELAM_SERVER_OBJECTS_OBJECT_MAP_H_

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "hyselam/v1/language.pb.h"
#include "hyselam/v1/semantic_map.pb.h"
#include "server/map/map_snapshot.h"

namespace hyselam::objects {

class Dictionary {
 public:
  explicit Dictionary(std::vector<v1::GenericObject> entries);

  // The entries every server starts with: common office and home objects
  // with their synonyms and categories, all learned.
  static std::vector<v1::GenericObject> Builtin();

  // The entry a word names (its type or a synonym, singular or plural), or
  // null.
  const v1::GenericObject* Find(absl::string_view word) const;
  // The types a word can mean: its entry's type, or every type in the
  // category it names ("furniture"); the word itself when unknown.
  std::vector<std::string> TypesFor(absl::string_view word) const;
  const std::vector<v1::GenericObject>& entries() const { return entries_; }

 private:
  std::vector<v1::GenericObject> entries_;
  std::map<std::string, size_t> by_word_;      // type and synonyms -> entry
  std::map<std::string, std::vector<std::string>> by_category_;
};

// The generic type of an object name: the dictionary's type for its head
// word ("PC" -> "computer"), else the head word.
std::string TypeOf(const Dictionary& dictionary, const v1::ObjectFact& fact);

struct FillResult {
  std::vector<v1::ObjectInstance> objects;  // new or changed, to commit
  std::vector<v1::GenericObject> new_entries;  // NewObject: unlearned types
  std::vector<v1::ObjectFact> pending;       // their place is not on the map yet
  std::vector<std::string> conflicts;
  std::vector<std::string> stored;  // what was stored, in words
};

// FillMap: the facts, in order, into the objects of `snapshot`. A fact's
// object is the one of that name already in the same place (or related to
// the same object), else a new one; a target object not on the map yet is
// created where the facts say it is. Places are found by name (unconfirmed
// names count). `new_id` makes object ids.
FillResult FillMap(const map::MapSnapshot& snapshot, const Dictionary& dictionary,
                   const std::vector<v1::ObjectFact>& facts, const std::string& speaker,
                   const std::function<std::string()>& new_id);

// True when giving `object` these relations would make a support cycle.
bool MakesCycle(const map::MapSnapshot& snapshot, const std::string& object_id,
                const std::vector<v1::Relation>& relations,
                const std::vector<v1::ObjectInstance>& pending_changes = {});

struct Location {
  const v1::ObjectInstance* object = nullptr;
  // The supports from the object to its place: [table] for a pen on a
  // table in an office.
  std::vector<const v1::ObjectInstance*> chain;
  std::vector<v1::Relation> relations;  // object's, then each support's
  const v1::Place* place = nullptr;
  std::string sentence;  // "the pen is on the table in John's office"
};

// The objects a word means (name, type, synonym or category) and where
// each is, best matches first (same name before same type).
std::vector<Location> Locate(const map::MapSnapshot& snapshot, const Dictionary& dictionary,
                             absl::string_view what);

// Where an object is.
Location LocationOf(const map::MapSnapshot& snapshot, const v1::ObjectInstance& object);

// The objects whose chain ends in a place.
std::vector<const v1::ObjectInstance*> ObjectsIn(const map::MapSnapshot& snapshot,
                                                 const std::string& place_id);

// An object by id, or by name when exactly one object has it. NOT_FOUND, or
// INVALID_ARGUMENT listing the candidates when the name is ambiguous.
absl::StatusOr<const v1::ObjectInstance*> ResolveObject(const map::MapSnapshot& snapshot,
                                                       absl::string_view ref);

// The objects of a type: its synonyms and, for a category, every type in it.
std::vector<const v1::ObjectInstance*> ObjectsOfType(const map::MapSnapshot& snapshot,
                                                     const Dictionary& dictionary,
                                                     absl::string_view type);

// Objects within `radius` of `p`: by their position when known, else by the
// centre of the place their chain ends in (or that place containing p).
std::vector<const v1::ObjectInstance*> ObjectsNear(const map::MapSnapshot& snapshot, Vec2 p,
                                                   double radius);

// Checks relations given through the API: a known word, a target that is a
// place or an object on the map (not the object itself), no support cycle.
// INVALID_ARGUMENT or NOT_FOUND saying which relation is wrong.
absl::Status ValidateRelations(const map::MapSnapshot& snapshot, const std::string& object_id,
                               const std::vector<v1::Relation>& relations);

// Words for a relation: "on", "next to", "in front of"...
std::string RelationText(v1::RelationWord word);
v1::RelationWord SupportOf(const v1::ObjectInstance& object, std::string* target_id, bool* is_place);

}  // namespace hyselam::objects

#endif  // HYSELAM_SERVER_OBJECTS_OBJECT_MAP_H_
