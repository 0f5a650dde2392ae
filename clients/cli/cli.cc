#include "clients/cli/cli.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "google/protobuf/util/json_util.h"

namespace hyselam::cli {

std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}

bool Args::Flag(const std::string& name) const {
  auto it = flags.find(name);
  return it != flags.end() && it->second;
}

std::optional<std::string> Args::Option(const std::string& name) const {
  auto it = options.find(name);
  if (it == options.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::All(const std::string& name) const {
  auto it = options.find(name);
  return it == options.end() ? std::vector<std::string>{} : it->second;
}

void Cli::PrintJson(const google::protobuf::Message& message) const {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  std::cout << out;
  if (out.empty() || out.back() != '\n') std::cout << '\n';
}

int Cli::Fail(const std::string& message) const {
  std::cerr << "error: " << message << "\n";
  return kFailed;
}

bool ParseDouble(const std::string& text, const char* what, double* value) {
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE) {
    std::cerr << "error: " << what << " must be a number, not '" << text << "'\n";
    return false;
  }
  return true;
}

bool ParsePoint(const std::string& text, const char* what, double* x, double* y) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) {
    std::cerr << "error: " << what << " must be X,Y, not '" << text << "'\n";
    return false;
  }
  return ParseDouble(text.substr(0, comma), what, x) &&
         ParseDouble(text.substr(comma + 1), what, y);
}

bool ReadFile(const std::string& path, std::string* contents) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "error: cannot read " << path << "\n";
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  *contents = buffer.str();
  return true;
}

bool WriteFile(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out || !out.write(contents.data(), static_cast<std::streamsize>(contents.size()))) {
    std::cerr << "error: cannot write " << path << "\n";
    return false;
  }
  return true;
}

ProgressBar::ProgressBar() : tty_(isatty(STDERR_FILENO) == 1) {}
ProgressBar::~ProgressBar() { Done(); }

void ProgressBar::Update(const std::string& stage, double percent) {
  percent = std::max(0.0, std::min(100.0, percent));
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(std::lround(percent / 100 * kWidth));
    std::fprintf(stderr, "\r[%s%s] %3.0f%% %-12s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), percent, stage.c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else if (stage != last_stage_) {
    std::fprintf(stderr, "%3.0f%% %s\n", percent, stage.c_str());
  }
  last_stage_ = stage;
}

void ProgressBar::Done() {
  if (tty_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace hyselam::cli
