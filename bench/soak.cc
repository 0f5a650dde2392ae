// Soak: hyselamd under steady mixed load for a long time. Harder than a
// site: each robot jumps to a random point with every pose, so nearly every
// pose enters another place and writes a visit (160 a second).
//
//   soak [--minutes M] [--robots R] [--rate H] [--chat C] [--watchers W]
//        [--places P]
//
// Starts hyselamd as its own process (so its memory is its own) on a
// temporary database, builds a map of P places (default 150), then for M
// minutes (default 10): R robots (default 8) report poses at H Hz (20);
// C chat users (4) converse once a second: where an object is (six objects,
// each moving between four rooms, so the map stops growing in the first
// minute), where it is now, where the robot is, which places have no name;
// W watchers (2)
// stream the map's changes and poses; two clients query PlaceAt and
// FindPlaces without pause. Prints one line per minute (the server's RSS,
// query QPS and p50/p99, Converse p99, poses, events, errors) and at the
// end the RSS growth from the end of the first minute to the end and the
// last minute's query p99 as a ratio to the first's.

#include <grpcpp/grpcpp.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/flags.h"
#include "bench/load_common.h"
#include "hyselam/v1/conversation_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/object_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "tests/testing/process.h"
#include "tests/testing/temp_dir.h"

namespace {

using Clock = std::chrono::steady_clock;
using hyselam::bench::BuildMap;
using hyselam::bench::DriveRobot;

constexpr char kMap[] = "soak";

// Latencies of one kind of call, in the minute being measured.
class Window {
 public:
  void Add(double ms) {
    std::lock_guard<std::mutex> lock(mutex_);
    latencies_.push_back(ms);
  }
  // The minute's calls, p50 and p99 in ms; starts the next minute.
  void Take(size_t* calls, double* p50, double* p99) {
    std::vector<double> all;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      all.swap(latencies_);
    }
    std::sort(all.begin(), all.end());
    *calls = all.size();
    *p50 = Percentile(all, 50);
    *p99 = Percentile(all, 99);
    minutes_.push_back(std::move(all));
  }
  // The p99 of minutes [first, last) taken together: one minute's p99
  // swings with the chat load, three minutes' less.
  double PooledP99(size_t first, size_t last) const {
    std::vector<double> pooled;
    for (size_t m = first; m < last && m < minutes_.size(); ++m) {
      pooled.insert(pooled.end(), minutes_[m].begin(), minutes_[m].end());
    }
    std::sort(pooled.begin(), pooled.end());
    return Percentile(pooled, 99);
  }

 private:
  static double Percentile(const std::vector<double>& sorted, int p) {
    if (sorted.empty()) return 0;
    return sorted[std::min(sorted.size() - 1, sorted.size() * p / 100)];
  }

  std::mutex mutex_;
  std::vector<double> latencies_;
  std::vector<std::vector<double>> minutes_;  // sorted, one per Take
};

double Since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start)
      .count();
}

// How many objects the map holds: it should stop growing early.
int ObjectCount(const std::string& address) {
  auto stub = hyselam::v1::ObjectService::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  hyselam::v1::ListObjectsRequest request;
  request.set_map(kMap);
  hyselam::v1::ListObjectsResponse response;
  if (!stub->ListObjects(&context, request, &response).ok()) return -1;
  return response.objects_size();
}

// VmRSS of a process, in MiB.
double RssMib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0)
      return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0;
}

void Query(const std::string& address, int client, double extent, int places,
           const std::atomic<bool>& stop, Window* window,
           std::atomic<int64_t>* errors) {
  auto stub = hyselam::v1::PlaceService::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  std::mt19937 random(100 + client);
  std::uniform_real_distribution<double> coordinate(0, extent);
  for (int k = 0; !stop; ++k) {
    grpc::ClientContext context;
    const auto start = Clock::now();
    grpc::Status status;
    if (k % 2 == 0) {
      hyselam::v1::PlaceAtRequest request;
      request.set_map(kMap);
      request.set_x(coordinate(random));
      request.set_y(coordinate(random));
      hyselam::v1::PlaceAtResponse response;
      status = stub->PlaceAt(&context, request, &response);
    } else {
      hyselam::v1::FindPlacesRequest request;
      request.set_map(kMap);
      request.set_name("room " + std::to_string(random() % places));
      hyselam::v1::FindPlacesResponse response;
      status = stub->FindPlaces(&context, request, &response);
    }
    // PlaceAt outside every room is NOT_FOUND: an answer, not an error.
    if (status.ok() || status.error_code() == grpc::StatusCode::NOT_FOUND) {
      window->Add(Since(start));
    } else if (++*errors <= 3) {
      std::fprintf(stderr, "query: %s\n", status.error_message().c_str());
    }
  }
}

void Chat(const std::string& address, int user, int places, int robots,
          const std::atomic<bool>& stop, Window* window,
          std::atomic<int64_t>* errors) {
  auto stub = hyselam::v1::ConversationService::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  static const char* kObjects[] = {
      "mug",           "stapler",        "red folder",
      "first aid kit", "laptop charger", "umbrella"};
  std::mt19937 random(300 + user);
  auto next = Clock::now();
  for (int k = 0; !stop; ++k) {
    // Each object moves between four rooms of its own: an object told in a
    // room where none of its name is becomes a new instance, so with any
    // room the map would grow all along, and the soak would measure the
    // growth of the map rather than of the server.
    const int which = static_cast<int>(random() % 6);
    const std::string object = kObjects[which];
    const std::string room =
        "room " +
        std::to_string((which * 25 + static_cast<int>(random() % 4)) % places);
    std::string text;
    switch (k % 4) {
      case 0:
        text = "The " + object + " is in " + room + ".";
        break;
      case 1:
        text = "Where is the " + object + "?";
        break;
      case 2:
        text = "Where are you right now?";
        break;
      default:
        text = "Which places have no name?";
    }
    grpc::ClientContext context;
    hyselam::v1::ConverseRequest request;
    request.set_map(kMap);
    request.set_robot("robot" + std::to_string(user % robots));
    request.set_user("user" + std::to_string(user));
    request.set_text(text);
    hyselam::v1::ConverseResponse response;
    const auto start = Clock::now();
    const grpc::Status status = stub->Converse(&context, request, &response);
    if (status.ok()) {
      window->Add(Since(start));
    } else if (++*errors <= 3) {
      std::fprintf(stderr, "Converse \"%s\": %s\n", text.c_str(),
                   status.error_message().c_str());
    }
    next += std::chrono::seconds(1);
    std::this_thread::sleep_until(next);
  }
}

// Reads the map's change stream until `stop`; reconnects from the last
// version when the server drops it.
void Watch(const std::string& address, const std::atomic<bool>& stop,
           std::atomic<int64_t>* events, std::atomic<int64_t>* dropped,
           std::vector<std::unique_ptr<grpc::ClientContext>>* contexts,
           std::mutex* mutex) {
  auto stub = hyselam::v1::MapService::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  int64_t version = 0;
  while (!stop) {
    grpc::ClientContext* context;
    {
      std::lock_guard<std::mutex> lock(*mutex);
      contexts->push_back(std::make_unique<grpc::ClientContext>());
      context = contexts->back().get();
    }
    hyselam::v1::WatchRequest request;
    request.set_map(kMap);
    request.set_from_version(version);
    request.set_include_poses(true);
    auto reader = stub->Watch(context, request);
    hyselam::v1::WatchResponse response;
    while (reader->Read(&response)) {
      ++*events;
      if (response.has_delta()) version = response.delta().version();
    }
    reader->Finish();
    if (!stop) ++*dropped;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int minutes = 10, robots = 8, chat = 4, watchers = 2, places = 150;
  double rate = 20;
  if (!hyselam::bench::CheckFlags(argc, argv, {"--minutes", "--robots", "--rate", "--chat", "--watchers", "--places"},
                                   "soak [--minutes N] [--robots N] [--rate HZ] [--chat N] [--watchers N] [--places N]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* value = argv[i + 1];
    if (flag == "--minutes")
      minutes = std::atoi(value);
    else if (flag == "--robots")
      robots = std::atoi(value);
    else if (flag == "--rate")
      rate = std::atof(value);
    else if (flag == "--chat")
      chat = std::atoi(value);
    else if (flag == "--watchers")
      watchers = std::atoi(value);
    else if (flag == "--places")
      places = std::atoi(value);
    else {
      std::fprintf(stderr, "unknown flag %s\n", argv[i]);
      return 2;
    }
  }
  if (minutes < 1 || robots < 1 || places < 1) {
    std::fprintf(stderr,
                 "--minutes, --robots and --places must be at least 1\n");
    return 2;
  }
  signal(SIGPIPE, SIG_IGN);
  hyselam::testing::TempDir dir;
  hyselam::testing::Daemon daemon(dir.File("soak.db"), dir.path());
  const std::string address = daemon.address();
  if (!BuildMap(address, kMap, places)) return 1;
  const double extent = 4.0 * std::ceil(std::sqrt(places));
  std::printf(
      "hyselamd pid %d on %s: %d places, %d robots at %.0f Hz, %d chat users, "
      "%d watchers, 2 query clients, %d minutes\n",
      daemon.pid(), address.c_str(), places, robots, rate, chat, watchers,
      minutes);

  std::atomic<bool> stop{false};
  std::atomic<int64_t> poses{0}, pose_errors{0}, query_errors{0},
      chat_errors{0}, events{0}, dropped{0};
  Window queries, conversations;
  std::vector<std::unique_ptr<grpc::ClientContext>> watch_contexts;
  std::mutex watch_mutex;
  std::vector<std::thread> threads;
  for (int r = 0; r < robots; ++r) {
    threads.emplace_back(DriveRobot, address, kMap, r, rate, extent,
                         std::cref(stop), &poses, &pose_errors);
  }
  // The chat users speak through the robots: let them register first.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  for (int c = 0; c < 2; ++c) {
    threads.emplace_back(Query, address, c, extent, places, std::cref(stop),
                         &queries, &query_errors);
  }
  for (int u = 0; u < chat; ++u) {
    threads.emplace_back(Chat, address, u, places, robots, std::cref(stop),
                         &conversations, &chat_errors);
  }
  for (int w = 0; w < watchers; ++w) {
    threads.emplace_back(Watch, address, std::cref(stop), &events, &dropped,
                         &watch_contexts, &watch_mutex);
  }

  std::printf("%6s %9s %9s %8s %8s %10s %8s %8s %9s %7s %8s\n", "minute",
              "rss_mib", "query_qps", "p50_ms", "p99_ms", "conv_p99", "poses",
              "events", "dropped", "errors", "objects");
  double first_rss = 0, half_rss = 0, last_rss = 0, first_p99 = 0, last_p99 = 0,
         peak_rss = 0;
  int64_t last_poses = 0, last_events = 0;
  const auto begin = Clock::now();
  for (int minute = 1; minute <= minutes; ++minute) {
    std::this_thread::sleep_until(begin + std::chrono::minutes(minute));
    size_t calls, conv_calls;
    double p50, p99, conv_p50, conv_p99;
    queries.Take(&calls, &p50, &p99);
    conversations.Take(&conv_calls, &conv_p50, &conv_p99);
    const double rss = RssMib(daemon.pid());
    const int64_t errors = pose_errors + query_errors + chat_errors;
    std::printf(
        "%6d %9.1f %9.0f %8.2f %8.2f %10.1f %8lld %8lld %9lld %7lld %8d\n",
        minute, rss, calls / 60.0, p50, p99, conv_p99,
        static_cast<long long>(poses - last_poses),
        static_cast<long long>(events - last_events),
        static_cast<long long>(dropped.load()), static_cast<long long>(errors),
        ObjectCount(address));
    std::fflush(stdout);
    last_poses = poses;
    last_events = events;
    if (minute == 1) {
      first_rss = rss;
      first_p99 = p99;
    }
    if (minute == (minutes + 1) / 2) half_rss = rss;
    last_rss = rss;
    last_p99 = p99;
    peak_rss = std::max(peak_rss, rss);
    if (!daemon.running() || rss == 0) {
      std::printf("hyselamd is gone\n");
      break;
    }
  }
  stop = true;
  {
    std::lock_guard<std::mutex> lock(watch_mutex);
    for (auto& context : watch_contexts) context->TryCancel();
  }
  for (std::thread& thread : threads) thread.join();
  const int64_t errors = pose_errors + query_errors + chat_errors;
  std::printf(
      "RSS after minute 1 %.1f MiB, at the end %.1f MiB (peak %.1f): growth "
      "%+.1f%%\n",
      first_rss, last_rss, peak_rss,
      100.0 * (last_rss - first_rss) / first_rss);
  std::printf("RSS growth over the second half (from minute %d): %+.1f%%\n",
              (minutes + 1) / 2, 100.0 * (last_rss - half_rss) / half_rss);
  std::printf("query p99 last minute / first minute: %.2f (%.2f / %.2f ms)\n",
              first_p99 > 0 ? last_p99 / first_p99 : 0.0, last_p99, first_p99);
  const size_t taken = static_cast<size_t>(minutes);
  const size_t third = std::max<size_t>(1, taken / 3);
  const double early = queries.PooledP99(0, third);
  const double late = queries.PooledP99(taken - third, taken);
  std::printf(
      "query p99 of the last %zu minutes / the first %zu: %.2f (%.2f / %.2f "
      "ms)\n",
      third, third, early > 0 ? late / early : 0.0, late, early);
  std::printf(
      "errors: %lld (poses %lld, queries %lld, chat %lld); watch streams "
      "dropped %lld\n",
      static_cast<long long>(errors),
      static_cast<long long>(pose_errors.load()),
      static_cast<long long>(query_errors.load()),
      static_cast<long long>(chat_errors.load()),
      static_cast<long long>(dropped.load()));
  const int exit_code = daemon.Stop();
  std::printf("hyselamd exit code %d\n", exit_code);
  return errors == 0 && exit_code == 0 ? 0 : 1;
}
