#include "server/handlers/place_handlers.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/map/edits.h"
#include "server/map/routing.h"
#include "server/map/topology_places.h"
#include "server/map/words.h"

namespace hyselam::handlers {
namespace {

using core::MapSnapshot;
using core::SnapshotPtr;

// Resolves a place reference on the snapshot and returns its id.
absl::StatusOr<std::string> PlaceId(const MapSnapshot& snapshot, const std::string& ref) {
  if (ref.empty()) return absl::InvalidArgumentError("no place given");
  ASSIGN_OR_RETURN(const v1::Place* place, snapshot.ResolvePlace(ref));
  return place->id();
}

// Applies an edit of one place and returns that place as stored.
template <typename Edit>
absl::StatusOr<v1::Place> EditPlace(ServerContext& context, const std::string& map,
                                    const std::string& place_ref, Edit edit) {
  std::string place_id;
  ASSIGN_OR_RETURN(
      SnapshotPtr after,
      context.maps->Mutate(map, [&](const MapSnapshot& snapshot)
                                    -> absl::StatusOr<storage::MapChange> {
        ASSIGN_OR_RETURN(place_id, PlaceId(snapshot, place_ref));
        return edit(snapshot, place_id);
      }));
  const v1::Place* place = after->FindPlace(place_id);
  if (place == nullptr) return absl::InternalError("the edited place vanished");
  return *place;
}

absl::StatusOr<std::string> ConnectionId(const MapSnapshot& snapshot,
                                         const std::string& ref) {
  if (snapshot.FindConnection(ref) == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown connection '", ref, "'"));
  }
  return ref;
}

}  // namespace

absl::StatusOr<v1::AddPlaceResponse> HandleAddPlace(ServerContext& context,
                                                    const v1::AddPlaceRequest& request) {
  map::NewPlace spec;
  spec.id = NewId(kPlaceIdPrefix);
  spec.name = request.name();
  spec.aliases.assign(request.aliases().begin(), request.aliases().end());
  spec.polygon = map::ToVecs(request.polygon());
  spec.kind = request.kind();
  spec.category = request.category();
  ASSIGN_OR_RETURN(SnapshotPtr after,
                   context.maps->Mutate(request.map(), [&](const MapSnapshot& snapshot) {
                     return map::AddPlace(snapshot, spec);
                   }));
  v1::AddPlaceResponse response;
  *response.mutable_place() = *after->FindPlace(spec.id);
  return response;
}

absl::StatusOr<v1::GetPlaceResponse> HandleGetPlace(ServerContext& context,
                                                    const v1::GetPlaceRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  if (request.place().empty()) return absl::InvalidArgumentError("no place given");
  ASSIGN_OR_RETURN(const v1::Place* place, snapshot->ResolvePlace(request.place()));
  v1::GetPlaceResponse response;
  *response.mutable_place() = *place;
  return response;
}

absl::StatusOr<v1::ListPlacesResponse> HandleListPlaces(ServerContext& context,
                                                        const v1::ListPlacesRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  v1::ListPlacesResponse response;
  for (const auto& [id, place] : snapshot->places()) *response.add_places() = place;
  return response;
}

absl::StatusOr<v1::FindPlacesResponse> HandleFindPlaces(ServerContext& context,
                                                        const v1::FindPlacesRequest& request) {
  if (request.name().empty()) return absl::InvalidArgumentError("no name given");
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  v1::FindPlacesResponse response;
  for (const v1::Place* place : snapshot->FindPlacesByName(request.name())) {
    *response.add_places() = *place;
  }
  return response;
}

absl::StatusOr<v1::PlaceAtResponse> HandlePlaceAt(ServerContext& context,
                                                  const v1::PlaceAtRequest& request) {
  RETURN_IF_ERROR(ValidateFinite({request.x(), request.y()}, "x and y"));
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  const v1::Place* place = snapshot->PlaceAt({request.x(), request.y()});
  if (place == nullptr) {
    return absl::NotFoundError(
        absl::StrFormat("no place at (%g, %g)", request.x(), request.y()));
  }
  v1::PlaceAtResponse response;
  *response.mutable_place() = *place;
  return response;
}

absl::StatusOr<v1::RenamePlaceResponse> HandleRenamePlace(
    ServerContext& context, const v1::RenamePlaceRequest& request) {
  ASSIGN_OR_RETURN(v1::Place place,
                   EditPlace(context, request.map(), request.place(),
                             [&](const MapSnapshot& snapshot, const std::string& id) {
                               return map::RenamePlace(snapshot, id, request.name());
                             }));
  v1::RenamePlaceResponse response;
  *response.mutable_place() = std::move(place);
  return response;
}

absl::StatusOr<v1::AddNameResponse> HandleAddName(ServerContext& context,
                                                  const v1::AddNameRequest& request) {
  const v1::WordRole role = request.role() == v1::WORD_ROLE_NAME ? v1::WORD_ROLE_NAME
                                                                 : v1::WORD_ROLE_ALIAS;
  ASSIGN_OR_RETURN(v1::Place place,
                   EditPlace(context, request.map(), request.place(),
                             [&](const MapSnapshot& snapshot, const std::string& id) {
                               return map::AddName(snapshot, id,
                                                   map::EditWord(request.text(), role));
                             }));
  v1::AddNameResponse response;
  *response.mutable_place() = std::move(place);
  return response;
}

absl::StatusOr<v1::RemoveNameResponse> HandleRemoveName(ServerContext& context,
                                                        const v1::RemoveNameRequest& request) {
  ASSIGN_OR_RETURN(v1::Place place,
                   EditPlace(context, request.map(), request.place(),
                             [&](const MapSnapshot& snapshot, const std::string& id) {
                               return map::RemoveName(snapshot, id, request.text());
                             }));
  v1::RemoveNameResponse response;
  *response.mutable_place() = std::move(place);
  return response;
}

absl::StatusOr<v1::ConfirmNameResponse> HandleConfirmName(
    ServerContext& context, const v1::ConfirmNameRequest& request) {
  ASSIGN_OR_RETURN(v1::Place place,
                   EditPlace(context, request.map(), request.place(),
                             [&](const MapSnapshot& snapshot, const std::string& id) {
                               return map::ConfirmName(snapshot, id, request.text());
                             }));
  v1::ConfirmNameResponse response;
  *response.mutable_place() = std::move(place);
  return response;
}

absl::StatusOr<v1::DeletePlaceResponse> HandleDeletePlace(
    ServerContext& context, const v1::DeletePlaceRequest& request) {
  RETURN_IF_ERROR(context.maps
                      ->Mutate(request.map(),
                               [&](const MapSnapshot& snapshot)
                                   -> absl::StatusOr<storage::MapChange> {
                                 ASSIGN_OR_RETURN(std::string id,
                                                  PlaceId(snapshot, request.place()));
                                 return map::DeletePlace(snapshot, id);
                               })
                      .status());
  return v1::DeletePlaceResponse();
}

absl::StatusOr<v1::SplitPlaceResponse> HandleSplitPlace(ServerContext& context,
                                                        const v1::SplitPlaceRequest& request) {
  std::vector<std::string> pieces;
  ASSIGN_OR_RETURN(SnapshotPtr after,
                   context.maps->Mutate(request.map(), [&](const MapSnapshot& snapshot)
                                                           -> absl::StatusOr<storage::MapChange> {
                     ASSIGN_OR_RETURN(std::string id, PlaceId(snapshot, request.place()));
                     ASSIGN_OR_RETURN(storage::MapChange change,
                                      map::SplitPlace(snapshot, id, [](absl::string_view prefix) {
                                        return NewId(prefix);
                                      }));
                     for (const v1::Place& place : change.delta.places_changed()) {
                       pieces.push_back(place.id());
                     }
                     return change;
                   }));
  v1::SplitPlaceResponse response;
  for (const std::string& id : pieces) {
    if (const v1::Place* place = after->FindPlace(id)) *response.add_places() = *place;
  }
  return response;
}

absl::StatusOr<v1::ConnectResponse> HandleConnect(ServerContext& context,
                                                  const v1::ConnectRequest& request) {
  map::NewConnection spec;
  spec.id = NewId(kConnectionIdPrefix);
  if (request.has_door()) spec.door = map::ToVec2(request.door());
  spec.width = request.width();
  spec.virtual_opening = request.virtual_opening();
  ASSIGN_OR_RETURN(SnapshotPtr after,
                   context.maps->Mutate(request.map(), [&](const MapSnapshot& snapshot)
                                                           -> absl::StatusOr<storage::MapChange> {
                     ASSIGN_OR_RETURN(spec.place_a, PlaceId(snapshot, request.place_a()));
                     ASSIGN_OR_RETURN(spec.place_b, PlaceId(snapshot, request.place_b()));
                     return map::Connect(snapshot, spec);
                   }));
  v1::ConnectResponse response;
  *response.mutable_connection() = *after->FindConnection(spec.id);
  return response;
}

absl::StatusOr<v1::DisconnectResponse> HandleDisconnect(ServerContext& context,
                                                        const v1::DisconnectRequest& request) {
  RETURN_IF_ERROR(context.maps
                      ->Mutate(request.map(),
                               [&](const MapSnapshot& snapshot)
                                   -> absl::StatusOr<storage::MapChange> {
                                 ASSIGN_OR_RETURN(std::string id,
                                                  ConnectionId(snapshot, request.connection()));
                                 return map::Disconnect(snapshot, id);
                               })
                      .status());
  return v1::DisconnectResponse();
}

absl::StatusOr<v1::SetDoorStateResponse> HandleSetDoorState(
    ServerContext& context, const v1::SetDoorStateRequest& request) {
  if (!v1::DoorState_IsValid(request.state())) {
    return absl::InvalidArgumentError("unknown door state");
  }
  std::string id;
  ASSIGN_OR_RETURN(SnapshotPtr after,
                   context.maps->Mutate(request.map(), [&](const MapSnapshot& snapshot)
                                                           -> absl::StatusOr<storage::MapChange> {
                     ASSIGN_OR_RETURN(id, ConnectionId(snapshot, request.connection()));
                     return map::SetDoorState(snapshot, id, request.state());
                   }));
  v1::SetDoorStateResponse response;
  *response.mutable_connection() = *after->FindConnection(id);
  return response;
}

absl::StatusOr<v1::NeighboursResponse> HandleNeighbours(ServerContext& context,
                                                        const v1::NeighboursRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  ASSIGN_OR_RETURN(std::string id, PlaceId(*snapshot, request.place()));
  v1::NeighboursResponse response;
  for (const v1::Connection* connection : snapshot->ConnectionsOf(id)) {
    const std::string& other =
        connection->place_a() == id ? connection->place_b() : connection->place_a();
    const v1::Place* place = snapshot->FindPlace(other);
    if (place == nullptr) continue;
    v1::Neighbour* neighbour = response.add_neighbours();
    *neighbour->mutable_place() = *place;
    *neighbour->mutable_connection() = *connection;
  }
  return response;
}

absl::StatusOr<v1::RouteResponse> HandleRoute(ServerContext& context,
                                              const v1::RouteRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  ASSIGN_OR_RETURN(std::string from, PlaceId(*snapshot, request.from()));
  ASSIGN_OR_RETURN(std::string to, PlaceId(*snapshot, request.to()));
  ASSIGN_OR_RETURN(map::Route route,
                   map::ShortestRoute(*snapshot, from, to, request.allow_closed_doors()));
  v1::RouteResponse response;
  for (const map::RouteLeg& leg : route.legs) {
    v1::RouteStep* step = response.add_steps();
    *step->mutable_place() = *snapshot->FindPlace(leg.place_id);
    if (!leg.via_connection_id.empty()) {
      *step->mutable_via() = *snapshot->FindConnection(leg.via_connection_id);
    }
    step->set_distance(leg.distance);
  }
  response.set_length(route.length);
  return response;
}

absl::StatusOr<v1::ListUnnamedResponse> HandleListUnnamed(
    ServerContext& context, const v1::ListUnnamedRequest& request) {
  ASSIGN_OR_RETURN(SnapshotPtr snapshot, context.maps->Get(request.map()));
  v1::ListUnnamedResponse response;
  for (const v1::Place* place : snapshot->Unnamed()) *response.add_places() = *place;
  return response;
}

}  // namespace hyselam::handlers
