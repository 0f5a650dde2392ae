// Handlers of PlaceService: one function per RPC.
#ifndef HYSELAM_SERVER_HANDLERS_PLACE_HANDLERS_H_
#define HYSELAM_SERVER_HANDLERS_PLACE_HANDLERS_H_

#include "absl/status/statusor.h"
#include "hyselam/v1/place_service.pb.h"
#include "server/core/server_context.h"

namespace hyselam::handlers {

using core::ServerContext;

absl::StatusOr<v1::AddPlaceResponse> HandleAddPlace(ServerContext&, const v1::AddPlaceRequest&);
absl::StatusOr<v1::GetPlaceResponse> HandleGetPlace(ServerContext&, const v1::GetPlaceRequest&);
absl::StatusOr<v1::ListPlacesResponse> HandleListPlaces(ServerContext&,
                                                        const v1::ListPlacesRequest&);
absl::StatusOr<v1::FindPlacesResponse> HandleFindPlaces(ServerContext&,
                                                        const v1::FindPlacesRequest&);
absl::StatusOr<v1::PlaceAtResponse> HandlePlaceAt(ServerContext&, const v1::PlaceAtRequest&);
absl::StatusOr<v1::RenamePlaceResponse> HandleRenamePlace(ServerContext&,
                                                          const v1::RenamePlaceRequest&);
absl::StatusOr<v1::AddNameResponse> HandleAddName(ServerContext&, const v1::AddNameRequest&);
absl::StatusOr<v1::RemoveNameResponse> HandleRemoveName(ServerContext&,
                                                        const v1::RemoveNameRequest&);
absl::StatusOr<v1::ConfirmNameResponse> HandleConfirmName(ServerContext&,
                                                          const v1::ConfirmNameRequest&);
absl::StatusOr<v1::DeletePlaceResponse> HandleDeletePlace(ServerContext&,
                                                          const v1::DeletePlaceRequest&);
absl::StatusOr<v1::SplitPlaceResponse> HandleSplitPlace(ServerContext&,
                                                        const v1::SplitPlaceRequest&);
absl::StatusOr<v1::ConnectResponse> HandleConnect(ServerContext&, const v1::ConnectRequest&);
absl::StatusOr<v1::DisconnectResponse> HandleDisconnect(ServerContext&,
                                                        const v1::DisconnectRequest&);
absl::StatusOr<v1::SetDoorStateResponse> HandleSetDoorState(ServerContext&,
                                                            const v1::SetDoorStateRequest&);
absl::StatusOr<v1::NeighboursResponse> HandleNeighbours(ServerContext&,
                                                        const v1::NeighboursRequest&);
absl::StatusOr<v1::RouteResponse> HandleRoute(ServerContext&, const v1::RouteRequest&);
absl::StatusOr<v1::ListUnnamedResponse> HandleListUnnamed(ServerContext&,
                                                          const v1::ListUnnamedRequest&);

}  // namespace hyselam::handlers

#endif  // HYSELAM_SERVER_HANDLERS_PLACE_HANDLERS_H_
