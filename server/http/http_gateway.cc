#include "server/http/http_gateway.h"

#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "google/protobuf/util/json_util.h"
#include "server/common/logging.h"
#include "server/handlers/conversation_handlers.h"
#include "server/handlers/map_handlers.h"
#include "server/handlers/object_handlers.h"
#include "server/handlers/place_handlers.h"
#include "server/handlers/robot_handlers.h"

#ifndef HYSELAM_WEB_ROOT
#define HYSELAM_WEB_ROOT ""
#endif

namespace hyselam::http {
namespace {

using Clock = std::chrono::steady_clock;

// How often a waiting event stream looks at the server stopping, and how
// long it stays silent before a comment line that finds dead connections.
constexpr int kPollMillis = 200;
constexpr auto kKeepAlive = std::chrono::seconds(15);

// The HTTP status of an absl status code (as Google's API mapping has it).
int HttpStatus(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kOk:
      return 200;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kOutOfRange:
    case absl::StatusCode::kFailedPrecondition:
      return 400;
    case absl::StatusCode::kUnauthenticated:
      return 401;
    case absl::StatusCode::kPermissionDenied:
      return 403;
    case absl::StatusCode::kNotFound:
      return 404;
    case absl::StatusCode::kAlreadyExists:
    case absl::StatusCode::kAborted:
      return 409;
    case absl::StatusCode::kResourceExhausted:
      return 429;
    case absl::StatusCode::kCancelled:
      return 499;
    case absl::StatusCode::kUnimplemented:
      return 501;
    case absl::StatusCode::kUnavailable:
      return 503;
    case absl::StatusCode::kDeadlineExceeded:
      return 504;
    default:
      return 500;
  }
}

// The length of the valid UTF-8 sequence at the start of `text`, 0 when
// it does not start with one.
size_t Utf8Length(absl::string_view text) {
  const auto byte = [&](size_t i) {
    return static_cast<unsigned char>(text[i]);
  };
  const unsigned char lead = byte(0);
  size_t length = lead < 0x80                   ? 1
                  : lead >= 0xc2 && lead < 0xe0 ? 2
                  : lead >= 0xe0 && lead < 0xf0 ? 3
                  : lead >= 0xf0 && lead < 0xf5 ? 4
                                                : 0;
  if (length == 0 || length > text.size()) return 0;
  for (size_t i = 1; i < length; ++i) {
    if ((byte(i) & 0xc0) != 0x80) return 0;
  }
  // Overlong three- and four-byte forms, surrogates, beyond U+10FFFF.
  if (length == 3 &&
      ((lead == 0xe0 && byte(1) < 0xa0) || (lead == 0xed && byte(1) >= 0xa0))) {
    return 0;
  }
  if (length == 4 &&
      ((lead == 0xf0 && byte(1) < 0x90) || (lead == 0xf4 && byte(1) >= 0x90))) {
    return 0;
  }
  return length;
}

// A JSON string of `text`; bytes that are not UTF-8 (a decoded "%FF" in a
// path echoed back) become U+FFFD, so the body stays valid JSON.
std::string JsonString(absl::string_view text) {
  std::string out = "\"";
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t length = Utf8Length(text.substr(i));
    if (length == 0) {
      out += "\\ufffd";
      ++i;
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20) {
      absl::StrAppend(&out, "\\u00", absl::Hex(c, absl::kZeroPad2));
      ++i;
    } else {
      out.append(text.data() + i, length);
      i += length;
    }
  }
  return out + "\"";
}

void WriteError(httplib::Response& response, int status, absl::string_view code,
                absl::string_view message) {
  response.status = status;
  response.set_content(
      absl::StrCat("{\"error\":{\"code\":", JsonString(code),
                   ",\"message\":", JsonString(message), "}}\n"),
      "application/json");
}

void WriteError(httplib::Response& response, const absl::Status& status) {
  WriteError(response, HttpStatus(status.code()),
             absl::StatusCodeToString(status.code()), status.message());
}

google::protobuf::util::JsonPrintOptions JsonOptions() {
  google::protobuf::util::JsonPrintOptions options;
  // The viewer reads every field; a zero left out would be undefined there.
  options.always_print_primitive_fields = true;
  return options;
}

absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message) {
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(
      message, &json, JsonOptions());
  if (!status.ok()) return absl::InternalError(std::string(status.message()));
  return json;
}

// Runs a unary handler and writes its response as JSON.
template <typename Response>
absl::Status WriteJson(absl::StatusOr<Response> result,
                       httplib::Response& response) {
  if (!result.ok()) return result.status();
  absl::StatusOr<std::string> json = ToJson(*result);
  if (!json.ok()) return json.status();
  response.set_content(*json + "\n", "application/json");
  return absl::OkStatus();
}

bool Flag(const httplib::Request& request, const char* name, bool otherwise) {
  if (!request.has_param(name)) return otherwise;
  const std::string value = request.get_param_value(name);
  return value == "1" || value == "true" || value == "yes";
}

const char* ContentType(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

// What one open event stream has sent so far.
struct EventStream {
  handlers::WatchStart start;
  bool started = false;
  Clock::time_point last_write = Clock::now();
  Clock::time_point map_checked = Clock::now();
};

// One WatchResponse as a server-sent event: its kind as the event name,
// the map version as the id (a browser that reconnects sends it back as
// Last-Event-ID and the stream resumes after it).
absl::StatusOr<std::string> FormatEvent(const v1::WatchResponse& event) {
  const char* name = "message";
  std::string id;
  switch (event.event_case()) {
    case v1::WatchResponse::kSnapshot:
      name = "snapshot";
      id = absl::StrCat(event.snapshot().info().version());
      break;
    case v1::WatchResponse::kDelta:
      name = "delta";
      id = absl::StrCat(event.delta().version());
      break;
    case v1::WatchResponse::kPose:
      name = "pose";
      break;
    case v1::WatchResponse::kAskForName:
      name = "ask";
      break;
    default:
      break;
  }
  absl::StatusOr<std::string> json = ToJson(event);
  if (!json.ok()) return json.status();
  std::string out = absl::StrCat("event: ", name, "\n");
  if (!id.empty()) absl::StrAppend(&out, "id: ", id, "\n");
  absl::StrAppend(&out, "data: ", *json, "\n\n");
  return out;
}

}  // namespace

absl::StatusOr<std::pair<std::string, int>> SplitHostPort(
    absl::string_view address) {
  std::string host;
  absl::string_view port_text;
  int bare_port = 0;
  if (absl::SimpleAtoi(address, &bare_port) || absl::StartsWith(address, ":")) {
    // "8080" or ":8080": this machine only.
    host = "127.0.0.1";
    port_text = absl::StartsWith(address, ":") ? address.substr(1) : address;
  } else if (absl::StartsWith(address, "[")) {
    const size_t close = address.find("]:");
    if (close == absl::string_view::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("bad HTTP address '", address, "'"));
    }
    host = std::string(address.substr(1, close - 1));
    port_text = address.substr(close + 2);
  } else {
    const size_t colon = address.rfind(':');
    if (colon == absl::string_view::npos || address.find(':') != colon) {
      return absl::InvalidArgumentError(
          absl::StrCat("bad HTTP address '", address, "': want HOST:PORT"));
    }
    host = std::string(address.substr(0, colon));
    port_text = address.substr(colon + 1);
  }
  int port = 0;
  if (host.empty() || !absl::SimpleAtoi(port_text, &port) || port < 0 ||
      port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("bad HTTP address '", address, "': want HOST:PORT"));
  }
  return std::make_pair(host, port);
}

std::optional<std::string> ResolveStaticPath(const std::string& root,
                                             absl::string_view path) {
  if (root.empty() || !absl::StartsWith(path, "/")) return std::nullopt;
  if (absl::StrContains(path, '\\') || absl::StrContains(path, '\0'))
    return std::nullopt;
  for (absl::string_view segment : absl::StrSplit(path.substr(1), '/')) {
    if (segment == ".." || segment == ".") return std::nullopt;
  }
  std::string relative(path.substr(1));
  if (relative.empty() || absl::EndsWith(relative, "/"))
    relative += "index.html";
  std::error_code error;
  const std::filesystem::path base = std::filesystem::canonical(root, error);
  if (error) return std::nullopt;
  const std::filesystem::path file =
      std::filesystem::canonical(base / relative, error);
  if (error || !std::filesystem::is_regular_file(file, error))
    return std::nullopt;
  // A symbolic link may still lead out: the resolved file must be inside.
  const std::string inside = base.string() + "/";
  if (!absl::StartsWith(file.string(), inside)) return std::nullopt;
  return file.string();
}

absl::StatusOr<std::unique_ptr<HttpGateway>> HttpGateway::Start(
    core::ServerContext* context, AdmitFn admit) {
  const config::ServerConfig& config = context->config;
  absl::StatusOr<std::pair<std::string, int>> address =
      SplitHostPort(config.http_listen());
  if (!address.ok()) return address.status();
  std::unique_ptr<HttpGateway> gateway(new HttpGateway());
  gateway->context_ = context;
  gateway->admit_ = std::move(admit);
  gateway->root_ =
      !config.http_root().empty() ? config.http_root() : HYSELAM_WEB_ROOT;
  if (!config.tls_cert().empty()) {
    auto tls = std::make_unique<httplib::SSLServer>(
        config.tls_cert().c_str(), config.tls_key().c_str(),
        config.tls_client_ca().empty() ? nullptr
                                       : config.tls_client_ca().c_str());
    if (!tls->is_valid()) {
      return absl::InvalidArgumentError(
          "the HTTP port cannot use the TLS certificate and key");
    }
    gateway->server_ = std::move(tls);
  } else {
    gateway->server_ = std::make_unique<httplib::Server>();
  }
  httplib::Server& server = *gateway->server_;
  // A thread per open stream, and spare ones for everything else (an idle
  // keep-alive connection holds one until it times out).
  const int threads = config.limits().max_http_streams() + 16;
  server.new_task_queue = [threads] {
    return new httplib::ThreadPool(threads);
  };
  // Headers and body go out in separate writes: without this a small
  // reply waits for the client's delayed ACK (40 ms).
  server.set_tcp_nodelay(true);
  server.set_payload_max_length(
      static_cast<size_t>(config.limits().max_http_request_bytes()));
  server.set_read_timeout(std::chrono::seconds(5));
  server.set_keep_alive_timeout(2);
  // A client that stops reading its event stream is dropped after this.
  server.set_write_timeout(std::chrono::seconds(5));
  gateway->AddRoutes();
  const auto& [host, port] = *address;
  if (port == 0) {
    gateway->port_ = server.bind_to_any_port(host);
  } else if (server.bind_to_port(host, port)) {
    gateway->port_ = port;
  }
  if (gateway->port_ <= 0) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", config.http_listen(), " for HTTP"));
  }
  gateway->thread_ =
      std::thread([g = gateway.get()] { g->server_->listen_after_bind(); });
  // httplib's stop() does nothing until the loop runs: a Stop() right
  // after Start() would otherwise wait for ever.
  for (int i = 0; i < 5000 && !server.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!server.is_running()) {
    server.stop();
    gateway->thread_.join();
    return absl::UnavailableError(absl::StrCat(
        "the HTTP port on ", config.http_listen(), " did not start"));
  }
  LOG_INFO << "HTTP on port " << gateway->port_
           << (config.tls_cert().empty() ? "" : " (TLS)")
           << (gateway->root_.empty() ? ", no viewer"
                                      : ", viewer from " + gateway->root_);
  return gateway;
}

HttpGateway::~HttpGateway() { Stop(); }

void HttpGateway::Stop() {
  if (stopping_.exchange(true)) return;
  if (server_ != nullptr) server_->stop();
  if (thread_.joinable()) thread_.join();
}

void HttpGateway::Serve(
    const char* route, const char* rpc, const httplib::Request& request,
    httplib::Response& response,
    const std::function<absl::Status(httplib::Response&)>& serve) {
  const auto start = Clock::now();
  std::string header;
  std::optional<absl::string_view> authorization;
  if (request.has_header("Authorization")) {
    header = request.get_header_value("Authorization");
    authorization = header;
  } else if (request.has_param("access_token")) {
    // EventSource cannot set headers: the token may come as a parameter.
    header = absl::StrCat("Bearer ", request.get_param_value("access_token"));
    authorization = header;
  }
  absl::Status status = admit_(authorization, rpc);
  if (status.ok()) status = serve(response);
  if (!status.ok()) {
    WriteError(response, status);
    if (status.code() == absl::StatusCode::kUnauthenticated) {
      response.set_header("WWW-Authenticate", "Bearer");
    }
  }
  if (context_->metrics != nullptr) {
    context_->metrics->RecordHttp(
        route, response.status <= 0 ? 200 : response.status,
        std::chrono::duration<double>(Clock::now() - start).count());
  }
}

void HttpGateway::AddRoutes() {
  httplib::Server& server = *server_;
  core::ServerContext& context = *context_;
  // A JSON route: `call` runs the RPC's handler on the path's captures.
  auto json_route = [this, &server](const std::string& pattern,
                                    const char* route, const char* rpc,
                                    auto call) {
    server.Get(
        pattern, [this, route, rpc, call](const httplib::Request& request,
                                          httplib::Response& response) {
          Serve(route, rpc, request, response,
                [&](httplib::Response& out) { return call(request, out); });
        });
  };
  constexpr const char* kMap = R"(/api/v1/maps/([^/]+))";

  json_route("/api/v1/maps", "/api/v1/maps", "ListMaps",
             [&context](const httplib::Request&, httplib::Response& out) {
               return WriteJson(
                   handlers::HandleListMaps(context, v1::ListMapsRequest()),
                   out);
             });
  json_route(
      kMap, "/api/v1/maps/{map}", "GetMap",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::GetMapRequest get;
        get.set_map(request.matches[1]);
        get.set_include_contents(Flag(request, "contents", true));
        return WriteJson(handlers::HandleGetMap(context, get), out);
      });
  json_route(
      absl::StrCat(kMap, "/places"), "/api/v1/maps/{map}/places", "ListPlaces",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::ListPlacesRequest list;
        list.set_map(request.matches[1]);
        return WriteJson(handlers::HandleListPlaces(context, list), out);
      });
  json_route(
      absl::StrCat(kMap, "/places/([^/]+)"),
      "/api/v1/maps/{map}/places/{place}", "GetPlace",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::GetPlaceRequest get;
        get.set_map(request.matches[1]);
        get.set_place(request.matches[2]);
        return WriteJson(handlers::HandleGetPlace(context, get), out);
      });
  json_route(
      absl::StrCat(kMap, "/objects"), "/api/v1/maps/{map}/objects",
      "ListObjects",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::ListObjectsRequest list;
        list.set_map(request.matches[1]);
        return WriteJson(handlers::HandleListObjects(context, list), out);
      });
  json_route(
      absl::StrCat(kMap, "/robots"), "/api/v1/maps/{map}/robots", "ListRobots",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::ListRobotsRequest list;
        list.set_map(request.matches[1]);
        return WriteJson(handlers::HandleListRobots(context, list), out);
      });
  json_route(
      absl::StrCat(kMap, "/topology"), "/api/v1/maps/{map}/topology",
      "GetTopology",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::GetTopologyRequest get;
        get.set_map(request.matches[1]);
        get.set_omit_labels(!Flag(request, "labels", false));
        return WriteJson(handlers::HandleGetTopology(context, get), out);
      });
  json_route(
      absl::StrCat(kMap, "/descriptions"), "/api/v1/maps/{map}/descriptions",
      "ListDescriptions",
      [&context](const httplib::Request& request, httplib::Response& out) {
        v1::ListDescriptionsRequest list;
        list.set_map(request.matches[1]);
        return WriteJson(handlers::HandleListDescriptions(context, list), out);
      });
  json_route(absl::StrCat(kMap, "/asks"), "/api/v1/maps/{map}/asks", "Watch",
             [&context](const httplib::Request& request,
                        httplib::Response& out) -> absl::Status {
               // The map's id (a name works too), then the asks open on it.
               absl::StatusOr<core::SnapshotPtr> map =
                   context.maps->Get(request.matches[1].str());
               if (!map.ok()) return map.status();
               std::string json = "{\"asks\":[";
               bool first = true;
               for (const v1::AskForName& ask :
                    context.events->OpenAsks((*map)->id())) {
                 absl::StatusOr<std::string> one = ToJson(ask);
                 if (!one.ok()) return one.status();
                 absl::StrAppend(&json, first ? "" : ",", *one);
                 first = false;
               }
               out.set_content(json + "]}\n", "application/json");
               return absl::OkStatus();
             });
  server.Get(absl::StrCat(kMap, "/render.png"),
             [this, &context](const httplib::Request& request,
                              httplib::Response& response) {
               Serve("/api/v1/maps/{map}/render.png", "RenderMap", request,
                     response, [&](httplib::Response& out) -> absl::Status {
                       v1::RenderMapRequest render;
                       render.set_map(request.matches[1]);
                       render.set_hide_names(!Flag(request, "names", true));
                       render.set_grid_only(Flag(request, "grid", false));
                       absl::StatusOr<v1::RenderMapResponse> png =
                           handlers::HandleRenderMap(context, render);
                       if (!png.ok()) return png.status();
                       out.set_content(png->png(), "image/png");
                       return absl::OkStatus();
                     });
             });
  server.Get(absl::StrCat(kMap, "/events"), [this](
                                                const httplib::Request& request,
                                                httplib::Response& response) {
    Serve("/api/v1/maps/{map}/events", "Watch", request, response,
          [&](httplib::Response& out) { return ServeEvents(request, out); });
  });
  server.Get("/metrics", [this](const httplib::Request& request,
                                httplib::Response& response) {
    Serve("/metrics", "Metrics", request, response,
          [&](httplib::Response& out) {
            std::vector<core::Gauge> gauges;
            const std::vector<core::SnapshotPtr> maps = context_->maps->List();
            size_t places = 0;
            for (const core::SnapshotPtr& map : maps)
              places += map->places().size();
            gauges.push_back({"hyselam_maps", "Maps served.",
                              static_cast<double>(maps.size())});
            gauges.push_back({"hyselam_places", "Places on all maps.",
                              static_cast<double>(places)});
            gauges.push_back(
                {"hyselam_robots", "Robots registered.",
                 static_cast<double>(context_->robots->List("").size())});
            gauges.push_back(
                {"hyselam_watchers", "Watch streams open (gRPC and HTTP).",
                 static_cast<double>(context_->events->TotalWatchers())});
            gauges.push_back({"hyselam_http_event_streams",
                              "HTTP event streams open.",
                              static_cast<double>(open_streams_.load())});
            const std::string text = context_->metrics != nullptr
                                         ? context_->metrics->Render(gauges)
                                         : std::string();
            out.set_content(text, "text/plain; version=0.0.4; charset=utf-8");
            return absl::OkStatus();
          });
  });
  server.Get("/healthz",
             [](const httplib::Request&, httplib::Response& response) {
               response.set_content("ok\n", "text/plain");
             });
  // Everything else GET is the viewer's files.
  server.Get(R"(/.*)", [this](const httplib::Request& request,
                              httplib::Response& response) {
    ServeStatic(request, response);
  });
  // The port only reads: every other method is refused, whatever the path.
  auto refuse = [](const httplib::Request&, httplib::Response& response) {
    response.set_header("Allow", "GET, HEAD");
    WriteError(response, 405, "METHOD_NOT_ALLOWED",
               "this port only reads: use GET");
  };
  server.Post(R"(/.*)", refuse);
  server.Put(R"(/.*)", refuse);
  server.Patch(R"(/.*)", refuse);
  server.Delete(R"(/.*)", refuse);
  server.Options(R"(/.*)", refuse);
  // httplib compresses with brotli at its slowest quality when a browser
  // offers "br" (a second for a 200 KB map); gzip is as good on a LAN and
  // a hundred times faster. The request is not otherwise changed.
  server.set_pre_routing_handler(
      [](const httplib::Request& request, httplib::Response& response) {
        // Paths are echoed in errors: never let a browser sniff them.
        response.set_header("X-Content-Type-Options", "nosniff");
        auto& headers = const_cast<httplib::Headers&>(request.headers);
        for (auto [it, end] = headers.equal_range("Accept-Encoding"); it != end;
             ++it) {
          std::vector<std::string> kept;
          for (absl::string_view coding : absl::StrSplit(it->second, ',')) {
            coding = absl::StripAsciiWhitespace(coding);
            if (!absl::StartsWith(coding, "br")) kept.emplace_back(coding);
          }
          it->second = absl::StrJoin(kept, ", ");
        }
        return httplib::Server::HandlerResponse::Unhandled;
      });
  // httplib's own refusals (413, 414, 400) get a JSON body too.
  server.set_error_handler([](const httplib::Request&,
                              httplib::Response& response) {
    if (!response.body.empty()) return;
    const int status = response.status;
    const char* code = status == 413   ? "PAYLOAD_TOO_LARGE"
                       : status == 414 ? "URI_TOO_LONG"
                       : status == 404 ? "NOT_FOUND"
                                       : "BAD_REQUEST";
    WriteError(response, status, code,
               status == 413   ? "the request is larger than this port accepts"
               : status == 414 ? "the request's path is too long"
                               : "the request could not be read");
  });
}

absl::Status HttpGateway::ServeEvents(const httplib::Request& request,
                                      httplib::Response& response) {
  const int limit = context_->config.limits().max_http_streams();
  if (open_streams_.fetch_add(1) >= limit) {
    open_streams_.fetch_sub(1);
    response.set_header("Retry-After", "5");
    return absl::UnavailableError(absl::StrCat(
        "this server already streams to ", limit, " clients; try again later"));
  }
  v1::WatchRequest watch;
  watch.set_map(request.matches[1]);
  watch.set_include_poses(Flag(request, "poses", true));
  std::string from = request.get_param_value("from_version");
  if (from.empty()) from = request.get_header_value("Last-Event-ID");
  if (!from.empty()) {
    int64_t version = 0;
    if (!absl::SimpleAtoi(from, &version) || version < 0) {
      open_streams_.fetch_sub(1);
      return absl::InvalidArgumentError(
          absl::StrCat("bad version '", from, "'"));
    }
    watch.set_from_version(version);
  }
  absl::StatusOr<handlers::WatchStart> start =
      handlers::HandleWatchStart(*context_, watch);
  if (!start.ok()) {
    open_streams_.fetch_sub(1);
    return start.status();
  }
  auto stream = std::make_shared<EventStream>();
  stream->start = *std::move(start);
  response.set_header("Cache-Control", "no-cache");
  response.set_header("X-Accel-Buffering", "no");
  response.set_chunked_content_provider(
      "text/event-stream",
      [this, stream](size_t, httplib::DataSink& sink) -> bool {
        auto write = [&](const std::string& text) {
          stream->last_write = Clock::now();
          return sink.write(text.data(), text.size());
        };
        if (!stream->started) {
          stream->started = true;
          if (!write("retry: 1000\n\n")) return false;
          for (const v1::WatchResponse& event : stream->start.backlog) {
            absl::StatusOr<std::string> text = FormatEvent(event);
            if (!text.ok() || !write(*text)) return false;
          }
          return true;
        }
        if (stopping_.load()) {
          sink.done();
          return true;
        }
        // A deleted map sends nothing more: say so once a second and end.
        if (Clock::now() - stream->map_checked > std::chrono::seconds(1)) {
          stream->map_checked = Clock::now();
          if (!context_->maps->Get(stream->start.map_id).ok()) {
            write(
                "event: deleted\ndata: {\"message\":\"the map was "
                "deleted\"}\n\n");
            sink.done();
            return true;
          }
        }
        std::optional<v1::WatchResponse> event =
            stream->start.subscription->Next(kPollMillis);
        if (!event.has_value()) {
          if (stream->start.subscription->dropped()) {
            // As a slow gRPC watcher: told why, then the stream ends.
            write(absl::StrCat(
                "event: dropped\ndata: {\"message\":",
                JsonString(absl::StrCat(
                    "the stream fell behind and was dropped; reconnect from "
                    "version ",
                    stream->start.version)),
                "}\n\n"));
            sink.done();
            return true;
          }
          if (Clock::now() - stream->last_write > kKeepAlive)
            return write(": keep-alive\n\n");
          return true;
        }
        if (event->has_delta()) {
          if (event->delta().version() <= stream->start.version)
            return true;  // sent already
          stream->start.version = event->delta().version();
        }
        absl::StatusOr<std::string> text = FormatEvent(*event);
        return text.ok() && write(*text);
      },
      [this, stream](bool) {
        context_->events->Unsubscribe(stream->start.subscription);
        open_streams_.fetch_sub(1);
      });
  return absl::OkStatus();
}

void HttpGateway::ServeStatic(const httplib::Request& request,
                              httplib::Response& response) {
  const auto start = Clock::now();
  const std::optional<std::string> file =
      ResolveStaticPath(root_, request.path);
  std::string body;
  if (file.has_value()) {
    std::ifstream in(*file, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    body = bytes.str();
  }
  if (!file.has_value()) {
    WriteError(response, 404, "NOT_FOUND",
               absl::StrCat("no such page: ", request.path));
  } else {
    response.set_content(body, ContentType(*file));
  }
  if (context_->metrics != nullptr) {
    context_->metrics->RecordHttp(
        "static", response.status <= 0 ? 200 : response.status,
        std::chrono::duration<double>(Clock::now() - start).count());
  }
}

}  // namespace hyselam::http
