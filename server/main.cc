// hyselamd: the HySeLAM semantic-map server.
//
//   hyselamd --listen ADDR --db PATH [--config FILE] [--log-level LEVEL]
//            [--reflection] [--port-file PATH]

#include <signal.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "server/common/logging.h"
#include "server/core/options.h"
#include "server/service/server.h"

namespace {

void Usage() {
  std::fprintf(stderr,
               "usage: hyselamd [--listen ADDR] [--db PATH] [--config FILE]\n"
               "                [--log-level debug|info|warning|error] [--reflection]\n"
               "                [--port-file PATH]\n"
               "  --listen     address to serve on (default 127.0.0.1:50051; port 0\n"
               "               picks a free one)\n"
               "  --db         SQLite database, created on first start\n"
               "               (default var/hyselam.db)\n"
               "  --config     a ServerConfig in protobuf text format\n"
               "  --reflection serve gRPC server reflection\n"
               "  --port-file  write the bound port to this file once serving\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string listen, db, config_path, log_level, port_file;
  bool reflection = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hyselamd: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      *out = argv[++i];
    };
    if (arg == "--listen") value(&listen);
    else if (arg == "--db") value(&db);
    else if (arg == "--config") value(&config_path);
    else if (arg == "--log-level") value(&log_level);
    else if (arg == "--port-file") value(&port_file);
    else if (arg == "--reflection") reflection = true;
    else if (arg == "--help" || arg == "-h") {
      Usage();
      return 0;
    } else {
      std::fprintf(stderr, "hyselamd: unknown argument '%s'\n", arg.c_str());
      Usage();
      return 2;
    }
  }

  hyselam::config::ServerConfig config;
  if (!config_path.empty()) {
    auto parsed = hyselam::core::ReadServerConfig(config_path);
    if (!parsed.ok()) {
      std::fprintf(stderr, "hyselamd: %s\n", std::string(parsed.status().message()).c_str());
      return 2;
    }
    config = *parsed;
  }
  if (!listen.empty()) config.set_listen(listen);
  if (!db.empty()) config.set_db(db);
  if (!log_level.empty()) config.set_log_level(log_level);
  if (reflection) config.set_reflection(true);
  config = hyselam::core::WithDefaults(config);

  // Block the stop signals in every thread; this one waits for them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = hyselam::service::HyselamServer::Start(config);
  if (!server.ok()) {
    LOG_ERROR << "cannot start: " << server.status();
    return 1;
  }
  if (!port_file.empty()) {
    const std::string temporary = port_file + ".tmp";
    std::ofstream(temporary) << (*server)->port() << "\n";
    std::rename(temporary.c_str(), port_file.c_str());
  }
  int received = 0;
  sigwait(&signals, &received);
  LOG_INFO << "received " << strsignal(received) << ", shutting down";
  (*server)->Shutdown();
  return 0;
}
