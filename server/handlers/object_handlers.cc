#include "server/handlers/object_handlers.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/common/text.h"
#include "server/common/time_util.h"

namespace hyselam::handlers {
namespace {

using core::SnapshotPtr;
using map::MapSnapshot;

storage::MapChange ObjectChange(const MapSnapshot& snapshot) {
  storage::MapChange change;
  change.base_version = snapshot.version();
  change.delta.set_cause("objects");
  return change;
}

absl::Status ValidateEntry(const v1::GenericObject& entry) {
  RETURN_IF_ERROR(ValidateName(entry.type(), "the object type"));
  for (const std::string& synonym : entry.synonyms()) {
    RETURN_IF_ERROR(ValidateName(synonym, "a synonym"));
  }
  for (const std::string& category : entry.categories()) {
    RETURN_IF_ERROR(ValidateName(category, "a category"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<v1::AddObjectResponse> HandleAddObject(ServerContext& context,
                                                      const v1::AddObjectRequest& request) {
  v1::ObjectInstance object = request.object();
  RETURN_IF_ERROR(ValidateName(object.name(), "the object name"));
  if (object.has_position()) {
    RETURN_IF_ERROR(ValidateFinite(
        {object.position().x(), object.position().y(), object.position().z()},
        "the object position"));
  }
  if (!(object.movable() >= 0 && object.movable() <= 1)) {
    return absl::InvalidArgumentError("movable must be between 0 and 1");
  }
  const std::shared_ptr<const objects::Dictionary> current = context.dictionary->Current();
  const objects::Dictionary& dictionary = *current;
  if (object.type().empty()) {
    v1::ObjectFact fact;
    fact.set_object(object.name());
    object.set_type(objects::TypeOf(dictionary, fact));
  } else if (const v1::GenericObject* entry = dictionary.Find(object.type())) {
    object.set_type(entry->type());
  }
  object.set_id(NewId(kObjectIdPrefix));
  *object.mutable_created() = NowTimestamp();
  *object.mutable_updated() = object.created();
  ASSIGN_OR_RETURN(
      SnapshotPtr after,
      context.maps->Mutate(request.map(), [&](const MapSnapshot& snapshot)
                                              -> absl::StatusOr<storage::MapChange> {
        object.set_map_id(snapshot.id());
        RETURN_IF_ERROR(objects::ValidateRelations(
            snapshot, object.id(), {object.relations().begin(), object.relations().end()}));
        storage::MapChange change = ObjectChange(snapshot);
        *change.delta.add_objects_changed() = object;
        return change;
      }));
  v1::AddObjectResponse response;
  if (dictionary.Find(object.type()) == nullptr) {
    v1::GenericObject entry;
    entry.set_type(object.type());
    entry.set_learned(false);
    *entry.mutable_created() = NowTimestamp();
    RETURN_IF_ERROR(context.dictionary->Put(entry));
    response.set_new_dictionary_entry(true);
  }
  *response.mutable_object() = *after->FindObject(object.id());
  return response;
}

absl::StatusOr<v1::GetObjectResponse> HandleGetObject(ServerContext& context,
                                                      const v1::GetObjectRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  ASSIGN_OR_RETURN(const v1::ObjectInstance* object,
                   objects::ResolveObject(*snapshot, request.object()));
  v1::GetObjectResponse response;
  *response.mutable_object() = *object;
  return response;
}

absl::StatusOr<v1::ListObjectsResponse> HandleListObjects(ServerContext& context,
                                                          const v1::ListObjectsRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  std::vector<const v1::ObjectInstance*> objects;
  if (!request.type().empty()) {
    objects = objects::ObjectsOfType(*snapshot, *context.dictionary->Current(), request.type());
  } else {
    for (const auto& [id, object] : snapshot->objects()) objects.push_back(&object);
  }
  std::string place_id;
  if (!request.place().empty()) {
    ASSIGN_OR_RETURN(const v1::Place* place, snapshot->ResolvePlace(request.place()));
    place_id = place->id();
  }
  v1::ListObjectsResponse response;
  for (const v1::ObjectInstance* object : objects) {
    if (!place_id.empty()) {
      const objects::Location location = objects::LocationOf(*snapshot, *object);
      if (location.place == nullptr || location.place->id() != place_id) continue;
    }
    *response.add_objects() = *object;
  }
  return response;
}

absl::StatusOr<v1::LocateObjectResponse> HandleLocateObject(
    ServerContext& context, const v1::LocateObjectRequest& request) {
  if (request.object().empty()) return absl::InvalidArgumentError("no object given");
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  const std::vector<objects::Location> found =
      objects::Locate(*snapshot, *context.dictionary->Current(), request.object());
  if (found.empty()) {
    return absl::NotFoundError(absl::StrCat("no object '", request.object(), "' on map ",
                                            snapshot->info().name()));
  }
  v1::LocateObjectResponse response;
  for (const objects::Location& location : found) {
    v1::ObjectLocation* out = response.add_locations();
    *out->mutable_object() = *location.object;
    for (const v1::ObjectInstance* support : location.chain) *out->add_chain() = *support;
    for (const v1::Relation& relation : location.relations) *out->add_relations() = relation;
    if (location.place != nullptr) *out->mutable_place() = *location.place;
    out->set_sentence(location.sentence);
  }
  return response;
}

absl::StatusOr<v1::ObjectsNearResponse> HandleObjectsNear(ServerContext& context,
                                                          const v1::ObjectsNearRequest& request) {
  RETURN_IF_ERROR(ValidateFinite({request.position().x(), request.position().y(), request.radius()},
                                 "the position and radius"));
  if (request.radius() < 0) return absl::InvalidArgumentError("the radius is negative");
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  v1::ObjectsNearResponse response;
  for (const v1::ObjectInstance* object :
       objects::ObjectsNear(*snapshot, map::ToVec2(request.position()), request.radius())) {
    *response.add_objects() = *object;
  }
  return response;
}

absl::StatusOr<v1::MoveObjectResponse> HandleMoveObject(ServerContext& context,
                                                        const v1::MoveObjectRequest& request) {
  if (request.has_position()) {
    RETURN_IF_ERROR(ValidateFinite(
        {request.position().x(), request.position().y(), request.position().z()},
        "the object position"));
  }
  std::string object_id;
  ASSIGN_OR_RETURN(
      SnapshotPtr after,
      context.maps->Mutate(request.map(), [&](const MapSnapshot& snapshot)
                                              -> absl::StatusOr<storage::MapChange> {
        ASSIGN_OR_RETURN(const v1::ObjectInstance* found,
                         objects::ResolveObject(snapshot, request.object()));
        object_id = found->id();
        RETURN_IF_ERROR(objects::ValidateRelations(
            snapshot, object_id, {request.relations().begin(), request.relations().end()}));
        v1::ObjectInstance object = *found;
        *object.mutable_relations() = request.relations();
        if (request.has_position()) {
          *object.mutable_position() = request.position();
        } else {
          object.clear_position();
        }
        *object.mutable_updated() = NowTimestamp();
        storage::MapChange change = ObjectChange(snapshot);
        *change.delta.add_objects_changed() = std::move(object);
        return change;
      }));
  v1::MoveObjectResponse response;
  *response.mutable_object() = *after->FindObject(object_id);
  return response;
}

absl::StatusOr<v1::RemoveObjectResponse> HandleRemoveObject(
    ServerContext& context, const v1::RemoveObjectRequest& request) {
  RETURN_IF_ERROR(
      context.maps
          ->Mutate(request.map(),
                   [&](const MapSnapshot& snapshot) -> absl::StatusOr<storage::MapChange> {
                     ASSIGN_OR_RETURN(const v1::ObjectInstance* object,
                                      objects::ResolveObject(snapshot, request.object()));
                     storage::MapChange change = ObjectChange(snapshot);
                     change.delta.add_objects_removed(object->id());
                     // What rested on it keeps its place, loses the support.
                     for (const auto& [id, other] : snapshot.objects()) {
                       bool touched = false;
                       v1::ObjectInstance copy = other;
                       auto* relations = copy.mutable_relations();
                       for (int i = relations->size() - 1; i >= 0; --i) {
                         if (relations->Get(i).object_id() != object->id()) continue;
                         relations->DeleteSubrange(i, 1);
                         touched = true;
                       }
                       if (!touched) continue;
                       const objects::Location where = objects::LocationOf(snapshot, *object);
                       if (where.place != nullptr && copy.relations().empty()) {
                         v1::Relation at;
                         at.set_word(v1::RELATION_AT);
                         at.set_place_id(where.place->id());
                         *copy.add_relations() = at;
                       }
                       *copy.mutable_updated() = NowTimestamp();
                       *change.delta.add_objects_changed() = std::move(copy);
                     }
                     return change;
                   })
          .status());
  return v1::RemoveObjectResponse();
}

absl::StatusOr<v1::ListDictionaryResponse> HandleListDictionary(
    ServerContext& context, const v1::ListDictionaryRequest&) {
  const std::shared_ptr<const objects::Dictionary> current = context.dictionary->Current();
  const objects::Dictionary& dictionary = *current;
  v1::ListDictionaryResponse response;
  for (const v1::GenericObject& entry : dictionary.entries()) *response.add_entries() = entry;
  return response;
}

absl::StatusOr<v1::PutDictionaryEntryResponse> HandlePutDictionaryEntry(
    ServerContext& context, const v1::PutDictionaryEntryRequest& request) {
  v1::GenericObject entry = request.entry();
  RETURN_IF_ERROR(ValidateEntry(entry));
  if (!entry.has_created()) *entry.mutable_created() = NowTimestamp();
  RETURN_IF_ERROR(context.dictionary->Put(entry));
  v1::PutDictionaryEntryResponse response;
  *response.mutable_entry() = std::move(entry);
  return response;
}

}  // namespace hyselam::handlers
