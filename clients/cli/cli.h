// The hyselam command-line client: shared parts of its commands.
#ifndef HYSELAM_CLIENTS_CLI_CLI_H_
#define HYSELAM_CLIENTS_CLI_CLI_H_

#include <grpcpp/grpcpp.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "google/protobuf/message.h"

namespace hyselam::cli {

// Exit codes.
inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;  // the server refused, or nothing found
inline constexpr int kUsage = 2;

struct Args {
  std::vector<std::string> positional;
  // Value options by name without the dashes; repeatable ones keep all.
  std::map<std::string, std::vector<std::string>> options;
  std::map<std::string, bool> flags;

  bool Flag(const std::string& name) const;
  std::optional<std::string> Option(const std::string& name) const;
  std::vector<std::string> All(const std::string& name) const;
};

class Cli;
using CommandFn = std::function<int(Cli&, const Args&)>;

struct Command {
  std::string path;   // "map create"
  std::string usage;  // "NAME [--description TEXT]"
  std::string help;   // one line
  int min_positional = 0;
  int max_positional = 0;  // -1: any number
  std::vector<std::string> value_options;
  std::vector<std::string> flag_options;
  CommandFn run;
  bool offline = false;  // needs no server
};

// Every command, registered by the commands_*.cc files.
std::vector<Command>& Registry();
struct RegisterCommand {
  explicit RegisterCommand(Command command) { Registry().push_back(std::move(command)); }
};

// How to reach the server: its address, and when it asks for them a token
// and the CA that signed its TLS certificate.
struct Connection {
  std::string server = "127.0.0.1:50051";
  std::string token;     // sent as "authorization: Bearer TOKEN"
  std::string tls_root;  // PEM file; when set the channel uses TLS
};

class Cli {
 public:
  Cli(Connection connection, bool json) : connection_(std::move(connection)), json_(json) {}

  bool json() const { return json_; }
  std::shared_ptr<grpc::Channel> channel();
  // A client context with a deadline of `seconds` (0: none).
  std::unique_ptr<grpc::ClientContext> Context(double seconds = 30) const;

  // Prints the message as one JSON document (protobuf's JSON mapping, every
  // field shown) on stdout.
  void PrintJson(const google::protobuf::Message& message) const;
  // Prints a failed call's message on stderr; returns kFailed.
  int Fail(const grpc::Status& status) const;
  int Fail(const std::string& message) const;

 private:
  Connection connection_;
  bool json_;
  std::shared_ptr<grpc::Channel> channel_;
};

// Parsing helpers: false (with a message on stderr) when the text is bad.
bool ParseDouble(const std::string& text, const char* what, double* value);
bool ParsePoint(const std::string& text, const char* what, double* x, double* y);
bool ReadFile(const std::string& path, std::string* contents);
bool WriteFile(const std::string& path, const std::string& contents);

// Progress bar on stderr: redrawn in place on a terminal, a line per stage
// otherwise.
class ProgressBar {
 public:
  ProgressBar();
  ~ProgressBar();
  void Update(const std::string& stage, double percent);
  void Done();

 private:
  bool tty_;
  std::string last_stage_;
  bool drawn_ = false;
};

}  // namespace hyselam::cli

#endif  // HYSELAM_CLIENTS_CLI_CLI_H_
