// Handlers of MapService: one function per RPC. Each validates its request,
// calls the engines and the registries, and builds the response; errors are
// absl::Status values (converted to gRPC statuses in server/service).
#ifndef HYSELAM_SERVER_HANDLERS_MAP_HANDLERS_H_
#define HYSELAM_SERVER_HANDLERS_MAP_HANDLERS_H_

#include <functional>
#include <string>

#include "absl/status/statusor.h"
#include "hyselam/v1/map_service.pb.h"
#include "server/core/server_context.h"
#include "server/gr2to/decode.h"

namespace hyselam::handlers {

// The start of a Watch: what to send first, and the subscription the rest
// comes from. Deltas up to `version` are in `backlog` (missed deltas, or a
// snapshot when the history no longer holds them); the subscription's
// deltas at or below it are duplicates to skip.
struct WatchStart {
  std::shared_ptr<core::EventHub::Subscription> subscription;
  std::vector<v1::WatchResponse> backlog;
  int64_t version = 0;
  std::string map_id;
};
// NOT_FOUND for an unknown map; INVALID_ARGUMENT for a version the map has
// not reached.
absl::StatusOr<WatchStart> HandleWatchStart(core::ServerContext& context,
                                            const v1::WatchRequest& request);

// The map's stored gridmap, decoded again. FAILED_PRECONDITION when the map
// has none.
absl::StatusOr<gr2to::DecodedGridmap> LoadStoredGridmap(core::ServerContext& context,
                                                        const map::MapSnapshot& snapshot);

using core::ServerContext;

absl::StatusOr<v1::CreateMapResponse> HandleCreateMap(ServerContext& context,
                                                      const v1::CreateMapRequest& request);
absl::StatusOr<v1::ListMapsResponse> HandleListMaps(ServerContext& context,
                                                    const v1::ListMapsRequest& request);
absl::StatusOr<v1::GetMapResponse> HandleGetMap(ServerContext& context,
                                                const v1::GetMapRequest& request);
absl::StatusOr<v1::DeleteMapResponse> HandleDeleteMap(ServerContext& context,
                                                      const v1::DeleteMapRequest& request);

// An upload as the stream delivered it: the header and all the data.
struct GridmapUpload {
  v1::UploadHeader header;
  std::string data;
};
using UploadProgressFn = std::function<void(const v1::UploadProgress&)>;

// Decodes the upload, segments it (unless header.skip_segmentation) and
// stores gridmap, topology and places in one change. Reports progress
// through `progress` as it goes.
absl::StatusOr<v1::UploadResult> HandleUploadGridmap(ServerContext& context,
                                                     const GridmapUpload& upload,
                                                     const UploadProgressFn& progress);

// The stored gridmap, for the stream to send in chunks.
absl::StatusOr<storage::GridmapBlob> HandleDownloadGridmap(
    ServerContext& context, const v1::DownloadGridmapRequest& request);

absl::StatusOr<v1::GetTopologyResponse> HandleGetTopology(
    ServerContext& context, const v1::GetTopologyRequest& request);

absl::StatusOr<v1::RenderMapResponse> HandleRenderMap(ServerContext& context,
                                                      const v1::RenderMapRequest& request);

}  // namespace hyselam::handlers

#endif  // HYSELAM_SERVER_HANDLERS_MAP_HANDLERS_H_
