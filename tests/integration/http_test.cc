// The HTTP port on a real server on 127.0.0.1:0: the JSON view read back
// into the RPCs' own messages, the live event stream fed by gRPC writes,
// /metrics checked by promtool, tokens, and what bad requests get.

#include <arpa/inet.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <regex>
#include <thread>

#include "google/protobuf/util/json_util.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "server/core/options.h"
#include "server/http/http_gateway.h"
#include "server/service/auth.h"
#include "server/service/server.h"
#include "tests/testing/polygons.h"
#include "tests/testing/process.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kRooms = 20;

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

template <typename Message>
Message FromJson(const std::string& json) {
  Message message;
  const auto status =
      google::protobuf::util::JsonStringToMessage(json, &message);
  EXPECT_TRUE(status.ok()) << status << "\n" << json;
  return message;
}

// The events of one stream as they arrive, parsed from the wire format.
class EventReader {
 public:
  struct Event {
    std::string name, id;
    v1::WatchResponse message;
    Clock::time_point at;
  };

  EventReader(int port, const std::string& path, httplib::Headers headers = {})
      : client_("127.0.0.1", port) {
    thread_ = std::thread([this, path, headers] {
      client_.Get(path.c_str(), headers, [this](const char* data, size_t size) {
        std::lock_guard<std::mutex> lock(mutex_);
        buffer_.append(data, size);
        for (size_t end; (end = buffer_.find("\n\n")) != std::string::npos;) {
          Parse(buffer_.substr(0, end));
          buffer_.erase(0, end + 2);
        }
        changed_.notify_all();
        return !stop_;
      });
    });
  }
  ~EventReader() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    client_.stop();
    thread_.join();
  }

  // Waits up to `timeout` for an event that `match` accepts.
  std::optional<Event> WaitFor(
      const std::function<bool(const Event&)>& match,
      std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<Event> found;
    changed_.wait_for(lock, timeout, [&] {
      for (const Event& e : events_) {
        if (match(e)) {
          found = e;
          return true;
        }
      }
      return false;
    });
    return found;
  }

 private:
  void Parse(const std::string& block) {
    Event event;
    event.at = Clock::now();
    std::string data;
    std::istringstream lines(block);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("event: ", 0) == 0) event.name = line.substr(7);
      if (line.rfind("id: ", 0) == 0) event.id = line.substr(4);
      if (line.rfind("data: ", 0) == 0) data = line.substr(6);
    }
    if (event.name.empty()) return;  // "retry:", keep-alive comments
    if (event.name != "dropped" && event.name != "deleted")
      event.message = FromJson<v1::WatchResponse>(data);
    events_.push_back(std::move(event));
  }

  httplib::Client client_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::string buffer_;
  std::vector<Event> events_;
  bool stop_ = false;
};

class HttpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir_.File("web"));
    Write(dir_.File("web/index.html"),
          "<!doctype html><title>viewer</title>\n");
    Write(dir_.File("secret.txt"), "not for the web\n");
    std::filesystem::create_symlink(dir_.File("secret.txt"),
                                    dir_.File("web/leak.txt"));
  }

  config::ServerConfig Config() const {
    config::ServerConfig config;
    config.set_listen("127.0.0.1:0");
    config.set_http_listen("127.0.0.1:0");
    config.set_http_root(dir_.File("web"));
    config.set_db(dir_.File("h.db"));
    config.set_log_level("error");
    return core::WithDefaults(config);
  }

  void StartServer(config::ServerConfig config) {
    auto server = service::HyselamServer::Start(std::move(config));
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ =
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()),
                            grpc::InsecureChannelCredentials());
  }

  // A map "floor" with kRooms rooms of 4 m in a row, named "room 0"...
  std::vector<std::string> MakeFloor(const std::string& token = "") {
    auto maps = v1::MapService::NewStub(channel_);
    auto places = v1::PlaceService::NewStub(channel_);
    {
      grpc::ClientContext context;
      if (!token.empty())
        context.AddMetadata("authorization", "Bearer " + token);
      v1::CreateMapRequest request;
      request.set_name("floor");
      v1::CreateMapResponse response;
      EXPECT_TRUE(maps->CreateMap(&context, request, &response).ok());
    }
    std::vector<std::string> ids;
    for (int k = 0; k < kRooms; ++k) {
      grpc::ClientContext context;
      if (!token.empty())
        context.AddMetadata("authorization", "Bearer " + token);
      v1::AddPlaceRequest request;
      request.set_map("floor");
      request.set_name("room " + std::to_string(k));
      *request.mutable_polygon() = Square(4.0 * k, 0, 4.0);
      v1::AddPlaceResponse response;
      EXPECT_TRUE(places->AddPlace(&context, request, &response).ok());
      ids.push_back(response.place().id());
    }
    return ids;
  }

  grpc::Status ReportPose(const std::string& robot, double x, double y) {
    auto robots = v1::RobotService::NewStub(channel_);
    grpc::ClientContext context;
    v1::ReportPoseRequest request;
    request.set_map("floor");
    request.set_robot(robot);
    request.set_register_if_missing(true);
    request.mutable_pose()->set_x(x);
    request.mutable_pose()->set_y(y);
    v1::ReportPoseResponse response;
    return robots->ReportPose(&context, request, &response);
  }

  httplib::Client Http() const {
    return httplib::Client("127.0.0.1", server_->http_port());
  }

  TempDir dir_;
  std::unique_ptr<service::HyselamServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

TEST_F(HttpTest, TheJsonViewIsTheRpcsOwnMessages) {
  StartServer(Config());
  const std::vector<std::string> ids = MakeFloor();
  ASSERT_TRUE(ReportPose("r1", 6, 2).ok());
  httplib::Client http = Http();

  auto maps = http.Get("/api/v1/maps");
  ASSERT_TRUE(maps);
  EXPECT_EQ(maps->status, 200);
  EXPECT_EQ(maps->get_header_value("Content-Type"), "application/json");
  const auto list = FromJson<v1::ListMapsResponse>(maps->body);
  ASSERT_EQ(list.maps_size(), 1);
  EXPECT_EQ(list.maps(0).name(), "floor");

  // By name or by id, with every place and its words.
  for (const std::string& ref : {std::string("floor"), list.maps(0).id()}) {
    auto map = http.Get(("/api/v1/maps/" + ref).c_str());
    ASSERT_TRUE(map);
    ASSERT_EQ(map->status, 200) << map->body;
    const auto got = FromJson<v1::GetMapResponse>(map->body);
    ASSERT_EQ(got.contents().places_size(), kRooms);
    std::set<std::string> names;
    for (const v1::Place& place : got.contents().places())
      names.insert(place.words(0).text());
    EXPECT_TRUE(names.count("room 0") && names.count("room 19"));
  }

  auto place = http.Get(("/api/v1/maps/floor/places/" + ids[3]).c_str());
  ASSERT_TRUE(place);
  EXPECT_EQ(FromJson<v1::GetPlaceResponse>(place->body).place().words(0).text(),
            "room 3");

  auto robots = http.Get("/api/v1/maps/floor/robots");
  ASSERT_TRUE(robots);
  const auto states = FromJson<v1::ListRobotsResponse>(robots->body);
  ASSERT_EQ(states.robots_size(), 1);
  ASSERT_EQ(states.robots(0).poses_size(), 1);
  EXPECT_EQ(states.robots(0).poses(0).place_id(), ids[1]);

  auto render = http.Get("/api/v1/maps/floor/render.png");
  ASSERT_TRUE(render);
  // Places drawn by hand and no gridmap: the handler's own refusal.
  if (render->status == 200) {
    EXPECT_EQ(render->get_header_value("Content-Type"), "image/png");
    EXPECT_EQ(render->body.substr(1, 3), "PNG");
  } else {
    EXPECT_EQ(render->status, 400) << render->body;
  }

  // Errors are JSON with the gRPC code's name.
  auto missing = http.Get("/api/v1/maps/nowhere");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_NE(missing->body.find("\"code\":\"NOT_FOUND\""), std::string::npos)
      << missing->body;
  auto no_place = http.Get("/api/v1/maps/floor/places/place_000000000000");
  ASSERT_TRUE(no_place);
  EXPECT_EQ(no_place->status, 404);
}

TEST_F(HttpTest, TheEventStreamFollowsPosesAndRenamesLive) {
  StartServer(Config());
  const std::vector<std::string> ids = MakeFloor();
  EventReader events(server_->http_port(), "/api/v1/maps/floor/events");
  // The stream starts with the map as it is.
  ASSERT_TRUE(
      events.WaitFor([](const auto& e) { return e.name == "snapshot"; }));

  const auto sent = Clock::now();
  ASSERT_TRUE(ReportPose("r1", 10, 2).ok());
  const auto pose =
      events.WaitFor([](const auto& e) { return e.name == "pose"; });
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->message.pose().place_id(), ids[2]);
  EXPECT_LT(pose->at - sent, std::chrono::milliseconds(500));

  auto places = v1::PlaceService::NewStub(channel_);
  grpc::ClientContext context;
  v1::RenamePlaceRequest rename;
  rename.set_map("floor");
  rename.set_place(ids[2]);
  rename.set_name("the fishbowl");
  v1::RenamePlaceResponse renamed;
  ASSERT_TRUE(places->RenamePlace(&context, rename, &renamed).ok());
  const auto delta = events.WaitFor([](const auto& e) {
    if (e.name != "delta") return false;
    for (const v1::Place& p : e.message.delta().places_changed()) {
      for (const v1::Word& w : p.words()) {
        if (w.text() == "the fishbowl") return true;
      }
    }
    return false;
  });
  ASSERT_TRUE(delta.has_value());
  EXPECT_EQ(delta->id, std::to_string(delta->message.delta().version()));

  // A browser that reconnects sends the last id: only what came after.
  EventReader resumed(server_->http_port(), "/api/v1/maps/floor/events",
                      {{"Last-Event-ID",
                        std::to_string(delta->message.delta().version() - 1)}});
  const auto first = resumed.WaitFor([](const auto&) { return true; });
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->name, "delta");
  EXPECT_EQ(first->message.delta().version(), delta->message.delta().version());

  // A deleted map ends its streams, saying why.
  {
    auto maps = v1::MapService::NewStub(channel_);
    grpc::ClientContext context;
    v1::CreateMapRequest create;
    create.set_name("doomed");
    v1::CreateMapResponse created;
    ASSERT_TRUE(maps->CreateMap(&context, create, &created).ok());
    EventReader doomed(server_->http_port(), "/api/v1/maps/doomed/events");
    ASSERT_TRUE(
        doomed.WaitFor([](const auto& e) { return e.name == "snapshot"; }));
    grpc::ClientContext delete_context;
    v1::DeleteMapRequest remove;
    remove.set_map("doomed");
    v1::DeleteMapResponse removed;
    ASSERT_TRUE(maps->DeleteMap(&delete_context, remove, &removed).ok());
    EXPECT_TRUE(
        doomed.WaitFor([](const auto& e) { return e.name == "deleted"; }));
  }

  auto bad = Http().Get("/api/v1/maps/floor/events?from_version=soon");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  auto unknown = Http().Get("/api/v1/maps/nowhere/events");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
}

// A client that opens a stream and never reads: the server drops it, and
// robots reporting meanwhile are never slowed by it.
TEST_F(HttpTest, AStalledStreamIsDroppedWithoutBlockingWriters) {
  config::ServerConfig config = Config();
  config.mutable_limits()->set_watch_buffer(8);
  StartServer(config);
  MakeFloor();
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  int small = 4096;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof(small));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(server_->http_port()));
  inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)),
            0);
  const std::string request =
      "GET /api/v1/maps/floor/events HTTP/1.1\r\nHost: x\r\n\r\n";
  ASSERT_EQ(write(fd, request.data(), request.size()),
            static_cast<ssize_t>(request.size()));

  core::EventHub& hub = *server_->context().events;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (hub.TotalWatchers() == 0 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(hub.TotalWatchers(), 1u);
  double slowest = 0;
  int reported = 0;
  while (hub.TotalWatchers() > 0 && Clock::now() < deadline) {
    const auto start = Clock::now();
    ASSERT_TRUE(ReportPose("r1", 1 + (reported % 70), 2).ok());
    slowest = std::max(
        slowest, std::chrono::duration<double>(Clock::now() - start).count());
    ++reported;
  }
  close(fd);
  EXPECT_EQ(hub.TotalWatchers(), 0u) << "after " << reported << " poses";
  EXPECT_LT(slowest, 0.25) << "a pose waited on the stalled stream";
}

TEST_F(HttpTest, BadRequestsGetTheRightStatus) {
  StartServer(Config());
  httplib::Client http = Http();

  auto index = http.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->get_header_value("Content-Type"),
            "text/html; charset=utf-8");
  auto head = http.Head("/api/v1/maps");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);

  auto unknown = http.Get("/no/such/page");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);

  auto post = http.Post("/api/v1/maps", "{\"name\":\"x\"}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD");
  auto del = http.Delete("/api/v1/maps/floor");
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 405);

  const std::string big(
      server_->context().config.limits().max_http_request_bytes() + 1, 'x');
  auto oversized = http.Post("/api/v1/maps", big, "text/plain");
  ASSERT_TRUE(oversized);
  EXPECT_EQ(oversized->status, 413);

  // A name that is not UTF-8 is echoed as U+FFFD: the body stays JSON.
  auto binary = http.Get("/api/v1/maps/caf%E9%FF");
  ASSERT_TRUE(binary);
  EXPECT_EQ(binary->status, 404);
  EXPECT_NE(binary->body.find("caf\\ufffd\\ufffd"), std::string::npos)
      << binary->body;
  EXPECT_EQ(binary->get_header_value("X-Content-Type-Options"), "nosniff");

  auto long_path = http.Get(("/api/v1/maps/" + std::string(9000, 'm')).c_str());
  ASSERT_TRUE(long_path);
  EXPECT_EQ(long_path->status, 414);

  // Out of the viewer's folder: by "..", encoded or not, or by a link.
  for (const char* path :
       {"/../secret.txt", "/%2e%2e/secret.txt", "/web/../../secret.txt",
        "/leak.txt", "/./index.html", "/..%2fsecret.txt"}) {
    auto response = http.Get(path);
    ASSERT_TRUE(response) << path;
    EXPECT_EQ(response->status, 404) << path;
    EXPECT_EQ(response->body.find("not for the web"), std::string::npos)
        << path;
  }
  const std::string root = dir_.File("web");
  EXPECT_EQ(http::ResolveStaticPath(root, "/"),
            std::filesystem::canonical(root) / "index.html");
  EXPECT_FALSE(http::ResolveStaticPath(root, "/leak.txt").has_value());
  EXPECT_FALSE(http::ResolveStaticPath(root, "/..").has_value());
  EXPECT_FALSE(http::ResolveStaticPath("", "/index.html").has_value());
}

TEST_F(HttpTest, MetricsCountCallsAndPassPromtool) {
  StartServer(Config());
  MakeFloor();
  auto maps = v1::MapService::NewStub(channel_);
  for (const char* name : {"floor", "nowhere"}) {
    grpc::ClientContext context;
    v1::GetMapRequest request;
    request.set_map(name);
    v1::GetMapResponse response;
    maps->GetMap(&context, request, &response);
  }
  httplib::Client http = Http();
  http.Get("/api/v1/maps/floor");
  auto metrics = http.Get("/metrics");
  ASSERT_TRUE(metrics);
  ASSERT_EQ(metrics->status, 200);
  const std::string& text = metrics->body;
  for (const char* line : {
           "hyselam_rpc_requests_total{method=\"GetMap\",code=\"OK\"} 1\n",
           "hyselam_rpc_requests_total{method=\"GetMap\",code=\"NOT_FOUND\"} "
           "1\n",
           "hyselam_rpc_requests_total{method=\"AddPlace\",code=\"OK\"} 20\n",
           "hyselam_rpc_duration_seconds_count{method=\"AddPlace\"} 20\n",
           "hyselam_http_requests_total{route=\"/api/v1/maps/"
           "{map}\",status=\"200\"} 1\n",
           "hyselam_store_commit_duration_seconds_count 20\n",
           "hyselam_maps 1\n",
           "hyselam_places 20\n",
       }) {
    EXPECT_NE(text.find(line), std::string::npos)
        << "no line " << line << "in\n"
        << text;
  }
  // Every line is a comment or `name{labels} value`.
  const std::regex sample(
      R"(^[a-z_]+(\{[a-z_]+="[^"]*"(,[a-z_]+="[^"]*")*\})? [0-9.e+-]+$)");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# ", 0) == 0) continue;
    EXPECT_TRUE(std::regex_match(line, sample)) << line;
  }
  // And Prometheus's own checker agrees, where it is installed (Debian's
  // prometheus package also starts a Prometheus server, so install-deps
  // leaves it out and the parse above is the check on a fresh machine).
  if (!std::filesystem::exists("/usr/bin/promtool")) {
    std::cout << "[ NOTE     ] promtool not installed: /metrics checked by "
                 "parsing only\n";
    return;
  }
  Write(dir_.File("metrics.txt"), text);
  const RunResult check = testing::Run(
      {"/bin/sh", "-c",
       "/usr/bin/promtool check metrics < " + dir_.File("metrics.txt")});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

TEST_F(HttpTest, WithTokensTheHttpPortNeedsOneToo) {
  Write(dir_.File("tokens"),
        "sha256:" + service::Sha256Hex("robot-secret") + " r1 robot\n" +
            "sha256:" + service::Sha256Hex("operator-secret") +
            " ops operator\n");
  config::ServerConfig config = Config();
  config.set_tokens_file(dir_.File("tokens"));
  StartServer(config);
  MakeFloor("operator-secret");
  httplib::Client http = Http();

  auto anonymous = http.Get("/api/v1/maps");
  ASSERT_TRUE(anonymous);
  EXPECT_EQ(anonymous->status, 401);
  EXPECT_EQ(anonymous->get_header_value("WWW-Authenticate"), "Bearer");
  auto wrong = http.Get("/api/v1/maps", {{"Authorization", "Bearer guess"}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  EXPECT_EQ(wrong->body.find("guess"), std::string::npos);  // never echoed

  auto robot = http.Get("/api/v1/maps/floor",
                        {{"Authorization", "Bearer robot-secret"}});
  ASSERT_TRUE(robot);
  EXPECT_EQ(robot->status, 200);
  // EventSource cannot set headers: the token as a parameter.
  auto query = http.Get("/api/v1/maps?access_token=robot-secret");
  ASSERT_TRUE(query);
  EXPECT_EQ(query->status, 200);

  // The metrics are for operators.
  auto robot_metrics =
      http.Get("/metrics", {{"Authorization", "Bearer robot-secret"}});
  ASSERT_TRUE(robot_metrics);
  EXPECT_EQ(robot_metrics->status, 403);
  auto ops_metrics =
      http.Get("/metrics", {{"Authorization", "Bearer operator-secret"}});
  ASSERT_TRUE(ops_metrics);
  EXPECT_EQ(ops_metrics->status, 200);

  // The viewer's page holds no map data: it loads without a token.
  auto page = http.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
}

// httplib's stop() before its loop runs would hang: Start waits for it.
TEST_F(HttpTest, StoppedRightAfterStartingItDoesNotHang) {
  for (int i = 0; i < 5; ++i) {
    auto server = service::HyselamServer::Start(Config());
    ASSERT_TRUE(server.ok()) << server.status();
    (*server)->Shutdown();
  }
}

TEST_F(HttpTest, OffByDefaultAndRefusedOnTheNetworkWithoutTlsAndTokens) {
  config::ServerConfig off = Config();
  off.clear_http_listen();
  StartServer(off);
  EXPECT_EQ(server_->http_port(), 0);
  server_.reset();

  config::ServerConfig open = Config();
  open.set_http_listen("0.0.0.0:0");
  auto refused = service::HyselamServer::Start(open);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.status().message().find("0.0.0.0:0"), std::string::npos);

  EXPECT_EQ(http::SplitHostPort("8080").value(),
            std::make_pair(std::string("127.0.0.1"), 8080));
  EXPECT_EQ(http::SplitHostPort(":0").value(),
            std::make_pair(std::string("127.0.0.1"), 0));
  EXPECT_EQ(http::SplitHostPort("[::1]:9").value(),
            std::make_pair(std::string("::1"), 9));
  for (const char* bad :
       {"", "host", "host:", "host:99999", "a:b:c", "[::1]", "host:-1"}) {
    EXPECT_FALSE(http::SplitHostPort(bad).ok()) << bad;
  }

  config::ServerConfig garbled = Config();
  garbled.set_http_listen("localhost");
  auto bad = service::HyselamServer::Start(garbled);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace hyselam::testing
