// The daemon's gRPC server with everything it serves: the store, the
// registries and the services. Used by hyselamd and by tests.
#ifndef HYSELAM_SERVER_SERVICE_SERVER_H_
#define HYSELAM_SERVER_SERVICE_SERVER_H_

#include <grpcpp/server.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "server/core/server_context.h"

namespace hyselam::service {

class HyselamServer {
 public:
  // Opens config.db() (creating it and its folder when missing), loads the
  // maps and robots, and starts listening on config.listen() (a port of 0
  // picks a free one). REQUIRES: config has defaults filled in.
  static absl::StatusOr<std::unique_ptr<HyselamServer>> Start(config::ServerConfig config);

  ~HyselamServer();

  // The port actually bound.
  int port() const { return port_; }
  // The HTTP port bound, 0 when HTTP is off.
  int http_port() const;
  core::ServerContext& context() { return *context_; }

  // Reads the tokens file again; on an error the tokens in use stay.
  absl::Status ReloadTokens();

  // Reports NOT_SERVING on the health service, lets calls in flight finish
  // for up to the configured grace period, cancels the rest, and closes the
  // database. Idempotent.
  void Shutdown();

 private:
  HyselamServer() = default;
  // Prunes visits older than the retention now and every 10 minutes.
  void StartMaintenance();

  struct Parts;
  std::unique_ptr<Parts> parts_;
  std::unique_ptr<core::ServerContext> context_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool shut_down_ = false;
  std::thread maintenance_;
  std::mutex maintenance_mutex_;
  std::condition_variable maintenance_wake_;
  bool stopping_ = false;  // GUARDED_BY(maintenance_mutex_)
};

}  // namespace hyselam::service

#endif  // HYSELAM_SERVER_SERVICE_SERVER_H_
