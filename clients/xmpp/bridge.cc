#include "clients/xmpp/bridge.h"

#include <grpcpp/grpcpp.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <strophe.h>
#include <sys/socket.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/xmpp/chat.h"
#include "hyselam/v1/conversation_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"

namespace hyselam::xmpp {
namespace {

using Clock = std::chrono::steady_clock;

constexpr char kUnreachable[] =
    "The map server is not reachable, try again in a minute.";

double Now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

void Log(const std::string& line) { std::fprintf(stderr, "hyselam-xmpp: %s\n", line.c_str()); }

bool ReadFirstLine(const std::string& path, std::string* line) {
  std::ifstream in(path);
  if (!in) return false;
  std::getline(in, *line);
  while (!line->empty() && (line->back() == '\r' || line->back() == ' ')) line->pop_back();
  return true;
}

// Chat lines are small: send them at once (no Nagle delay), and keep the
// connection alive.
int SocketOptions(xmpp_conn_t* conn, void* socket) {
  const int fd = *static_cast<int*>(socket);
  const int on = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  return xmpp_sockopt_cb_keepalive(conn, socket);
}

struct Incoming {
  std::string bare;  // the user
  std::string body;
};

// What the bridge keeps per chat user.
struct User {
  std::string map;
  std::string robot;  // the robot's id
  std::string robot_name;
  bool subscribed = false;
  // The ask-for-name question this user was asked last and has not
  // answered: its event, place and map.
  std::string pending_event, pending_place, pending_map;
};

}  // namespace

struct Bridge::State {
  config::XmppBridgeConfig config;
  std::string password;
  std::string token;
  std::atomic<bool> stopping{false};

  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::ConversationService::Stub> conversation;
  std::unique_ptr<v1::PlaceService::Stub> places;
  std::unique_ptr<v1::RobotService::Stub> robots;
  std::unique_ptr<v1::MapService::Stub> maps;

  // Replies waiting for the XMPP thread; kept while disconnected.
  std::mutex outbox_mutex;
  std::deque<std::pair<std::string, std::string>> outbox;  // (to, body)

  struct Worker {
    std::mutex mutex;
    std::condition_variable wake;
    std::deque<Incoming> queue;
    std::thread thread;
  };
  std::vector<std::unique_ptr<Worker>> workers;

  std::mutex users_mutex;
  std::map<std::string, User> users;  // by bare JID

  // Watchers, one per map someone follows; their calls, to cancel them.
  std::mutex watch_mutex;
  std::map<std::string, std::thread> watchers;
  std::set<grpc::ClientContext*> live_calls;

  // Owned by the XMPP thread.
  xmpp_ctx_t* ctx = nullptr;
  xmpp_conn_t* conn = nullptr;
  bool connected = false;
  bool connection_ended = false;
  std::set<std::string> refused;
  std::map<std::string, FloodGate> gates;
  std::map<std::string, double> slowed_at;

  std::unique_ptr<grpc::ClientContext> Context(double seconds) const {
    auto context = std::make_unique<grpc::ClientContext>();
    if (seconds > 0) {
      context->set_deadline(std::chrono::system_clock::now() +
                            std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
    }
    if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
    return context;
  }

  // One unary call to hyselamd, with the token and the configured deadline.
  template <typename Stub, typename Request, typename Response>
  grpc::Status Call(Stub& stub,
                    grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
                    const Request& request, Response* response) const {
    auto context = Context(config.converse_timeout_seconds());
    return (stub.*method)(context.get(), request, response);
  }

  void Say(const std::string& to, const std::string& text) {
    std::lock_guard<std::mutex> lock(outbox_mutex);
    for (std::string& part : SplitReply(text, config.max_reply_chars())) {
      outbox.emplace_back(to, std::move(part));
    }
  }

  // --- Workers: everything that calls hyselamd ---------------------------

  static std::string Failure(const grpc::Status& status) {
    switch (status.error_code()) {
      case grpc::StatusCode::UNAVAILABLE:
      case grpc::StatusCode::DEADLINE_EXCEEDED:
        return kUnreachable;
      case grpc::StatusCode::UNAUTHENTICATED:
      case grpc::StatusCode::PERMISSION_DENIED:
        return "The map server does not let me do that (" + status.error_message() + ").";
      default:
        return "Sorry: " + status.error_message();
    }
  }

  User Snapshot(const std::string& bare) {
    std::lock_guard<std::mutex> lock(users_mutex);
    User& user = users[bare];
    if (user.map.empty()) user.map = config.default_map();
    return user;
  }

  void Handle(const Incoming& in) {
    const User user = Snapshot(in.bare);
    const Command command = ReadCommand(in.body);
    switch (command.kind) {
      case Command::Kind::kHelp:
        Say(in.bare, HelpText());
        return;
      case Command::Kind::kStatus:
        Say(in.bare, absl::StrCat(user.map.empty() ? "No map yet." : "Map: " + user.map + ".",
                                  user.robot.empty() ? " No robot." : " Robot: " + user.robot_name + ".",
                                  user.subscribed ? " I tell you about places without a name." : ""));
        return;
      case Command::Kind::kUseMap: {
        v1::GetMapRequest request;
        request.set_map(command.argument);
        v1::GetMapResponse response;
        const grpc::Status status = Call(*maps, &v1::MapService::Stub::GetMap, request, &response);
        if (!status.ok()) {
          Say(in.bare, status.error_code() == grpc::StatusCode::NOT_FOUND
                           ? "I know no map called " + command.argument + "."
                           : Failure(status));
          return;
        }
        {
          std::lock_guard<std::mutex> lock(users_mutex);
          User& u = users[in.bare];
          u.map = response.map().name();
          u.robot.clear();
          u.robot_name.clear();
        }
        Say(in.bare, "Now talking about the map " + response.map().name() + ".");
        return;
      }
      case Command::Kind::kNoRobot: {
        std::lock_guard<std::mutex> lock(users_mutex);
        users[in.bare].robot.clear();
        users[in.bare].robot_name.clear();
        Say(in.bare, "Fine: you are not with a robot.");
        return;
      }
      case Command::Kind::kWithRobot: {
        v1::GetRobotRequest request;
        request.set_robot(command.argument);
        v1::GetRobotResponse response;
        const grpc::Status status =
            Call(*robots, &v1::RobotService::Stub::GetRobot, request, &response);
        if (!status.ok()) {
          Say(in.bare, status.error_code() == grpc::StatusCode::NOT_FOUND
                           ? "I know no robot called " + command.argument +
                                 ". Ask \"which robots are there?\""
                           : Failure(status));
          return;
        }
        std::string map;
        {
          std::lock_guard<std::mutex> lock(users_mutex);
          User& u = users[in.bare];
          u.robot = response.state().robot().id();
          u.robot_name = response.state().robot().name().empty() ? u.robot
                                                                  : response.state().robot().name();
          map = u.map;
        }
        if (!map.empty()) Follow(map);
        Say(in.bare, "You are with " + command.argument + "." +
                         (map.empty() ? " Which map? Say \"use map NAME\"." : ""));
        return;
      }
      case Command::Kind::kListRobots: {
        v1::ListRobotsRequest request;
        request.set_map(user.map);
        v1::ListRobotsResponse response;
        const grpc::Status status =
            Call(*robots, &v1::RobotService::Stub::ListRobots, request, &response);
        if (!status.ok()) {
          Say(in.bare, Failure(status));
          return;
        }
        std::vector<std::string> names;
        for (const v1::RobotState& r : response.robots()) {
          names.push_back(r.robot().name().empty() ? r.robot().id() : r.robot().name());
        }
        Say(in.bare, names.empty() ? "There are no robots yet."
                                   : "Robots: " + absl::StrJoin(names, ", ") + ".");
        return;
      }
      case Command::Kind::kSubscribe: {
        const std::string map = command.argument.empty() ? user.map : command.argument;
        if (map.empty()) {
          Say(in.bare, "About which map? Say \"tell me about MAP\".");
          return;
        }
        {
          std::lock_guard<std::mutex> lock(users_mutex);
          users[in.bare].subscribed = true;
          users[in.bare].map = map;
        }
        Follow(map);
        Say(in.bare, "I will tell you when a robot on " + map + " is in a place without a name.");
        return;
      }
      case Command::Kind::kUnsubscribe: {
        std::lock_guard<std::mutex> lock(users_mutex);
        users[in.bare].subscribed = false;
        Say(in.bare, "I will not tell you about places any more.");
        return;
      }
      case Command::Kind::kNone:
        break;
    }
    if (user.map.empty()) {
      Say(in.bare, "Which map are we talking about? Say \"use map NAME\" (or \"help\").");
      return;
    }
    if (!user.pending_place.empty() && AnswerAskForName(in, user)) return;
    v1::ConverseRequest request;
    request.set_map(user.map);
    request.set_robot(user.robot);
    request.set_user(in.bare);
    request.set_text(in.body);
    v1::ConverseResponse response;
    const grpc::Status status =
        Call(*conversation, &v1::ConversationService::Stub::Converse, request, &response);
    if (!status.ok()) {
      Say(in.bare, status.error_code() == grpc::StatusCode::NOT_FOUND
                       ? "Sorry: " + status.error_message() + ". Say \"use map NAME\"."
                       : Failure(status));
      return;
    }
    Say(in.bare, response.reply());
  }

  // "The kitchen" after "what is this place called?": names that place.
  bool AnswerAskForName(const Incoming& in, const User& user) {
    const std::string name = NameInAnswer(in.body);
    if (name.empty()) return false;
    v1::AddNameRequest request;
    request.set_map(user.pending_map);
    request.set_place(user.pending_place);
    request.set_text(name);
    request.set_role(v1::WORD_ROLE_NAME);
    v1::AddNameResponse response;
    const grpc::Status status = Call(*places, &v1::PlaceService::Stub::AddName, request, &response);
    {
      std::lock_guard<std::mutex> lock(users_mutex);
      User& u = users[in.bare];
      if (u.pending_place == user.pending_place) {
        u.pending_place.clear();
        u.pending_event.clear();
      }
    }
    if (status.error_code() == grpc::StatusCode::UNAVAILABLE) {
      Say(in.bare, kUnreachable);
    } else if (!status.ok()) {
      Say(in.bare, "I could not name it: " + status.error_message() + ".");
    } else {
      Say(in.bare, "Thank you: I named that place " + name + ".");
    }
    return true;
  }

  // --- Watchers: ask-for-name events ------------------------------------

  void Follow(const std::string& map) {
    std::lock_guard<std::mutex> lock(watch_mutex);
    if (stopping || watchers.count(map) > 0) return;
    watchers.emplace(map, std::thread([this, map] { Watch(map); }));
  }

  void Watch(const std::string& map) {
    double backoff = 1;
    int64_t version = 0;
    while (!stopping) {
      auto context = Context(0);
      {
        std::lock_guard<std::mutex> lock(watch_mutex);
        if (stopping) return;
        live_calls.insert(context.get());
      }
      v1::WatchRequest request;
      request.set_map(map);
      request.set_from_version(version);
      auto stream = maps->Watch(context.get(), request);
      v1::WatchResponse event;
      while (stream->Read(&event)) {
        backoff = 1;
        if (event.has_delta()) version = event.delta().version();
        if (event.has_snapshot()) version = event.snapshot().info().version();
        if (event.has_ask_for_name()) AskForName(map, event.ask_for_name());
      }
      const grpc::Status status = stream->Finish();
      {
        std::lock_guard<std::mutex> lock(watch_mutex);
        live_calls.erase(context.get());
      }
      if (stopping) return;
      if (status.error_code() == grpc::StatusCode::NOT_FOUND) {
        Log("no map " + map + " to watch");
        std::lock_guard<std::mutex> lock(watch_mutex);
        watchers[map].detach();
        watchers.erase(map);
        return;
      }
      Log("watching " + map + " ended (" + status.error_message() + "); again in " +
          std::to_string(static_cast<int>(backoff)) + " s");
      for (double waited = 0; waited < backoff && !stopping; waited += 0.1) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      backoff = std::min(30.0, backoff * 2);
    }
  }

  void AskForName(const std::string& map, const v1::AskForName& ask) {
    std::vector<std::pair<std::string, std::string>> asked;  // (user, robot)
    {
      std::lock_guard<std::mutex> lock(users_mutex);
      for (auto& [bare, user] : users) {
        if (ask.cancelled()) {
          // A withdrawn question is not asked, nor waited for.
          if (user.pending_event == ask.event_id()) {
            user.pending_event.clear();
            user.pending_place.clear();
          }
          continue;
        }
        if (user.map != map) continue;
        if (!(user.subscribed || user.robot == ask.robot_id())) continue;
        user.pending_event = ask.event_id();
        user.pending_place = ask.place_id();
        user.pending_map = map;
        asked.emplace_back(bare, user.robot == ask.robot_id() && !user.robot_name.empty()
                                     ? user.robot_name
                                     : ask.robot_id());
      }
    }
    for (const auto& [bare, robot] : asked) {
      Say(bare, robot + " is in a place that has no name yet. What is it called?");
    }
  }

  // --- The XMPP thread ---------------------------------------------------

  static constexpr double kPingEvery = 10;
  static constexpr double kPingTimeout = 10;
  double ping_sent_at = 0;  // 0: no ping waiting for its answer

  void SendPing() {
    xmpp_stanza_t* iq = xmpp_iq_new(ctx, "get", "hyselam-ping");
    const std::string domain = config.jid().substr(config.jid().find('@') + 1);
    xmpp_stanza_set_to(iq, domain.c_str());
    xmpp_stanza_t* ping = xmpp_stanza_new(ctx);
    xmpp_stanza_set_name(ping, "ping");
    xmpp_stanza_set_ns(ping, "urn:xmpp:ping");
    xmpp_stanza_add_child(iq, ping);
    xmpp_stanza_release(ping);
    xmpp_send(conn, iq);
    xmpp_stanza_release(iq);
    ping_sent_at = Now();
  }

  static int PingAnswered(xmpp_conn_t*, xmpp_stanza_t*, void* data) {
    static_cast<State*>(data)->ping_sent_at = 0;
    return 1;
  }

  void Queue(const std::string& bare, const std::string& body) {
    Worker& worker = *workers[std::hash<std::string>()(bare) % workers.size()];
    {
      std::lock_guard<std::mutex> lock(worker.mutex);
      worker.queue.push_back({bare, body});
    }
    worker.wake.notify_one();
  }

  void SendNow(const std::string& to, const std::string& body) {
    xmpp_stanza_t* message = xmpp_message_new(ctx, "chat", to.c_str(), nullptr);
    xmpp_message_set_body(message, body.c_str());
    xmpp_send(conn, message);
    xmpp_stanza_release(message);
  }

  void FlushOutbox() {
    std::deque<std::pair<std::string, std::string>> sending;
    {
      std::lock_guard<std::mutex> lock(outbox_mutex);
      sending.swap(outbox);
    }
    for (const auto& [to, body] : sending) SendNow(to, body);
  }

  void OnMessage(xmpp_stanza_t* stanza) {
    const char* type = xmpp_stanza_get_type(stanza);
    if (type != nullptr && (std::string(type) == "error" || std::string(type) == "groupchat")) {
      return;
    }
    const char* from = xmpp_stanza_get_from(stanza);
    xmpp_stanza_t* body = xmpp_stanza_get_child_by_name(stanza, "body");
    if (from == nullptr || body == nullptr) return;  // typing notifications and the like
    char* text = xmpp_stanza_get_text(body);
    const std::string said = text == nullptr ? "" : text;
    if (text != nullptr) xmpp_free(ctx, text);
    const std::string bare = BareJid(from);
    if (!Allowed(config, bare)) {
      // One polite refusal; nothing reaches the map.
      if (refused.insert(bare).second) {
        SendNow(bare, "Sorry, I only talk with the people of this building's team.");
        Log("refused " + bare);
      }
      return;
    }
    if (said.size() > static_cast<size_t>(config.max_message_bytes())) {
      SendNow(bare, absl::StrCat("That message is too long for me (over ",
                                 config.max_message_bytes() / 1024, " KiB): say it in parts."));
      return;
    }
    auto gate = gates.try_emplace(bare, config.max_messages_per_second()).first;
    const double now = Now();
    if (!gate->second.Admit(now)) {
      double& last = slowed_at[bare];
      if (now - last > 1) {
        SendNow(bare, "Slow down a little, please: I skipped what you sent in the last second.");
        last = now;
      }
      return;
    }
    Queue(bare, said);
  }

  void OnPresence(xmpp_stanza_t* stanza) {
    const char* type = xmpp_stanza_get_type(stanza);
    const char* from = xmpp_stanza_get_from(stanza);
    if (type == nullptr || from == nullptr || std::string(type) != "subscribe") return;
    const std::string bare = BareJid(from);
    const bool allowed = Allowed(config, bare);
    xmpp_stanza_t* answer = xmpp_presence_new(ctx);
    xmpp_stanza_set_type(answer, allowed ? "subscribed" : "unsubscribed");
    xmpp_stanza_set_to(answer, bare.c_str());
    xmpp_send(conn, answer);
    xmpp_stanza_release(answer);
    if (allowed) {
      xmpp_stanza_t* back = xmpp_presence_new(ctx);
      xmpp_stanza_set_type(back, "subscribe");
      xmpp_stanza_set_to(back, bare.c_str());
      xmpp_send(conn, back);
      xmpp_stanza_release(back);
    }
  }

  void OnIq(xmpp_stanza_t* stanza) {
    const char* type = xmpp_stanza_get_type(stanza);
    if (type == nullptr || std::string(type) != "get") return;
    xmpp_stanza_t* reply = xmpp_stanza_reply(stanza);
    xmpp_stanza_t* disco =
        xmpp_stanza_get_child_by_name_and_ns(stanza, "query", "http://jabber.org/protocol/disco#info");
    xmpp_stanza_t* ping = xmpp_stanza_get_child_by_name_and_ns(stanza, "ping", "urn:xmpp:ping");
    if (disco != nullptr) {
      xmpp_stanza_set_type(reply, "result");
      xmpp_stanza_t* query = xmpp_stanza_new(ctx);
      xmpp_stanza_set_name(query, "query");
      xmpp_stanza_set_ns(query, "http://jabber.org/protocol/disco#info");
      xmpp_stanza_t* identity = xmpp_stanza_new(ctx);
      xmpp_stanza_set_name(identity, "identity");
      xmpp_stanza_set_attribute(identity, "category", "client");
      xmpp_stanza_set_attribute(identity, "type", "bot");
      xmpp_stanza_set_attribute(identity, "name", "HySeLAM map");
      xmpp_stanza_add_child(query, identity);
      xmpp_stanza_release(identity);
      for (const char* var : {"http://jabber.org/protocol/disco#info", "urn:xmpp:ping"}) {
        xmpp_stanza_t* feature = xmpp_stanza_new(ctx);
        xmpp_stanza_set_name(feature, "feature");
        xmpp_stanza_set_attribute(feature, "var", var);
        xmpp_stanza_add_child(query, feature);
        xmpp_stanza_release(feature);
      }
      xmpp_stanza_add_child(reply, query);
      xmpp_stanza_release(query);
    } else if (ping != nullptr) {
      xmpp_stanza_set_type(reply, "result");
    } else {
      // <error type="cancel"><service-unavailable .../></error>
      xmpp_stanza_set_type(reply, "error");
      xmpp_stanza_t* error = xmpp_stanza_new(ctx);
      xmpp_stanza_set_name(error, "error");
      xmpp_stanza_set_type(error, "cancel");
      xmpp_stanza_t* condition = xmpp_stanza_new(ctx);
      xmpp_stanza_set_name(condition, "service-unavailable");
      xmpp_stanza_set_ns(condition, "urn:ietf:params:xml:ns:xmpp-stanzas");
      xmpp_stanza_add_child(error, condition);
      xmpp_stanza_release(condition);
      xmpp_stanza_add_child(reply, error);
      xmpp_stanza_release(error);
    }
    xmpp_send(conn, reply);
    xmpp_stanza_release(reply);
  }

  static int MessageHandler(xmpp_conn_t*, xmpp_stanza_t* stanza, void* data) {
    static_cast<State*>(data)->OnMessage(stanza);
    return 1;
  }
  static int PresenceHandler(xmpp_conn_t*, xmpp_stanza_t* stanza, void* data) {
    static_cast<State*>(data)->OnPresence(stanza);
    return 1;
  }
  static int IqHandler(xmpp_conn_t*, xmpp_stanza_t* stanza, void* data) {
    static_cast<State*>(data)->OnIq(stanza);
    return 1;
  }
  static void ConnectionHandler(xmpp_conn_t* conn, xmpp_conn_event_t event, int error,
                                xmpp_stream_error_t*, void* data) {
    State* self = static_cast<State*>(data);
    if (event == XMPP_CONN_CONNECT) {
      self->connected = true;
      xmpp_handler_add(conn, MessageHandler, nullptr, "message", nullptr, self);
      xmpp_handler_add(conn, PresenceHandler, nullptr, "presence", nullptr, self);
      xmpp_handler_add(conn, IqHandler, nullptr, "iq", nullptr, self);
      xmpp_id_handler_add(conn, PingAnswered, "hyselam-ping", self);
      xmpp_stanza_t* presence = xmpp_presence_new(self->ctx);
      xmpp_send(conn, presence);  // online
      xmpp_stanza_release(presence);
      Log("connected as " + self->config.jid());
    } else {
      if (self->connected) Log("disconnected");
      else Log("cannot connect (error " + std::to_string(error) + ")");
      self->connected = false;
      self->connection_ended = true;
    }
  }
};

absl::StatusOr<std::unique_ptr<Bridge>> Bridge::Create(const config::XmppBridgeConfig& config) {
  if (config.jid().empty() || config.jid().find('@') == std::string::npos) {
    return absl::InvalidArgumentError("the config needs the bot's jid (\"bot@example.org\")");
  }
  std::unique_ptr<Bridge> bridge(new Bridge());
  bridge->state_ = std::make_unique<State>();
  State& s = *bridge->state_;
  s.config = config;
  if (!ReadFirstLine(config.password_file(), &s.password) || s.password.empty()) {
    return absl::InvalidArgumentError("cannot read the password from password_file '" +
                                      config.password_file() + "'");
  }
  if (!config.server_token_file().empty() && !ReadFirstLine(config.server_token_file(), &s.token)) {
    return absl::InvalidArgumentError("cannot read server_token_file '" +
                                      config.server_token_file() + "'");
  }
  if (config.tls() != "required" && config.tls() != "optional" && config.tls() != "trust") {
    return absl::InvalidArgumentError("tls is \"required\", \"optional\" or \"trust\", not '" +
                                      config.tls() + "'");
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!config.server_tls_root().empty()) {
    grpc::SslCredentialsOptions options;
    std::ifstream in(config.server_tls_root());
    if (!in) return absl::InvalidArgumentError("cannot read server_tls_root " + config.server_tls_root());
    std::stringstream pem;
    pem << in.rdbuf();
    options.pem_root_certs = pem.str();
    credentials = grpc::SslCredentials(options);
  }
  s.channel = grpc::CreateChannel(config.server(), credentials);
  s.conversation = v1::ConversationService::NewStub(s.channel);
  s.places = v1::PlaceService::NewStub(s.channel);
  s.robots = v1::RobotService::NewStub(s.channel);
  s.maps = v1::MapService::NewStub(s.channel);
  for (int i = 0; i < std::max(1, config.workers()); ++i) {
    s.workers.push_back(std::make_unique<State::Worker>());
  }
  for (auto& worker : s.workers) {
    State::Worker* w = worker.get();
    w->thread = std::thread([&s, w] {
      while (true) {
        Incoming in;
        {
          std::unique_lock<std::mutex> lock(w->mutex);
          w->wake.wait(lock, [&] { return s.stopping || !w->queue.empty(); });
          if (w->queue.empty()) return;  // stopping, nothing left
          in = std::move(w->queue.front());
          w->queue.pop_front();
        }
        s.Handle(in);
      }
    });
  }
  return bridge;
}

void Bridge::Run() {
  State& s = *state_;
  xmpp_initialize();
  s.ctx = xmpp_ctx_new(nullptr, nullptr);
  double backoff = 1;
  while (!s.stopping) {
    s.conn = xmpp_conn_new(s.ctx);
    long flags = 0;
    if (s.config.tls() == "required") flags |= XMPP_CONN_FLAG_MANDATORY_TLS;
    if (s.config.tls() == "trust") flags |= XMPP_CONN_FLAG_MANDATORY_TLS | XMPP_CONN_FLAG_TRUST_TLS;
    xmpp_conn_set_flags(s.conn, flags);
    xmpp_conn_set_jid(s.conn, s.config.jid().c_str());
    xmpp_conn_set_pass(s.conn, s.password.c_str());
    xmpp_conn_set_sockopt_callback(s.conn, SocketOptions);
    s.connected = false;
    s.connection_ended = false;
    const char* host = s.config.xmpp_host().empty() ? nullptr : s.config.xmpp_host().c_str();
    if (xmpp_connect_client(s.conn, host, static_cast<unsigned short>(s.config.xmpp_port()),
                            State::ConnectionHandler, &s) != XMPP_EOK) {
      s.connection_ended = true;
    }
    double last_ping = Now();
    while (!s.stopping && !s.connection_ended) {
      // Short: replies the workers queued go out within a few ms.
      xmpp_run_once(s.ctx, 5);
      if (s.connected && xmpp_conn_is_disconnected(s.conn)) s.connection_ended = true;
      if (s.connected) {
        s.FlushOutbox();
        backoff = 1;
        // A server that went away without closing the stream shows up
        // here: no answer to a ping within kPingTimeout seconds.
        const double now = Now();
        if (s.ping_sent_at > 0 && now - s.ping_sent_at > State::kPingTimeout) {
          Log("the XMPP server does not answer pings");
          s.connection_ended = true;
        } else if (s.ping_sent_at == 0 && now - last_ping > State::kPingEvery) {
          s.SendPing();
          last_ping = now;
        }
      }
    }
    s.ping_sent_at = 0;
    if (s.connected) {
      s.FlushOutbox();
      xmpp_disconnect(s.conn);
      for (int i = 0; i < 50 && !s.connection_ended; ++i) xmpp_run_once(s.ctx, 20);
    }
    xmpp_conn_release(s.conn);
    s.conn = nullptr;
    if (s.stopping) break;
    Log("reconnecting in " + std::to_string(static_cast<int>(backoff)) + " s");
    for (double waited = 0; waited < backoff && !s.stopping; waited += 0.1) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    backoff = std::min(30.0, backoff * 2);
  }
  xmpp_ctx_free(s.ctx);
  s.ctx = nullptr;
  xmpp_shutdown();
}

void Bridge::Stop() { state_->stopping = true; }

Bridge::~Bridge() {
  State& s = *state_;
  s.stopping = true;
  for (auto& worker : s.workers) {
    worker->wake.notify_all();
    if (worker->thread.joinable()) worker->thread.join();
  }
  {
    std::lock_guard<std::mutex> lock(s.watch_mutex);
    for (grpc::ClientContext* call : s.live_calls) call->TryCancel();
  }
  std::map<std::string, std::thread> watchers;
  {
    std::lock_guard<std::mutex> lock(s.watch_mutex);
    watchers.swap(s.watchers);
  }
  for (auto& [map, thread] : watchers) {
    if (thread.joinable()) thread.join();
  }
}

}  // namespace hyselam::xmpp
