// Running the real binaries from tests: the CLI as a command, the daemon as
// a background process on 127.0.0.1:0.
#ifndef HYSELAM_TESTS_TESTING_PROCESS_H_
#define HYSELAM_TESTS_TESTING_PROCESS_H_

#include <sys/types.h>

#include <string>
#include <vector>

namespace hyselam::testing {

struct RunResult {
  int exit_code = -1;  // 128 + signal when killed
  std::string out;
  std::string err;
};

// Runs argv[0] with the arguments, waits, and returns its exit code and
// output. Gives up (killing it) after `timeout_seconds`.
RunResult Run(const std::vector<std::string>& argv, double timeout_seconds = 120);

// The paths of the built binaries (set by CMake). HYSELAM_DAEMON_BIN and
// HYSELAM_CLI_BIN override them, so a benchmark can run an earlier build's
// binaries as a baseline in the same run.
std::string DaemonPath();
std::string CliPath();

// A hyselamd started on 127.0.0.1:0 with a given database.
class Daemon {
 public:
  // REQUIRES: `work_dir` exists. Starts hyselamd and waits until it serves.
  Daemon(const std::string& db_path, const std::string& work_dir,
         std::vector<std::string> extra_args = {});
  ~Daemon();

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  bool running() const { return pid_ > 0; }
  // Sends SIGTERM and returns the exit code.
  int Stop();
  // Sends `signal` (SIGHUP: reload the tokens) and returns at once.
  void Signal(int signal) const;
  // The daemon's stderr so far.
  std::string Log() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string log_path_;
};

// Runs the CLI against a daemon: hyselam --server ADDR args...
RunResult Cli(const Daemon& daemon, const std::vector<std::string>& args);

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_PROCESS_H_
