#include "server/service/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <chrono>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "server/common/logging.h"
#include "server/common/status_macros.h"
#include "server/localization/options.h"
#include "server/service/services.h"

namespace hyselam::service {

struct HyselamServer::Parts {
  std::unique_ptr<storage::Store> store;
  std::unique_ptr<core::MapRegistry> maps;
  std::unique_ptr<core::RobotRegistry> robots;
  std::unique_ptr<core::EventHub> events;
  std::unique_ptr<core::LocalizationRegistry> localization;
  std::unique_ptr<MapServiceImpl> map_service;
  std::unique_ptr<PlaceServiceImpl> place_service;
  std::unique_ptr<RobotServiceImpl> robot_service;
  std::unique_ptr<ConversationServiceImpl> conversation_service;
  std::unique_ptr<ObjectServiceImpl> object_service;
  std::unique_ptr<LocalizationServiceImpl> localization_service;
};

absl::StatusOr<std::unique_ptr<HyselamServer>> HyselamServer::Start(
    config::ServerConfig config) {
  LogLevel level;
  if (!ParseLogLevel(config.log_level(), &level)) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown log level '", config.log_level(), "'"));
  }
  SetLogLevel(level);
  std::unique_ptr<HyselamServer> server(new HyselamServer());
  server->parts_ = std::make_unique<Parts>();
  Parts& parts = *server->parts_;

  const std::filesystem::path db_path(config.db());
  if (db_path.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(db_path.parent_path(), error);
  }
  ASSIGN_OR_RETURN(parts.store, storage::OpenSqliteStore(config.db()));
  parts.maps = std::make_unique<core::MapRegistry>(parts.store.get());
  RETURN_IF_ERROR(parts.maps->LoadAll());
  parts.robots = std::make_unique<core::RobotRegistry>(parts.store.get(), parts.maps.get());
  RETURN_IF_ERROR(parts.robots->LoadAll());
  parts.events = std::make_unique<core::EventHub>(config.limits().watch_buffer());
  parts.events->Attach(parts.maps.get(), parts.robots.get());
  // The history Watch replays: the last `watch_history` changes per map
  // (merges older than that can no longer be undone either).
  const int64_t history = config.limits().watch_history();
  storage::Store* store = parts.store.get();
  parts.maps->AddListener([store, history](const core::SnapshotPtr& snapshot,
                                           const v1::MapDelta& delta) {
    constexpr int64_t kTrimEvery = 64;
    if (delta.version() % kTrimEvery == 0 && delta.version() > history) {
      absl::Status trimmed = store->TrimChanges(snapshot->id(), delta.version() - history);
      if (!trimmed.ok()) {
        LOG_WARNING << "trimming the history failed: " << trimmed;
      }
    }
  });
  ASSIGN_OR_RETURN(parts.localization,
                   core::LocalizationRegistry::Create(
                       parts.store.get(), localization::WithDefaults(config.localization())));

  server->context_ = std::make_unique<core::ServerContext>();
  core::ServerContext& context = *server->context_;
  context.config = config;
  context.store = parts.store.get();
  context.maps = parts.maps.get();
  context.robots = parts.robots.get();
  context.events = parts.events.get();
  context.localization = parts.localization.get();

  parts.map_service = std::make_unique<MapServiceImpl>(&context);
  parts.place_service = std::make_unique<PlaceServiceImpl>(&context);
  parts.robot_service = std::make_unique<RobotServiceImpl>(&context);
  parts.conversation_service = std::make_unique<ConversationServiceImpl>(&context);
  parts.object_service = std::make_unique<ObjectServiceImpl>(&context);
  parts.localization_service = std::make_unique<LocalizationServiceImpl>(&context);

  grpc::EnableDefaultHealthCheckService(true);
  if (config.reflection()) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen(), grpc::InsecureServerCredentials(),
                           &server->port_);
  const int max_message = static_cast<int>(config.limits().max_message_bytes());
  builder.SetMaxReceiveMessageSize(max_message);
  builder.SetMaxSendMessageSize(max_message);
  builder.RegisterService(parts.map_service.get());
  builder.RegisterService(parts.place_service.get());
  builder.RegisterService(parts.robot_service.get());
  builder.RegisterService(parts.conversation_service.get());
  builder.RegisterService(parts.object_service.get());
  builder.RegisterService(parts.localization_service.get());
  server->server_ = builder.BuildAndStart();
  if (server->server_ == nullptr || server->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", config.listen()));
  }
  server->StartMaintenance();
  server->server_->GetHealthCheckService()->SetServingStatus(true);
  LOG_INFO << "hyselamd serving on port " << server->port_ << " with database "
           << config.db();
  return server;
}

void HyselamServer::StartMaintenance() {
  maintenance_ = std::thread([this] {
    const int64_t retention_nanos =
        int64_t{context_->config.limits().visit_retention_days()} * 24 * 3600 * 1'000'000'000;
    std::unique_lock<std::mutex> lock(maintenance_mutex_);
    while (!stopping_) {
      const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
      absl::Status pruned = context_->store->PruneVisits(now - retention_nanos);
      if (!pruned.ok()) {
        LOG_WARNING << "pruning old visits failed: " << pruned;
      }
      maintenance_wake_.wait_for(lock, std::chrono::minutes(10), [this] { return stopping_; });
    }
  });
}

void HyselamServer::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  {
    std::lock_guard<std::mutex> lock(maintenance_mutex_);
    stopping_ = true;
  }
  maintenance_wake_.notify_all();
  if (maintenance_.joinable()) maintenance_.join();
  server_->GetHealthCheckService()->SetServingStatus(false);
  const auto grace = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(context_->config.shutdown_grace_seconds()));
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  server_->Wait();
  // Registries before the store they write to.
  parts_->localization.reset();
  parts_->robots.reset();
  parts_->maps.reset();
  parts_->events.reset();
  parts_->store.reset();
  LOG_INFO << "hyselamd stopped";
}

HyselamServer::~HyselamServer() {
  if (server_ != nullptr) Shutdown();
}

}  // namespace hyselam::service
