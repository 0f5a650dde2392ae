// hyselamd: the HySeLAM semantic-map server.
//
//   hyselamd --listen ADDR --db PATH [--config FILE] [--log-level LEVEL]
//            [--reflection] [--port-file PATH] [--tls-cert F --tls-key F]
//            [--tls-client-ca F] [--tokens F] [--insecure]
//   hyselamd --new-token SUBJECT ROLE

#include <malloc.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "absl/debugging/symbolize.h"
#include "server/common/logging.h"
#include "server/core/options.h"
#include "server/service/auth.h"
#include "server/service/server.h"

namespace {

void Usage() {
  std::fprintf(stderr,
               "usage: hyselamd [--listen ADDR] [--db PATH] [--config FILE]\n"
               "                [--log-level debug|info|warning|error] [--reflection]\n"
               "                [--port-file PATH] [--tls-cert F --tls-key F]\n"
               "                [--tls-client-ca F] [--tokens F] [--insecure]\n"
               "                [--http ADDR] [--http-root DIR]\n"
               "       hyselamd --new-token SUBJECT ROLE\n"
               "  --listen     address to serve on (default 127.0.0.1:50051; port 0\n"
               "               picks a free one)\n"
               "  --db         SQLite database, created on first start\n"
               "               (default var/hyselam.db)\n"
               "  --config     a ServerConfig in protobuf text format\n"
               "  --reflection serve gRPC server reflection\n"
               "  --port-file  write the bound port to this file once serving (and\n"
               "               the HTTP port on a second line with --http)\n"
               "  --http ADDR  also serve the HTTP port: JSON, live events, /metrics\n"
               "               and the web viewer (docs/http.md; off by default,\n"
               "               127.0.0.1:8080 is the usual choice)\n"
               "  --http-root DIR\n"
               "               serve the web viewer from this folder\n"
               "  --tls-cert F, --tls-key F\n"
               "               serve TLS with this PEM certificate chain and key\n"
               "  --tls-client-ca F\n"
               "               require client certificates signed by these CAs\n"
               "  --tokens F   require a token on every call (file format in\n"
               "               docs/security.md); SIGHUP reloads it\n"
               "  --insecure   allow an address other than loopback without TLS\n"
               "               and tokens (a warning on every start)\n"
               "  --new-token SUBJECT ROLE\n"
               "               print a new token and its line for the tokens file\n"
               "               (ROLE: robot, chat, planner or operator)\n");
}

}  // namespace

int main(int argc, char** argv) {
  absl::InitializeSymbolizer(argv[0]);
  // gRPC serves calls on a pool of threads, and glibc gives each thread that
  // allocates an arena of its own, which keeps what it frees: the server's
  // RSS crept up by 6% in the ten-minute soak and 8% in twenty. Two arenas
  // hold it within 2% and cost no throughput there (docs/benchmarks.md).
  // MALLOC_ARENA_MAX in the environment still decides when set.
  if (std::getenv("MALLOC_ARENA_MAX") == nullptr) mallopt(M_ARENA_MAX, 2);
  std::string listen, db, config_path, log_level, port_file, tls_cert, tls_key, tls_client_ca,
      tokens, http, http_root;
  bool reflection = false, insecure = false;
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
    else if (arg == "--tls-cert") value(&tls_cert);
    else if (arg == "--tls-key") value(&tls_key);
    else if (arg == "--tls-client-ca") value(&tls_client_ca);
    else if (arg == "--tokens") value(&tokens);
    else if (arg == "--http") value(&http);
    else if (arg == "--http-root") value(&http_root);
    else if (arg == "--insecure") insecure = true;
    else if (arg == "--new-token") {
      if (i + 2 >= argc) {
        std::fprintf(stderr, "hyselamd: --new-token needs SUBJECT and ROLE\n");
        return 2;
      }
      const std::string subject = argv[i + 1], role = argv[i + 2];
      auto token = hyselam::service::NewToken();
      if (!token.ok()) {
        std::fprintf(stderr, "hyselamd: %s\n", std::string(token.status().message()).c_str());
        return 1;
      }
      const std::string line =
          "sha256:" + hyselam::service::Sha256Hex(*token) + " " + subject + " " + role;
      auto checked = hyselam::service::TokenTable::Parse(line, "the new line");
      if (!checked.ok()) {
        std::fprintf(stderr, "hyselamd: %s\n", std::string(checked.status().message()).c_str());
        return 2;
      }
      std::printf("token (give it to %s; it is not stored):\n  %s\n"
                  "line for the tokens file:\n  %s\n",
                  subject.c_str(), token->c_str(), line.c_str());
      return 0;
    }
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
  if (!tls_cert.empty()) config.set_tls_cert(tls_cert);
  if (!tls_key.empty()) config.set_tls_key(tls_key);
  if (!tls_client_ca.empty()) config.set_tls_client_ca(tls_client_ca);
  if (!tokens.empty()) config.set_tokens_file(tokens);
  if (insecure) config.set_insecure(true);
  if (!http.empty()) config.set_http_listen(http);
  if (!http_root.empty()) config.set_http_root(http_root);
  config = hyselam::core::WithDefaults(config);

  // Block the stop signals in every thread; this one waits for them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = hyselam::service::HyselamServer::Start(config);
  if (!server.ok()) {
    LOG_ERROR << "cannot start: " << server.status();
    return 1;
  }
  if (!port_file.empty()) {
    const std::string temporary = port_file + ".tmp";
    std::ofstream out(temporary);
    out << (*server)->port() << "\n";
    if ((*server)->http_port() > 0) out << (*server)->http_port() << "\n";
    out.close();
    std::rename(temporary.c_str(), port_file.c_str());
  }
  int received = 0;
  while (sigwait(&signals, &received) == 0 && received == SIGHUP) {
    const absl::Status reloaded = (*server)->ReloadTokens();
    if (reloaded.ok()) {
      LOG_INFO << "SIGHUP: tokens reloaded";
    } else {
      LOG_ERROR << "SIGHUP: the tokens in use stay: " << reloaded;
    }
  }
  LOG_INFO << "received " << strsignal(received) << ", shutting down";
  (*server)->Shutdown();
  return 0;
}
