#include "server/service/services.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "server/common/logging.h"
#include "server/handlers/conversation_handlers.h"
#include "server/handlers/localization_handlers.h"
#include "server/handlers/map_handlers.h"
#include "server/handlers/object_handlers.h"
#include "server/handlers/place_handlers.h"
#include "server/handlers/robot_handlers.h"
#include "server/service/grpc_status.h"

namespace hyselam::service {
namespace {

// Logs and counts the outcome of one call: failures the client caused at
// debug level, server faults as errors.
void LogOutcome(const ServerContext& context, const char* rpc, const absl::Status& status,
                std::chrono::steady_clock::time_point start) {
  const double millis = std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - start)
                            .count();
  if (context.metrics != nullptr) context.metrics->RecordRpc(rpc, status.code(), millis / 1000);
  if (status.ok()) {
    LOG_DEBUG << rpc << " ok in " << millis << " ms";
    return;
  }
  switch (status.code()) {
    case absl::StatusCode::kInternal:
    case absl::StatusCode::kDataLoss:
    case absl::StatusCode::kUnknown:
      LOG_ERROR << rpc << " failed: " << status;
      break;
    default:
      LOG_DEBUG << rpc << " refused in " << millis << " ms: " << status;
  }
}

// Checks the caller's token and role for `rpc`; a refusal is returned as
// it should reach the client, and written to the audit log with the peer
// (never the token).
absl::Status Admit(const ServerContext& context, const Authorizer& authorizer,
                   const grpc::ServerContext& call, const char* rpc, Principal* who) {
  absl::StatusOr<Principal> principal = authorizer.Check(call, rpc);
  if (!principal.ok()) {
    if (context.metrics != nullptr) context.metrics->RecordRpc(rpc, principal.status().code(), 0);
    LOG_WARNING << "audit: refused " << rpc << " from " << call.peer() << ": "
                << principal.status().message();
    return principal.status();
  }
  *who = std::move(*principal);
  return absl::OkStatus();
}

// The audit line of a call that may change something: who did what, and
// how it ended.
void Audit(const Authorizer& authorizer, const Principal& who, const char* rpc,
           const absl::Status& status) {
  if (!authorizer.enabled() || IsReadRpc(rpc)) return;
  LOG_INFO << "audit: " << who.subject << " (" << RoleName(who.role) << ") " << rpc << ": "
           << (status.ok() ? "ok" : absl::StatusCodeToString(status.code()));
}

template <typename Request, typename Response, typename Handler>
grpc::Status Unary(const char* rpc, grpc::ServerContext* call, ServerContext* context,
                   const Authorizer& authorizer, Handler handler, const Request& request,
                   Response* response) {
  const auto start = std::chrono::steady_clock::now();
  Principal who;
  if (absl::Status admitted = Admit(*context, authorizer, *call, rpc, &who); !admitted.ok()) {
    return ToGrpcStatus(admitted);
  }
  if (call->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
  absl::StatusOr<Response> result = handler(*context, request);
  LogOutcome(*context, rpc, result.status(), start);
  Audit(authorizer, who, rpc, result.status());
  if (!result.ok()) return ToGrpcStatus(result.status());
  *response = std::move(*result);
  return grpc::Status::OK;
}

#define HYSELAM_UNARY(Service, Rpc)                                                      \
  grpc::Status Service::Rpc(grpc::ServerContext* call, const v1::Rpc##Request* request, \
                            v1::Rpc##Response* response) {                               \
    return Unary(#Rpc, call, context_, *authorizer_, handlers::Handle##Rpc, *request,    \
                 response);                                                              \
  }

// For the streaming methods: returns the refusal from the enclosing method.
#define HYSELAM_ADMIT(call, rpc, who)                                             \
  Principal who;                                                                  \
  if (absl::Status admitted = Admit(*context_, *authorizer_, *(call), rpc, &who);  \
      !admitted.ok()) {                                                            \
    return ToGrpcStatus(admitted);                                                \
  }

}  // namespace

// --- MapService ------------------------------------------------------------

HYSELAM_UNARY(MapServiceImpl, CreateMap)
HYSELAM_UNARY(MapServiceImpl, ListMaps)
HYSELAM_UNARY(MapServiceImpl, GetMap)
HYSELAM_UNARY(MapServiceImpl, DeleteMap)
HYSELAM_UNARY(MapServiceImpl, GetTopology)
HYSELAM_UNARY(MapServiceImpl, RenderMap)

grpc::Status MapServiceImpl::UploadGridmap(
    grpc::ServerContext* call,
    grpc::ServerReaderWriter<v1::UploadGridmapResponse, v1::UploadGridmapRequest>* stream) {
  const auto start = std::chrono::steady_clock::now();
  HYSELAM_ADMIT(call, "UploadGridmap", who);
  const int64_t limit = context_->config.limits().max_upload_bytes();
  handlers::GridmapUpload upload;
  v1::UploadGridmapRequest request;
  if (!stream->Read(&request) || !request.has_header()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "an upload must start with its header");
  }
  upload.header = request.header();
  const int64_t expected = upload.header.total_bytes();
  if (expected > limit) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        absl::StrCat("the upload of ", expected,
                                     " bytes is over the limit of ", limit, " bytes"));
  }
  if (expected > 0) upload.data.reserve(static_cast<size_t>(expected));
  int last_reported = 0;
  while (stream->Read(&request)) {
    if (!request.has_chunk() && request.part_case() != v1::UploadGridmapRequest::kChunk) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "only data chunks may follow the upload header");
    }
    if (static_cast<int64_t>(upload.data.size() + request.chunk().size()) > limit) {
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          absl::StrCat("the upload is over the limit of ", limit, " bytes"));
    }
    upload.data.append(request.chunk());
    if (expected > 0) {
      const int percent = static_cast<int>(5.0 * upload.data.size() / expected);
      if (percent > last_reported) {
        last_reported = percent;
        v1::UploadGridmapResponse progress;
        progress.mutable_progress()->set_stage("receiving");
        progress.mutable_progress()->set_percent(percent);
        stream->Write(progress);
      }
    }
  }
  if (call->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
  absl::StatusOr<v1::UploadResult> result = handlers::HandleUploadGridmap(
      *context_, upload, [stream](const v1::UploadProgress& progress) {
        v1::UploadGridmapResponse message;
        *message.mutable_progress() = progress;
        stream->Write(message);
      });
  LogOutcome(*context_, "UploadGridmap", result.status(), start);
  Audit(*authorizer_, who, "UploadGridmap", result.status());
  if (!result.ok()) return ToGrpcStatus(result.status());
  v1::UploadGridmapResponse message;
  *message.mutable_result() = std::move(*result);
  stream->Write(message);
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::DownloadGridmap(
    grpc::ServerContext* call, const v1::DownloadGridmapRequest* request,
    grpc::ServerWriter<v1::DownloadGridmapResponse>* writer) {
  const auto start = std::chrono::steady_clock::now();
  HYSELAM_ADMIT(call, "DownloadGridmap", who);
  absl::StatusOr<storage::GridmapBlob> blob =
      handlers::HandleDownloadGridmap(*context_, *request);
  LogOutcome(*context_, "DownloadGridmap", blob.status(), start);
  if (!blob.ok()) return ToGrpcStatus(blob.status());
  v1::DownloadGridmapResponse message;
  *message.mutable_info() = blob->info;
  writer->Write(message);
  if (!blob->yaml.empty()) {
    message.set_yaml(blob->yaml);
    writer->Write(message);
  }
  constexpr size_t kChunk = 1 << 20;
  for (size_t at = 0; at < blob->data.size(); at += kChunk) {
    message.set_chunk(blob->data.substr(at, kChunk));
    if (!writer->Write(message)) break;
  }
  return grpc::Status::OK;
}

grpc::Status MapServiceImpl::Watch(grpc::ServerContext* call, const v1::WatchRequest* request,
                                  grpc::ServerWriter<v1::WatchResponse>* writer) {
  const auto start_time = std::chrono::steady_clock::now();
  HYSELAM_ADMIT(call, "Watch", who);
  absl::StatusOr<handlers::WatchStart> start = handlers::HandleWatchStart(*context_, *request);
  LogOutcome(*context_, "Watch", start.status(), start_time);
  if (!start.ok()) return ToGrpcStatus(start.status());
  core::EventHub& events = *context_->events;
  const std::shared_ptr<core::EventHub::Subscription> subscription = start->subscription;
  int64_t version = start->version;
  bool open = true;
  for (const v1::WatchResponse& event : start->backlog) {
    if (!(open = writer->Write(event))) break;
  }
  // Polls so that a cancelled call or a shutdown ends the stream promptly.
  constexpr int kPollMillis = 200;
  grpc::Status outcome = grpc::Status::OK;
  while (open && !call->IsCancelled()) {
    std::optional<v1::WatchResponse> event = subscription->Next(kPollMillis);
    if (!event.has_value()) {
      if (subscription->dropped()) {
        outcome = grpc::Status(
            grpc::StatusCode::RESOURCE_EXHAUSTED,
            absl::StrCat("the watcher fell behind and was dropped; watch again from version ",
                         version));
        break;
      }
      continue;
    }
    if (event->has_delta()) {
      if (event->delta().version() <= version) continue;  // already sent
      version = event->delta().version();
    }
    open = writer->Write(*event);
  }
  events.Unsubscribe(subscription);
  return outcome;
}

// --- PlaceService ----------------------------------------------------------

HYSELAM_UNARY(PlaceServiceImpl, AddPlace)
HYSELAM_UNARY(PlaceServiceImpl, GetPlace)
HYSELAM_UNARY(PlaceServiceImpl, ListPlaces)
HYSELAM_UNARY(PlaceServiceImpl, FindPlaces)
HYSELAM_UNARY(PlaceServiceImpl, PlaceAt)
HYSELAM_UNARY(PlaceServiceImpl, RenamePlace)
HYSELAM_UNARY(PlaceServiceImpl, AddName)
HYSELAM_UNARY(PlaceServiceImpl, RemoveName)
HYSELAM_UNARY(PlaceServiceImpl, ConfirmName)
HYSELAM_UNARY(PlaceServiceImpl, DeletePlace)
HYSELAM_UNARY(PlaceServiceImpl, SplitPlace)
HYSELAM_UNARY(PlaceServiceImpl, Connect)
HYSELAM_UNARY(PlaceServiceImpl, Disconnect)
HYSELAM_UNARY(PlaceServiceImpl, SetDoorState)
HYSELAM_UNARY(PlaceServiceImpl, Neighbours)
HYSELAM_UNARY(PlaceServiceImpl, Route)
HYSELAM_UNARY(PlaceServiceImpl, ListUnnamed)

// --- RobotService ----------------------------------------------------------

HYSELAM_UNARY(RobotServiceImpl, RegisterRobot)
HYSELAM_UNARY(RobotServiceImpl, GetRobot)
HYSELAM_UNARY(RobotServiceImpl, ListRobots)
HYSELAM_UNARY(RobotServiceImpl, ReportPose)
HYSELAM_UNARY(RobotServiceImpl, ListVisits)
HYSELAM_UNARY(RobotServiceImpl, WhereWas)
HYSELAM_UNARY(RobotServiceImpl, RobotsInPlace)

grpc::Status RobotServiceImpl::StreamPoses(grpc::ServerContext* call,
                                           grpc::ServerReader<v1::ReportPoseRequest>* reader,
                                           v1::StreamPosesResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  HYSELAM_ADMIT(call, "StreamPoses", who);
  v1::ReportPoseRequest request;
  while (reader->Read(&request)) {
    absl::StatusOr<v1::ReportPoseResponse> result =
        handlers::HandleReportPose(*context_, request);
    if (!result.ok()) {
      LogOutcome(*context_, "StreamPoses", result.status(), start);
      return ToGrpcStatus(absl::Status(
          result.status().code(),
          absl::StrCat("pose ", response->accepted() + 1, ": ", result.status().message())));
    }
    response->set_accepted(response->accepted() + 1);
    *response->mutable_last() = result->pose();
  }
  LogOutcome(*context_, "StreamPoses", absl::OkStatus(), start);
  return grpc::Status::OK;
}

// --- ConversationService -------------------------------------------------

HYSELAM_UNARY(ConversationServiceImpl, Parse)
HYSELAM_UNARY(ConversationServiceImpl, Converse)
HYSELAM_UNARY(ConversationServiceImpl, UndoMerge)
HYSELAM_UNARY(ConversationServiceImpl, ListDescriptions)

// --- ObjectService ---------------------------------------------------------

HYSELAM_UNARY(ObjectServiceImpl, AddObject)
HYSELAM_UNARY(ObjectServiceImpl, GetObject)
HYSELAM_UNARY(ObjectServiceImpl, ListObjects)
HYSELAM_UNARY(ObjectServiceImpl, LocateObject)
HYSELAM_UNARY(ObjectServiceImpl, ObjectsNear)
HYSELAM_UNARY(ObjectServiceImpl, MoveObject)
HYSELAM_UNARY(ObjectServiceImpl, RemoveObject)
HYSELAM_UNARY(ObjectServiceImpl, ListDictionary)
HYSELAM_UNARY(ObjectServiceImpl, PutDictionaryEntry)

// --- LocalizationService ---------------------------------------------------

HYSELAM_UNARY(LocalizationServiceImpl, AddSignature)
HYSELAM_UNARY(LocalizationServiceImpl, Classify)
HYSELAM_UNARY(LocalizationServiceImpl, GetClassifier)

grpc::Status LocalizationServiceImpl::Train(grpc::ServerContext* call,
                                            const v1::TrainRequest* request,
                                            grpc::ServerWriter<v1::TrainResponse>* writer) {
  const auto start = std::chrono::steady_clock::now();
  HYSELAM_ADMIT(call, "Train", who);
  if (call->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
  // One message per stage or whole percent: enough for a progress bar.
  std::string last_stage;
  int last_percent = -1;
  absl::StatusOr<v1::ClassifierInfo> result = handlers::HandleTrain(
      *context_, *request, [&](const v1::TrainProgress& progress) {
        const int percent = static_cast<int>(progress.percent());
        if (progress.stage() == last_stage && percent == last_percent) return;
        last_stage = progress.stage();
        last_percent = percent;
        v1::TrainResponse message;
        *message.mutable_progress() = progress;
        writer->Write(message);
      });
  LogOutcome(*context_, "Train", result.status(), start);
  Audit(*authorizer_, who, "Train", result.status());
  if (!result.ok()) return ToGrpcStatus(result.status());
  v1::TrainResponse message;
  *message.mutable_result() = std::move(*result);
  writer->Write(message);
  return grpc::Status::OK;
}

}  // namespace hyselam::service
