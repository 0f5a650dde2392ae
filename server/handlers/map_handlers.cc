#include "server/handlers/map_handlers.h"


#include "absl/strings/str_cat.h"
#include "server/common/ids.h"
#include "server/common/status_macros.h"
#include "server/common/time_util.h"
#include <chrono>
#include <optional>

#include "server/gr2to/decode.h"
#include "server/gr2to/gr2to.h"
#include "server/gr2to/to_proto.h"
#include "server/map/topology_places.h"
#include "server/gr2to/options.h"
#include "server/gr2to/render.h"
#include "server/imaging/png_codec.h"

namespace hyselam::handlers {
namespace {

v1::GridmapFormat ApiFormat(gr2to::GridmapFormat format) {
  switch (format) {
    case gr2to::GridmapFormat::kRosYaml: return v1::GRIDMAP_FORMAT_ROS_YAML;
    case gr2to::GridmapFormat::kPgm:
    case gr2to::GridmapFormat::kPng: return v1::GRIDMAP_FORMAT_IMAGE;
    case gr2to::GridmapFormat::kOctomapBinary: return v1::GRIDMAP_FORMAT_OCTOMAP_BT;
    case gr2to::GridmapFormat::kOctomapFull: return v1::GRIDMAP_FORMAT_OCTOMAP_OT;
    case gr2to::GridmapFormat::kOccupancyArray: return v1::GRIDMAP_FORMAT_OCCUPANCY_ARRAY;
  }
  return v1::GRIDMAP_FORMAT_UNSPECIFIED;
}

v1::GridmapInfo DescribeGridmap(const gr2to::DecodedGridmap& decoded,
                                const GridmapUpload& upload, int revision) {
  v1::GridmapInfo info;
  info.set_format(ApiFormat(decoded.format));
  info.set_image_encoding(decoded.image_encoding);
  info.set_file_name(upload.header.file_name());
  info.set_image_file_name(upload.header.image_file_name());
  const GridFrame& frame = decoded.grid.frame;
  info.set_resolution(frame.resolution);
  info.mutable_origin()->set_x(frame.origin_x);
  info.mutable_origin()->set_y(frame.origin_y);
  info.mutable_origin()->set_yaw(frame.origin_yaw);
  info.set_width(frame.width);
  info.set_height(frame.height);
  if (decoded.format == gr2to::GridmapFormat::kRosYaml) {
    info.set_negate(decoded.yaml.negate);
    info.set_occupied_thresh(decoded.yaml.occupied_thresh);
    info.set_free_thresh(decoded.yaml.free_thresh);
    info.set_mode(decoded.yaml.mode);
  }
  info.set_size_bytes(static_cast<int64_t>(upload.data.size() + upload.header.yaml().size()));
  info.set_revision(revision);
  *info.mutable_uploaded() = NowTimestamp();
  if (decoded.octree_resolution > 0) {
    info.set_octree_resolution(decoded.octree_resolution);
    auto set = [](v1::Point3* p, const double* v) {
      p->set_x(v[0]);
      p->set_y(v[1]);
      p->set_z(v[2]);
    };
    set(info.mutable_octree_min(), decoded.octree_min);
    set(info.mutable_octree_max(), decoded.octree_max);
  }
  return info;
}

v1::UploadProgress Progress(const char* stage, double percent, std::string message = "") {
  v1::UploadProgress progress;
  progress.set_stage(stage);
  progress.set_percent(percent);
  progress.set_message(std::move(message));
  return progress;
}

}  // namespace

absl::StatusOr<gr2to::DecodedGridmap> LoadStoredGridmap(ServerContext& context,
                                                        const map::MapSnapshot& snapshot) {
  absl::StatusOr<storage::GridmapBlob> blob = context.maps->LoadGridmap(snapshot.id());
  if (absl::IsNotFound(blob.status())) {
    return absl::FailedPreconditionError(absl::StrCat(
        "map ", snapshot.info().name(), " has no gridmap yet: upload one"));
  }
  RETURN_IF_ERROR(blob.status());
  gr2to::GridmapSource source;
  source.yaml = blob->yaml;
  source.data = blob->data;
  const v1::GridmapInfo& info = blob->info;
  source.occupancy_array = info.format() == v1::GRIDMAP_FORMAT_OCCUPANCY_ARRAY;
  source.width = info.width();
  source.height = info.height();
  source.resolution = info.resolution();
  source.origin_x = info.origin().x();
  source.origin_y = info.origin().y();
  source.origin_yaw = info.origin().yaw();
  return gr2to::DecodeGridmap(source, gr2to::WithDefaults(context.config.gr2to()));
}

absl::StatusOr<v1::CreateMapResponse> HandleCreateMap(ServerContext& context,
                                                      const v1::CreateMapRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot,
                   context.maps->Create(request.name(), request.description()));
  v1::CreateMapResponse response;
  *response.mutable_map() = snapshot->info();
  return response;
}

absl::StatusOr<v1::ListMapsResponse> HandleListMaps(ServerContext& context,
                                                    const v1::ListMapsRequest&) {
  v1::ListMapsResponse response;
  for (const core::SnapshotPtr& snapshot : context.maps->List()) {
    *response.add_maps() = snapshot->info();
  }
  return response;
}

absl::StatusOr<v1::GetMapResponse> HandleGetMap(ServerContext& context,
                                                const v1::GetMapRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  v1::GetMapResponse response;
  *response.mutable_map() = snapshot->info();
  if (request.include_contents()) {
    v1::MapSnapshot* contents = response.mutable_contents();
    *contents->mutable_info() = snapshot->info();
    for (const auto& [id, place] : snapshot->places()) *contents->add_places() = place;
    for (const auto& [id, c] : snapshot->connections()) *contents->add_connections() = c;
    for (const auto& [id, o] : snapshot->objects()) *contents->add_objects() = o;
  }
  return response;
}

absl::StatusOr<v1::DeleteMapResponse> HandleDeleteMap(ServerContext& context,
                                                      const v1::DeleteMapRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  RETURN_IF_ERROR(context.maps->Delete(snapshot->id()));
  if (context.localization != nullptr) context.localization->ForgetMap(snapshot->id());
  return v1::DeleteMapResponse();
}

absl::StatusOr<v1::UploadResult> HandleUploadGridmap(ServerContext& context,
                                                     const GridmapUpload& upload,
                                                     const UploadProgressFn& progress) {
  const v1::UploadHeader& header = upload.header;
  ASSIGN_OR_RETURN(core::SnapshotPtr before, context.maps->Get(header.map()));
  progress(Progress("decoding", 5));
  gr2to::GridmapSource source;
  source.yaml = header.yaml();
  source.data = upload.data;
  source.occupancy_array = header.format() == v1::GRIDMAP_FORMAT_OCCUPANCY_ARRAY;
  source.width = header.width();
  source.height = header.height();
  source.resolution = header.resolution();
  source.origin_x = header.origin().x();
  source.origin_y = header.origin().y();
  source.origin_yaw = header.origin().yaw();
  const config::Gr2ToOptions options = gr2to::WithDefaults(context.config.gr2to());
  ASSIGN_OR_RETURN(gr2to::DecodedGridmap decoded, gr2to::DecodeGridmap(source, options));

  // Gr2To, its stages mapped onto 10-90% of the upload.
  std::optional<v1::Topology> topology;
  std::shared_ptr<const map::TopologyData> decoded_topology;
  double seconds = 0;
  if (!header.skip_segmentation()) {
    const auto start = std::chrono::steady_clock::now();
    ASSIGN_OR_RETURN(gr2to::Result result,
                     gr2to::Segment(decoded.grid, options, gr2to::Wanted(),
                                    [&](const char* stage, double fraction) {
                                      progress(Progress(stage, 10 + 80 * fraction));
                                    }));
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    topology = gr2to::ToTopologyProto(result, true);
    ASSIGN_OR_RETURN(decoded_topology, map::DecodeTopology(*topology));
  }

  progress(Progress("storing", 92));
  v1::UploadResult result;
  ASSIGN_OR_RETURN(
      core::SnapshotPtr after,
      context.maps->Mutate(before->id(), [&](const core::MapSnapshot& snapshot)
                                             -> absl::StatusOr<storage::MapChange> {
        storage::GridmapBlob blob;
        const int revision = snapshot.info().gridmap().revision() + 1;
        blob.info = DescribeGridmap(decoded, upload, revision);
        blob.yaml = header.yaml();
        blob.data = upload.data;
        if (!topology.has_value()) {
          storage::MapChange change;
          change.delta.set_cause("upload");
          change.gridmap = std::move(blob);
          return change;
        }
        topology->set_gridmap_revision(revision);
        ASSIGN_OR_RETURN(map::TopologyReplacement replacement,
                         map::ReplaceTopology(snapshot, *topology, *decoded_topology,
                                              std::move(blob), NewId));
        result.set_names_kept(replacement.names_kept);
        result.clear_names_dropped();
        for (const std::string& name : replacement.names_dropped) result.add_names_dropped(name);
        return std::move(replacement.change);
      }));
  *result.mutable_map() = after->info();
  result.set_places(static_cast<int>(after->places().size()));
  result.set_doors(static_cast<int>(after->connections().size()));
  result.set_segmentation_seconds(seconds);
  progress(Progress("done", 100));
  return result;
}

absl::StatusOr<storage::GridmapBlob> HandleDownloadGridmap(
    ServerContext& context, const v1::DownloadGridmapRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  return context.maps->LoadGridmap(snapshot->id());
}

absl::StatusOr<v1::GetTopologyResponse> HandleGetTopology(
    ServerContext& context, const v1::GetTopologyRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  const map::TopologyData* topology = snapshot->topology();
  if (topology == nullptr) {
    return absl::FailedPreconditionError(absl::StrCat(
        "map ", snapshot->info().name(), " has no topological map yet: upload a gridmap"));
  }
  v1::GetTopologyResponse response;
  *response.mutable_topology() = topology->topology;
  if (!request.omit_labels()) {
    cv::Mat labels(topology->frame.height, topology->frame.width, CV_16U,
                   const_cast<uint16_t*>(topology->labels.data()));
    response.mutable_topology()->set_labels_png(imaging::EncodePng(labels));
  }
  return response;
}

absl::StatusOr<v1::RenderMapResponse> HandleRenderMap(ServerContext& context,
                                                      const v1::RenderMapRequest& request) {
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  ASSIGN_OR_RETURN(gr2to::DecodedGridmap decoded, LoadStoredGridmap(context, *snapshot));
  v1::RenderMapResponse response;
  if (request.grid_only()) {
    response.set_png(gr2to::EncodePng(gr2to::GridPicture(decoded.grid)));
    return response;
  }

  gr2to::RenderInput input;
  input.grid = &decoded.grid;
  cv::Mat labels;
  const map::TopologyData* topology = snapshot->topology();
  if (topology != nullptr && topology->frame.width == decoded.grid.frame.width &&
      topology->frame.height == decoded.grid.frame.height) {
    labels = cv::Mat(topology->frame.height, topology->frame.width, CV_16U,
                     const_cast<uint16_t*>(topology->labels.data()));
    input.labels = &labels;
  }
  auto segment = [](const v1::Wall& wall) {
    gr2to::WallSegment out;
    out.start = {wall.start().x(), wall.start().y()};
    out.end = {wall.end().x(), wall.end().y()};
    out.existence = wall.existence();
    return out;
  };
  int index = 0;
  for (const auto& [id, place] : snapshot->places()) {
    gr2to::RenderPlace out;
    out.index = ++index;
    out.labels.assign(place.vertices().begin(), place.vertices().end());
    if (!request.hide_names()) out.name = place.words().empty() ? "" : map::DisplayName(place);
    out.center = map::ToVec2(place.center());
    for (const v1::Wall& wall : place.walls()) out.walls.push_back(segment(wall));
    input.places.push_back(std::move(out));
  }
  for (const auto& [id, connection] : snapshot->connections()) {
    gr2to::Door door;
    door.center = map::ToVec2(connection.door().center());
    door.jamb_a = map::ToVec2(connection.door().jamb_a());
    door.jamb_b = map::ToVec2(connection.door().jamb_b());
    if (!connection.door().has_jamb_a()) door.jamb_a = door.jamb_b = door.center;
    door.real = connection.door().existence() >= 0.5;
    input.doors.push_back(door);
  }
  gr2to::VoronoiGraph voronoi;
  if (request.draw_voronoi() && topology != nullptr) {
    for (const auto& node : topology->topology.voronoi().nodes()) {
      voronoi.nodes.push_back({map::ToVec2(node.position()), node.clearance(), node.degree()});
    }
    for (const auto& edge : topology->topology.voronoi().edges()) {
      if (edge.node_a() < 0 || edge.node_b() < 0 ||
          edge.node_a() >= static_cast<int>(voronoi.nodes.size()) ||
          edge.node_b() >= static_cast<int>(voronoi.nodes.size())) {
        continue;
      }
      voronoi.edges.push_back({edge.node_a(), edge.node_b(), edge.length()});
    }
    input.voronoi = &voronoi;
  }
  response.set_png(gr2to::EncodePng(gr2to::Render(input)));
  return response;
}

absl::StatusOr<WatchStart> HandleWatchStart(ServerContext& context,
                                            const v1::WatchRequest& request) {
  if (request.from_version() < 0) return absl::InvalidArgumentError("from_version is negative");
  ASSIGN_OR_RETURN(core::SnapshotPtr before, context.maps->Get(request.map()));
  WatchStart start;
  start.map_id = before->id();
  // Subscribe first, then read the map: nothing committed in between is lost.
  start.subscription = context.events->Subscribe(start.map_id, request.include_poses());
  absl::StatusOr<core::SnapshotPtr> now = context.maps->Get(start.map_id);
  if (!now.ok()) {  // deleted meanwhile
    context.events->Unsubscribe(start.subscription);
    return now.status();
  }
  const core::SnapshotPtr current = *std::move(now);
  start.version = current->version();
  if (request.from_version() > start.version) {
    context.events->Unsubscribe(start.subscription);
    return absl::InvalidArgumentError(absl::StrCat("map ", current->info().name(),
                                                   " is at version ", start.version,
                                                   ", not ", request.from_version(), " yet"));
  }
  bool replayed = false;
  if (request.from_version() > 0) {
    absl::StatusOr<std::vector<storage::ChangeRecord>> changes = context.maps->History(
        start.map_id, request.from_version(),
        static_cast<int>(start.version - request.from_version()));
    if (changes.ok()) {
      // Only a gapless history replays; a trimmed one falls back to a snapshot.
      int64_t expected = request.from_version() + 1;
      bool gapless = true;
      for (const storage::ChangeRecord& change : *changes) {
        gapless &= change.delta.version() == expected++;
      }
      if (gapless && expected == start.version + 1) {
        for (const storage::ChangeRecord& change : *changes) {
          v1::WatchResponse event;
          *event.mutable_delta() = change.delta;
          start.backlog.push_back(std::move(event));
        }
        replayed = true;
      }
    }
  }
  if (!replayed) {
    v1::WatchResponse event;
    v1::MapSnapshot* snapshot = event.mutable_snapshot();
    *snapshot->mutable_info() = current->info();
    for (const auto& [id, place] : current->places()) *snapshot->add_places() = place;
    for (const auto& [id, c] : current->connections()) *snapshot->add_connections() = c;
    for (const auto& [id, o] : current->objects()) *snapshot->add_objects() = o;
    start.backlog.push_back(std::move(event));
  }
  for (v1::AskForName& ask : context.events->OpenAsks(start.map_id)) {
    v1::WatchResponse event;
    *event.mutable_ask_for_name() = std::move(ask);
    start.backlog.push_back(std::move(event));
  }
  return start;
}

}  // namespace hyselam::handlers
