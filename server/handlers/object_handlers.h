// Handlers of ObjectService: one function per RPC.
#ifndef HYSELAM_SERVER_HANDLERS_OBJECT_HANDLERS_H_
#define HYSELAM_SERVER_HANDLERS_OBJECT_HANDLERS_H_

#include "absl/status/statusor.h"
#include "hyselam/v1/object_service.pb.h"
#include "server/core/server_context.h"
#include "server/objects/object_map.h"

namespace hyselam::handlers {

using core::ServerContext;

absl::StatusOr<v1::AddObjectResponse> HandleAddObject(ServerContext&, const v1::AddObjectRequest&);
absl::StatusOr<v1::GetObjectResponse> HandleGetObject(ServerContext&, const v1::GetObjectRequest&);
absl::StatusOr<v1::ListObjectsResponse> HandleListObjects(ServerContext&,
                                                          const v1::ListObjectsRequest&);
absl::StatusOr<v1::LocateObjectResponse> HandleLocateObject(ServerContext&,
                                                            const v1::LocateObjectRequest&);
absl::StatusOr<v1::ObjectsNearResponse> HandleObjectsNear(ServerContext&,
                                                          const v1::ObjectsNearRequest&);
absl::StatusOr<v1::MoveObjectResponse> HandleMoveObject(ServerContext&,
                                                        const v1::MoveObjectRequest&);
absl::StatusOr<v1::RemoveObjectResponse> HandleRemoveObject(ServerContext&,
                                                            const v1::RemoveObjectRequest&);
absl::StatusOr<v1::ListDictionaryResponse> HandleListDictionary(
    ServerContext&, const v1::ListDictionaryRequest&);
absl::StatusOr<v1::PutDictionaryEntryResponse> HandlePutDictionaryEntry(
    ServerContext&, const v1::PutDictionaryEntryRequest&);

}  // namespace hyselam::handlers

#endif  // HYSELAM_SERVER_HANDLERS_OBJECT_HANDLERS_H_
