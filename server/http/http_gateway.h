// The HTTP port: a read-only JSON view of the API, the live event stream
// (server-sent events from the same change stream as Watch), /metrics in
// the Prometheus text format and the web viewer's static files
// (docs/http.md).
//
// Every JSON route calls the handler of the RPC it mirrors (GET
// /api/v1/maps/{map} is GetMap) and writes its response with protobuf's
// JSON printer: nothing is computed twice. Only GET and HEAD are served;
// other methods get 405, requests over limits.max_http_request_bytes 413,
// unknown paths 404, and a static path that leaves the viewer's folder is
// refused (404, the same as a missing file, so nothing is learnt about
// the disk).
//
// Thread-safety: Start and Stop from one thread; requests are served on
// the gateway's own thread pool.
#ifndef HYSELAM_SERVER_HTTP_HTTP_GATEWAY_H_
#define HYSELAM_SERVER_HTTP_HTTP_GATEWAY_H_

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/core/server_context.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace hyselam::http {

// Admits a request: `authorization` is its Authorization header (or the
// access_token query parameter, for EventSource, which cannot set
// headers), nullopt when it had none; `rpc` the RPC the route mirrors
// ("GetMap"; "Metrics" for /metrics). UNAUTHENTICATED or PERMISSION_DENIED
// refuse it.
using AdmitFn = std::function<absl::Status(
    std::optional<absl::string_view> authorization, absl::string_view rpc)>;

// "127.0.0.1:8080" -> ("127.0.0.1", 8080); "[::1]:0" -> ("::1", 0); a
// bare port, "8080" or ":8080", is on loopback. INVALID_ARGUMENT for
// anything else.
absl::StatusOr<std::pair<std::string, int>> SplitHostPort(
    absl::string_view address);

// The file under `root` that `path` ("/", "/viewer.js") names, or nullopt
// when it names none: a ".." or "." segment, a backslash, a NUL, or a
// resolved path (symbolic links followed) outside `root`. "/" is
// index.html.
std::optional<std::string> ResolveStaticPath(const std::string& root,
                                             absl::string_view path);

class HttpGateway {
 public:
  // Binds context->config.http_listen() and starts serving. HTTPS when the
  // config has TLS files. UNAVAILABLE when the address cannot be bound.
  // REQUIRES: `context` outlives the gateway; its config has defaults.
  static absl::StatusOr<std::unique_ptr<HttpGateway>> Start(
      core::ServerContext* context, AdmitFn admit);

  ~HttpGateway();

  int port() const { return port_; }
  // Event streams open now.
  int open_streams() const { return open_streams_.load(); }

  // Ends the event streams (each within its poll interval) and stops
  // serving. Idempotent.
  void Stop();

 private:
  HttpGateway() = default;
  void AddRoutes();
  // Admits, times and counts a request to `route`, then runs `serve`.
  void Serve(const char* route, const char* rpc,
             const httplib::Request& request, httplib::Response& response,
             const std::function<absl::Status(httplib::Response&)>& serve);
  absl::Status ServeEvents(const httplib::Request& request,
                           httplib::Response& response);
  void ServeStatic(const httplib::Request& request,
                   httplib::Response& response);

  core::ServerContext* context_ = nullptr;
  AdmitFn admit_;
  std::string root_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<int> open_streams_{0};
};

}  // namespace hyselam::http

#endif  // HYSELAM_SERVER_HTTP_HTTP_GATEWAY_H_
