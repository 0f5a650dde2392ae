// hyselam-xmpp: relays chat between an XMPP account and hyselamd.
//
// Threads: the caller of Run() owns the XMPP connection (libstrophe is not
// thread-safe) and only reads stanzas and writes queued replies; workers
// call hyselamd (one user's messages always go to the same worker, so they
// keep their order); one watcher per map that someone follows turns
// ask-for-name events into questions in chat. Nothing that calls hyselamd
// ever runs on the XMPP thread.
#ifndef HYSELAM_CLIENTS_XMPP_BRIDGE_H_
#define HYSELAM_CLIENTS_XMPP_BRIDGE_H_

#include <atomic>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"

namespace hyselam::xmpp {

class Bridge {
 public:
  // REQUIRES: `config` has its defaults (WithDefaults) and a readable
  // password file.
  static absl::StatusOr<std::unique_ptr<Bridge>> Create(const config::XmppBridgeConfig& config);
  ~Bridge();

  // Connects, serves and reconnects (with backoff) until Stop().
  void Run();
  // From any thread (a signal handler's thread): Run() returns soon after.
  void Stop();

 private:
  Bridge() = default;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace hyselam::xmpp

#endif  // HYSELAM_CLIENTS_XMPP_BRIDGE_H_
