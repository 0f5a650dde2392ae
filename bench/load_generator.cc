// Query load against a real server on loopback.
//
//   load_generator [--clients N] [--seconds T] [--places P] [--server ADDR]
//
// Starts hyselamd in-process on 127.0.0.1:0 with a temporary database (or
// uses --server), creates a map of P places (a grid of rooms with doors),
// then runs N client threads for T seconds each phase:
//   1. the server's own health check (the floor of what any RPC costs),
//   2. PlaceAt and FindPlaces alternately, at random positions and names,
//   3. the same queries while R robots (default 8) report poses at H Hz
//      (default 20) each, one client tells object facts and descriptions
//      and another asks questions in English, all on the same map.
//   4. (in-process only) the queries of 2. against a second server with
//      TLS and tokens, as a robot over the network would call it.
//   5. (in-process only) the queries of 2. against a server with the HTTP
//      port on (calls counted for /metrics, scraped every second, one
//      event stream open), in turn with one without it;
//   6. robots reporting to that server, their poses stamped when sent,
//      and the lag of the HTTP event stream that carries them.
// Prints QPS and p50/p99 latency per phase, the ratio of query QPS to
// health-check QPS, the ratio of the query p99 under load to the quiet
// one, and the cost of TLS and tokens as ratios to phase 2.

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

#include <mutex>

#include "bench/flags.h"
#include "google/protobuf/util/json_util.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "hyselam/v1/conversation_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "bench/load_common.h"
#include "server/core/options.h"
#include "server/service/auth.h"
#include "server/service/server.h"
#include "tests/testing/certificates.h"

namespace {

using hyselam::bench::Authorize;
using hyselam::bench::BuildMap;
using hyselam::bench::Check;
using hyselam::bench::DriveRobot;
using hyselam::bench::g_credentials;
using hyselam::bench::g_token;
using Clock = std::chrono::steady_clock;

struct Phase {
  double qps = 0;
  double p50_ms = 0;
  double p99_ms = 0;
  int64_t calls = 0;
  int64_t errors = 0;
};

template <typename Call>
Phase RunPhase(int clients, double seconds, const std::string& address, Call call) {
  std::vector<std::vector<double>> latencies(clients);
  std::vector<int64_t> errors(clients, 0);
  std::atomic<bool> start{false};
  std::vector<std::thread> threads;
  const auto begin = Clock::now();
  const auto end = begin + std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
  for (int i = 0; i < clients; ++i) {
    threads.emplace_back([&, i] {
      // One channel per client, as separate processes would have.
      grpc::ChannelArguments arguments;
      arguments.SetInt("grpc.use_local_subchannel_pool", 1);
      auto channel = grpc::CreateCustomChannel(address, g_credentials, arguments);
      std::mt19937 random(1234 + i);
      while (!start) std::this_thread::yield();
      while (Clock::now() < end) {
        const auto t0 = Clock::now();
        const bool ok = call(channel, random);
        latencies[i].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!ok) ++errors[i];
      }
    });
  }
  start = true;
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
  std::vector<double> all;
  Phase phase;
  for (int i = 0; i < clients; ++i) {
    all.insert(all.end(), latencies[i].begin(), latencies[i].end());
    phase.errors += errors[i];
  }
  std::sort(all.begin(), all.end());
  phase.calls = static_cast<int64_t>(all.size());
  phase.qps = phase.calls / elapsed;
  if (!all.empty()) {
    phase.p50_ms = all[all.size() / 2];
    phase.p99_ms = all[std::min(all.size() - 1, all.size() * 99 / 100)];
  }
  return phase;
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 4, places = 200, robots = 8;
  double rate = 20;
  double seconds = 5;
  std::string server_address;
  if (!hyselam::bench::CheckFlags(argc, argv, {"--clients", "--seconds", "--places", "--server", "--robots", "--rate"},
                                   "load_generator [--clients N] [--seconds S] [--places N] [--robots N] [--rate HZ] [--server HOST:PORT]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--clients") clients = std::atoi(argv[i + 1]);
    else if (flag == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (flag == "--places") places = std::atoi(argv[i + 1]);
    else if (flag == "--server") server_address = argv[i + 1];
    else if (flag == "--robots") robots = std::max(0, std::atoi(argv[i + 1]));
    else if (flag == "--rate") rate = std::max(0.1, std::atof(argv[i + 1]));
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  clients = std::max(1, clients);
  seconds = std::min(std::max(0.5, seconds), 120.0);  // bounded in time

  std::unique_ptr<hyselam::service::HyselamServer> server;
  std::filesystem::path dir;
  if (server_address.empty()) {
    dir = std::filesystem::temp_directory_path() /
          ("hyselam-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    hyselam::config::ServerConfig config;
    config.set_listen("127.0.0.1:0");
    config.set_db((dir / "bench.db").string());
    config.set_log_level("warning");
    auto started = hyselam::service::HyselamServer::Start(hyselam::core::WithDefaults(config));
    if (!started.ok()) {
      std::fprintf(stderr, "cannot start the server: %s\n",
                   std::string(started.status().message()).c_str());
      return 1;
    }
    server = std::move(*started);
    server_address = "127.0.0.1:" + std::to_string(server->port());
  }

  const std::string map_name = "bench-" + std::to_string(::getpid());
  if (!BuildMap(server_address, map_name, places)) return 1;
  const int side = static_cast<int>(std::ceil(std::sqrt(places)));
  const double extent = 4.0 * side;

  std::printf("server %s, map of %d places, %d clients, %.1f s per phase\n",
              server_address.c_str(), places, clients, seconds);
  const Phase health = RunPhase(
      clients, seconds, server_address,
      [](const std::shared_ptr<grpc::Channel>& ch, std::mt19937&) {
        static thread_local auto stub = grpc::health::v1::Health::NewStub(ch);
        grpc::ClientContext context;
        Authorize(&context);
        grpc::health::v1::HealthCheckResponse response;
        return stub->Check(&context, grpc::health::v1::HealthCheckRequest(), &response).ok();
      });
  // PlaceAt at random positions and FindPlaces of random names, in turn.
  auto query = [&](const std::shared_ptr<grpc::Channel>& ch, std::mt19937& random) {
        static thread_local auto stub = hyselam::v1::PlaceService::NewStub(ch);
        static thread_local int64_t n = 0;
        grpc::ClientContext context;
        Authorize(&context);
        if (n++ % 2 == 0) {
          std::uniform_real_distribution<double> coordinate(0, extent);
          hyselam::v1::PlaceAtRequest request;
          request.set_map(map_name);
          request.set_x(coordinate(random));
          request.set_y(coordinate(random));
          hyselam::v1::PlaceAtResponse response;
          grpc::Status status = stub->PlaceAt(&context, request, &response);
          return status.ok() || status.error_code() == grpc::StatusCode::NOT_FOUND;
        }
        std::uniform_int_distribution<int> pick(0, places - 1);
        hyselam::v1::FindPlacesRequest request;
        request.set_map(map_name);
        request.set_name("Room " + std::to_string(pick(random)));
        hyselam::v1::FindPlacesResponse response;
        return stub->FindPlaces(&context, request, &response).ok() &&
               response.places_size() >= 1;
  };
  const Phase queries = RunPhase(clients, seconds, server_address, query);

  // Phase 3: the same queries while robots move and people talk.
  std::atomic<bool> stop{false};
  std::atomic<int64_t> poses{0}, pose_errors{0}, talks{0}, talk_errors{0};
  std::vector<std::thread> background;
  for (int r = 0; r < robots; ++r) {
    background.emplace_back([&, r] {
      DriveRobot(server_address, map_name, r, rate, extent, stop, &poses, &pose_errors);
    });
  }
  for (int talker = 0; talker < 2; ++talker) {
    background.emplace_back([&, talker] {
      auto ch = grpc::CreateChannel(server_address, g_credentials);
      auto stub = hyselam::v1::ConversationService::NewStub(ch);
      std::mt19937 random(900 + talker);
      std::uniform_int_distribution<int> pick(0, places - 1);
      for (int64_t n = 0; !stop; ++n) {
        grpc::ClientContext context;
        Authorize(&context);
        hyselam::v1::ConverseRequest request;
        request.set_map(map_name);
        if (talker == 0) {
          // Facts, and now and then a description heard by robot 0.
          if (n % 4 == 3) {
            request.set_robot("robot0");
            request.set_text("You are in room " + std::to_string(pick(random)) +
                             ". On your left is lab " + std::to_string(n) + ".");
          } else {
            request.set_text("There is a mug " + std::to_string(n) + " on the table in room " +
                             std::to_string(pick(random)) + ".");
          }
        } else {
          request.set_robot("robot1");
          request.set_text(n % 2 ? "Where is the mug?" : "Which places have no name?");
        }
        hyselam::v1::ConverseResponse response;
        if (stub->Converse(&context, request, &response).ok()) ++talks;
        else ++talk_errors;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // robots under way
  const auto load_start = Clock::now();
  const Phase loaded = RunPhase(clients, seconds, server_address, query);
  const double load_seconds = std::chrono::duration<double>(Clock::now() - load_start).count();
  const int64_t poses_during = poses.load();
  stop = true;
  for (std::thread& t : background) t.join();

  auto print = [](const char* name, const Phase& p) {
    std::printf("%-22s %9.0f QPS   p50 %6.3f ms   p99 %6.3f ms   (%lld calls, %lld errors)\n",
                name, p.qps, p.p50_ms, p.p99_ms, static_cast<long long>(p.calls),
                static_cast<long long>(p.errors));
  };
  print("health check", health);
  print("PlaceAt + FindPlaces", queries);
  const double ratio = health.qps > 0 ? queries.qps / health.qps : 0;
  std::printf("ratio query/health QPS: %.2f (goal >= 0.50); query p99 %.3f ms (goal < 5 ms)\n",
              ratio, queries.p99_ms);
  print("queries under load", loaded);
  std::printf("background: %d robots at %.0f Hz: %lld poses (%.0f/s, %lld errors); "
              "%lld conversations (%lld errors)\n",
              robots, rate, static_cast<long long>(poses.load()),
              poses_during / (load_seconds + 0.5), static_cast<long long>(pose_errors.load()),
              static_cast<long long>(talks.load()), static_cast<long long>(talk_errors.load()));
  std::printf("query p99 under load %.3f ms (goal < 10 ms), %.2f x the quiet p99\n",
              loaded.p99_ms, queries.p99_ms > 0 ? loaded.p99_ms / queries.p99_ms : 0.0);
  if (server != nullptr) {
    // Phase 5: the same queries on a server with the HTTP port on (every
    // call counted for /metrics), scraped every second and watched over
    // server-sent events; then phase 6: robots reporting to it, their
    // poses stamped when sent, the watcher's lag measured.
    hyselam::config::ServerConfig observed;
    observed.set_listen("127.0.0.1:0");
    observed.set_http_listen("127.0.0.1:0");
    observed.set_db((dir / "observed.db").string());
    observed.set_log_level("warning");
    auto with_http = hyselam::service::HyselamServer::Start(hyselam::core::WithDefaults(observed));
    if (!with_http.ok()) {
      std::fprintf(stderr, "cannot start the HTTP server: %s\n",
                   std::string(with_http.status().message()).c_str());
      return 1;
    }
    const std::string observed_address = "127.0.0.1:" + std::to_string((*with_http)->port());
    const int http_port = (*with_http)->http_port();
    if (!BuildMap(observed_address, map_name, places)) return 1;
    std::atomic<bool> http_stop{false};
    std::atomic<int64_t> scrapes{0}, scrape_errors{0}, pose_events{0};
    std::mutex lag_mutex;
    std::vector<double> lags_ms;
    std::thread scraper([&] {
      httplib::Client client("127.0.0.1", http_port);
      while (!http_stop) {
        auto response = client.Get("/metrics");
        if (response && response->status == 200) ++scrapes;
        else ++scrape_errors;
        for (int i = 0; i < 20 && !http_stop; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      }
    });
    httplib::Client sse("127.0.0.1", http_port);
    sse.set_read_timeout(std::chrono::seconds(60));  // quiet while the queries run
    std::string buffer;
    std::thread watcher([&] {
      sse.Get(("/api/v1/maps/" + map_name + "/events").c_str(),
              [&](const char* data, size_t size) {
                const auto now = std::chrono::system_clock::now();
                buffer.append(data, size);
                for (size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
                  const std::string block = buffer.substr(0, end);
                  buffer.erase(0, end + 2);
                  if (block.rfind("event: pose\n", 0) != 0) continue;
                  hyselam::v1::WatchResponse event;
                  const size_t json = block.find("data: ");
                  if (json == std::string::npos ||
                      !google::protobuf::util::JsonStringToMessage(block.substr(json + 6), &event)
                           .ok()) {
                    continue;
                  }
                  const auto& stamp = event.pose().stamp();
                  const auto sent = std::chrono::system_clock::time_point(
                      std::chrono::duration_cast<std::chrono::system_clock::duration>(
                          std::chrono::seconds(stamp.seconds()) +
                          std::chrono::nanoseconds(stamp.nanos())));
                  ++pose_events;
                  std::lock_guard<std::mutex> lock(lag_mutex);
                  lags_ms.push_back(std::chrono::duration<double, std::milli>(now - sent).count());
                }
                return !http_stop.load();
              });
    });
    // The baseline: a fresh server as phase 2's, without the HTTP port.
    // The two are queried in turn, six short rounds each, so that the
    // machine's drift falls on both alike; the median of the per-round
    // ratios is the figure.
    hyselam::config::ServerConfig plain = observed;
    plain.clear_http_listen();
    plain.set_db((dir / "plain.db").string());
    auto without_http = hyselam::service::HyselamServer::Start(hyselam::core::WithDefaults(plain));
    if (!without_http.ok()) return 1;
    const std::string plain_address = "127.0.0.1:" + std::to_string((*without_http)->port());
    if (!BuildMap(plain_address, map_name, places)) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::vector<double> qps_ratios, p99_ratios;
    Phase observed_queries, plain_queries;
    for (int round = 0; round < 6; ++round) {
      const Phase a = RunPhase(clients, seconds / 3, plain_address, query);
      const Phase b = RunPhase(clients, seconds / 3, observed_address, query);
      qps_ratios.push_back(a.qps > 0 ? b.qps / a.qps : 0);
      p99_ratios.push_back(a.p99_ms > 0 ? b.p99_ms / a.p99_ms : 0);
      plain_queries.calls += a.calls;
      plain_queries.errors += a.errors;
      observed_queries.calls += b.calls;
      observed_queries.errors += b.errors;
    }
    (*without_http)->Shutdown();
    std::sort(qps_ratios.begin(), qps_ratios.end());
    std::sort(p99_ratios.begin(), p99_ratios.end());
    const double qps_ratio = 0.5 * (qps_ratios[2] + qps_ratios[3]);
    const double p99_ratio = 0.5 * (p99_ratios[2] + p99_ratios[3]);
    std::printf("HTTP port on (metrics counted, /metrics scraped every 1 s: %lld scrapes, %lld "
                "errors; one event stream open), 6 rounds in turn with a server without it "
                "(%lld and %lld calls, %lld errors): QPS %.3f x (rounds %.2f-%.2f), p99 %.2f x "
                "(goal: cost <= 5%%)\n",
                static_cast<long long>(scrapes.load()), static_cast<long long>(scrape_errors.load()),
                static_cast<long long>(observed_queries.calls),
                static_cast<long long>(plain_queries.calls),
                static_cast<long long>(observed_queries.errors + plain_queries.errors), qps_ratio,
                qps_ratios.front(), qps_ratios.back(), p99_ratio);
    {
      std::atomic<bool> robots_stop{false};
      std::atomic<int64_t> sent{0}, unsent{0};
      std::vector<std::thread> movers;
      for (int r = 0; r < robots; ++r) {
        movers.emplace_back([&, r] {
          DriveRobot(observed_address, map_name, r, rate, extent, robots_stop, &sent, &unsent);
        });
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
      robots_stop = true;
      for (std::thread& t : movers) t.join();
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last events
      std::vector<double> lags;
      {
        std::lock_guard<std::mutex> lock(lag_mutex);
        lags = lags_ms;
      }
      std::sort(lags.begin(), lags.end());
      auto at = [&](double q) {
        return lags.empty() ? 0.0 : lags[std::min(lags.size() - 1, static_cast<size_t>(q * lags.size()))];
      };
      std::printf("event stream: %d robots at %.0f Hz, %lld poses sent (%lld failed), %lld "
                  "received by the HTTP watcher: lag p50 %.1f ms, p99 %.1f ms, max %.1f ms (goal "
                  "p99 <= 100 ms)\n",
                  robots, rate, static_cast<long long>(sent.load()),
                  static_cast<long long>(unsent.load()),
                  static_cast<long long>(pose_events.load()), at(0.5), at(0.99),
                  lags.empty() ? 0.0 : lags.back());
    }
    http_stop = true;
    sse.stop();
    scraper.join();
    watcher.join();
    (*with_http)->Shutdown();

    // Phase 4: the same queries over TLS with a token, on a second server.
    const hyselam::testing::Certificate certificate = hyselam::testing::MakeCertificate({});
    const std::string token = "bench-token";
    std::ofstream(dir / "server.crt") << certificate.cert_pem;
    std::ofstream(dir / "server.key") << certificate.key_pem;
    std::ofstream(dir / "tokens") << "sha256:" << hyselam::service::Sha256Hex(token)
                                  << " bench operator\n";
    hyselam::config::ServerConfig secure;
    secure.set_listen("127.0.0.1:0");
    secure.set_db((dir / "secure.db").string());
    secure.set_log_level("warning");
    secure.set_tls_cert((dir / "server.crt").string());
    secure.set_tls_key((dir / "server.key").string());
    secure.set_tokens_file((dir / "tokens").string());
    auto started = hyselam::service::HyselamServer::Start(hyselam::core::WithDefaults(secure));
    if (!started.ok()) {
      std::fprintf(stderr, "cannot start the TLS server: %s\n",
                   std::string(started.status().message()).c_str());
      return 1;
    }
    grpc::SslCredentialsOptions options;
    options.pem_root_certs = certificate.cert_pem;
    g_credentials = grpc::SslCredentials(options);
    g_token = token;
    const std::string secure_address = "127.0.0.1:" + std::to_string((*started)->port());
    if (!BuildMap(secure_address, map_name, places)) return 1;
    const Phase secured = RunPhase(clients, seconds, secure_address, query);
    print("queries, TLS + tokens", secured);
    std::printf("TLS + tokens: %.2f x the plaintext QPS, p99 %.3f ms (goal < 5 ms), "
                "%.2f x the plaintext p99\n",
                queries.qps > 0 ? secured.qps / queries.qps : 0.0, secured.p99_ms,
                queries.p99_ms > 0 ? secured.p99_ms / queries.p99_ms : 0.0);
    (*started)->Shutdown();
    if (secured.errors > 0) return 1;
    server->Shutdown();
    std::error_code error;
    std::filesystem::remove_all(dir, error);
  }
  return (queries.errors == 0 && health.errors == 0 && loaded.errors == 0 && pose_errors == 0 &&
          talk_errors == 0)
             ? 0
             : 1;
}
