// hyselam-xmpp: people talk to the map from an ordinary chat client.
//
//   hyselam-xmpp --config FILE
//
// FILE is a hyselam.config.XmppBridgeConfig in protobuf text format
// (proto/hyselam/config/options.proto documents every field; docs/chat.md
// has an example). SIGTERM or SIGINT stops it cleanly.

#include <signal.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "clients/xmpp/bridge.h"
#include "clients/xmpp/chat.h"
#include "google/protobuf/text_format.h"

int main(int argc, char** argv) {
  std::string config_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (arg == "--help" || arg == "-h") {
      std::printf("usage: hyselam-xmpp --config FILE\n"
                  "  FILE: a hyselam.config.XmppBridgeConfig in protobuf text format\n"
                  "        (docs/chat.md)\n");
      return 0;
    } else {
      std::fprintf(stderr, "hyselam-xmpp: unknown argument '%s' (see --help)\n", arg.c_str());
      return 2;
    }
  }
  if (config_path.empty()) {
    std::fprintf(stderr, "hyselam-xmpp: --config FILE is required (see --help)\n");
    return 2;
  }
  std::ifstream in(config_path);
  if (!in) {
    std::fprintf(stderr, "hyselam-xmpp: cannot read %s\n", config_path.c_str());
    return 2;
  }
  std::stringstream text;
  text << in.rdbuf();
  hyselam::config::XmppBridgeConfig config;
  if (!google::protobuf::TextFormat::ParseFromString(text.str(), &config)) {
    std::fprintf(stderr, "hyselam-xmpp: %s is not a valid XmppBridgeConfig\n",
                 config_path.c_str());
    return 2;
  }
  config = hyselam::xmpp::WithDefaults(config);

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto bridge = hyselam::xmpp::Bridge::Create(config);
  if (!bridge.ok()) {
    std::fprintf(stderr, "hyselam-xmpp: %s\n", std::string(bridge.status().message()).c_str());
    return 2;
  }
  std::thread waiter([&] {
    int received = 0;
    sigwait(&signals, &received);
    std::fprintf(stderr, "hyselam-xmpp: %s, stopping\n", strsignal(received));
    (*bridge)->Stop();
  });
  (*bridge)->Run();
  // Run() also returns when... only on Stop(); the waiter has returned.
  waiter.join();
  bridge->reset();
  std::fprintf(stderr, "hyselam-xmpp: stopped\n");
  return 0;
}
