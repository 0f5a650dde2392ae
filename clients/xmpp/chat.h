// What the chat bridge decides about a line of chat, without XMPP or gRPC:
// who may talk, the bridge's own commands, answers to "what is this place
// called?", long replies in parts, and the flood gate.
#ifndef HYSELAM_CLIENTS_XMPP_CHAT_H_
#define HYSELAM_CLIENTS_XMPP_CHAT_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "hyselam/config/options.pb.h"

namespace hyselam::xmpp {

// "ana@example.org/phone" -> "ana@example.org" (lower case).
std::string BareJid(absl::string_view jid);

// Whether the bare JID is on the allow-list (a JID, or "@domain").
bool Allowed(const config::XmppBridgeConfig& config, absl::string_view bare_jid);

// The config with its defaults filled in.
config::XmppBridgeConfig WithDefaults(config::XmppBridgeConfig config);

struct Command {
  enum class Kind {
    kNone,         // not a command: the line goes to Converse
    kHelp,         // "help", "?"
    kUseMap,       // "use map office"
    kWithRobot,    // "I am with r1", "with r1"
    kNoRobot,      // "I am not with a robot"
    kListRobots,   // "which robots are there?"
    kSubscribe,    // "tell me about office" (empty: the current map)
    kUnsubscribe,  // "stop telling me"
    kStatus,       // "status": the map and robot in use
  };
  Kind kind = Kind::kNone;
  std::string argument;
};
Command ReadCommand(absl::string_view text);

std::string HelpText();

// The name in a reply to "what is this place called?" ("it's the
// kitchen", "the kitchen", "we call it the den."); empty when the line is
// not such an answer (a question, a long sentence, "no idea").
std::string NameInAnswer(absl::string_view text);

// Splits `text` into parts of at most `max_chars`, at sentence ends where
// possible, else at a space; never inside a word shorter than `max_chars`.
std::vector<std::string> SplitReply(absl::string_view text, size_t max_chars);

// At most `per_second` messages a second, with bursts of twice that.
class FloodGate {
 public:
  explicit FloodGate(double per_second) : rate_(per_second), tokens_(2 * per_second) {}
  // REQUIRES: `now_seconds` does not go back.
  bool Admit(double now_seconds);

 private:
  double rate_;
  double tokens_;
  double last_ = -1;
};

}  // namespace hyselam::xmpp

#endif  // HYSELAM_CLIENTS_XMPP_CHAT_H_
