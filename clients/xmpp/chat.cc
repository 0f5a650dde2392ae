#include "clients/xmpp/chat.h"

#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace hyselam::xmpp {
namespace {

// Whether `s` starts with one of `prefixes`; `rest` is what follows.
bool After(const std::string& s, std::initializer_list<const char*> prefixes, std::string* rest) {
  for (const char* prefix : prefixes) {
    if (absl::StartsWith(s, prefix)) {
      *rest = std::string(absl::StripAsciiWhitespace(s.substr(std::string(prefix).size())));
      return true;
    }
  }
  return false;
}

}  // namespace

std::string BareJid(absl::string_view jid) {
  return absl::AsciiStrToLower(jid.substr(0, jid.find('/')));
}

bool Allowed(const config::XmppBridgeConfig& config, absl::string_view bare_jid) {
  const size_t at = bare_jid.find('@');
  for (const std::string& entry : config.allow()) {
    const std::string e = absl::AsciiStrToLower(entry);
    if (e == bare_jid) return true;
    if (!e.empty() && e[0] == '@' && at != absl::string_view::npos && bare_jid.substr(at) == e) {
      return true;
    }
  }
  return false;
}

config::XmppBridgeConfig WithDefaults(config::XmppBridgeConfig c) {
  if (c.xmpp_port() == 0) c.set_xmpp_port(5222);
  if (c.tls().empty()) c.set_tls("required");
  if (c.server().empty()) c.set_server("127.0.0.1:50051");
  if (c.max_message_bytes() == 0) c.set_max_message_bytes(65536);
  if (c.max_messages_per_second() == 0) c.set_max_messages_per_second(5);
  if (c.max_reply_chars() == 0) c.set_max_reply_chars(1500);
  if (c.converse_timeout_seconds() == 0) c.set_converse_timeout_seconds(20);
  if (c.workers() == 0) c.set_workers(4);
  return c;
}

Command ReadCommand(absl::string_view text) {
  // `original` keeps the case of map and robot names; `s` is for matching.
  std::string original(absl::StripAsciiWhitespace(text));
  while (!original.empty() &&
         (original.back() == '.' || original.back() == '!' || original.back() == '?')) {
    original.pop_back();
  }
  const std::string s = absl::AsciiStrToLower(original);
  Command c;
  std::string rest;
  auto argument = [&] { return original.substr(original.size() - rest.size()); };
  if (s == "help" || s.empty() || s == "commands") {
    c.kind = Command::Kind::kHelp;
  } else if (After(s, {"use map ", "use the map ", "switch to map "}, &rest) && !rest.empty()) {
    c.kind = Command::Kind::kUseMap;
    c.argument = argument();
  } else if (s == "i am not with a robot" || s == "i'm not with a robot" || s == "no robot") {
    c.kind = Command::Kind::kNoRobot;
  } else if (After(s, {"i am with ", "i'm with ", "im with ", "with robot ", "with "}, &rest) &&
             !rest.empty() && rest.find(' ') == std::string::npos) {
    c.kind = Command::Kind::kWithRobot;
    c.argument = argument();
  } else if (s == "which robots are there" || s == "which robots" || s == "robots" ||
             s == "list robots" || s == "what robots are there") {
    c.kind = Command::Kind::kListRobots;
  } else if (After(s, {"tell me about ", "subscribe to "}, &rest) || s == "subscribe") {
    c.kind = Command::Kind::kSubscribe;
    c.argument = argument();
  } else if (s == "stop telling me" || s == "unsubscribe") {
    c.kind = Command::Kind::kUnsubscribe;
  } else if (s == "status") {
    c.kind = Command::Kind::kStatus;
  }
  return c;
}

std::string HelpText() {
  return "I relay what you say to the building's map. Tell me about the rooms (\"On your left "
         "is the kitchen, then the lab\"), ask (\"where is the red mug?\", \"how do I get to "
         "the lab?\"), or use these: \"use map NAME\", \"I am with ROBOT\", \"which robots are "
         "there?\", \"tell me about MAP\" (I tell you when a robot is somewhere without a name), "
         "\"stop telling me\", \"status\".";
}

std::string NameInAnswer(absl::string_view text) {
  std::string s(absl::StripAsciiWhitespace(text));
  if (s.empty() || absl::EndsWith(s, "?")) return "";
  while (!s.empty() && (s.back() == '.' || s.back() == '!')) s.pop_back();
  const std::string lower = absl::AsciiStrToLower(s);
  for (const char* decline : {"no idea", "don't know", "dont know", "do not know", "not sure",
                              "dunno", "no clue"}) {
    if (absl::StrContains(lower, decline)) return "";
  }
  size_t cut = 0;
  for (const char* prefix :
       {"it's called ", "it is called ", "that's called ", "we call it ", "call it ",
        "they call it ", "the name is ", "its name is ", "it's the ", "it is the ",
        "that's the ", "that is the ", "this is the ", "it's ", "it is ", "that's ",
        "that is ", "this is ", "the "}) {
    if (absl::StartsWith(lower, prefix)) {
      cut = std::string(prefix).size();
      break;
    }
  }
  std::string name(absl::StripAsciiWhitespace(s.substr(cut)));
  if (absl::StartsWith(absl::AsciiStrToLower(name), "the ")) name = name.substr(4);
  const std::vector<absl::string_view> words = absl::StrSplit(name, ' ', absl::SkipEmpty());
  if (words.empty() || words.size() > 6) return "";
  return name;
}

std::vector<std::string> SplitReply(absl::string_view text, size_t max_chars) {
  std::vector<std::string> parts;
  std::string rest(absl::StripAsciiWhitespace(text));
  max_chars = std::max<size_t>(max_chars, 2);
  while (rest.size() > max_chars) {
    size_t cut = std::string::npos;
    // The last sentence end that fits.
    for (size_t i = max_chars; i > 0; --i) {
      const char c = rest[i - 1];
      if ((c == '.' || c == '!' || c == '?') && (i == rest.size() || rest[i] == ' ')) {
        cut = i;
        break;
      }
    }
    if (cut == std::string::npos) {
      const size_t space = rest.rfind(' ', max_chars);
      cut = space == std::string::npos || space == 0 ? max_chars : space;
    }
    parts.emplace_back(absl::StripAsciiWhitespace(rest.substr(0, cut)));
    rest = std::string(absl::StripAsciiWhitespace(rest.substr(cut)));
  }
  if (!rest.empty()) parts.push_back(rest);
  return parts;
}

bool FloodGate::Admit(double now) {
  if (last_ >= 0) tokens_ = std::min(2 * rate_, tokens_ + (now - last_) * rate_);
  last_ = now;
  if (tokens_ < 1) return false;
  tokens_ -= 1;
  return true;
}

}  // namespace hyselam::xmpp
