// hyselam: the command-line client of the HySeLAM server.
//
//   hyselam [--server ADDR] [--json] COMMAND ...
//
// The global options may come anywhere; negative numbers are arguments.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "clients/cli/cli.h"

namespace hyselam::cli {
namespace {

void PrintUsage() {
  std::cerr
      << "usage: hyselam [--server ADDR] [--token T | --token-file F] "
         "[--tls-root F]\n"
         "               [--json] COMMAND ...\n\n"
         "  --server ADDR  the server (default HYSELAM_SERVER, or "
         "127.0.0.1:50051)\n"
         "  --token T      the token to call with (or HYSELAM_TOKEN)\n"
         "  --token-file F read the token from this file (its first line)\n"
         "  --tls-root F   use TLS, trusting the CA certificate in this PEM "
         "file\n"
         "  --json         print the response as one JSON "
         "document\n\ncommands:\n";
  for (const Command& command : Registry()) {
    std::fprintf(stderr, "  %-22s %s\n", command.path.c_str(),
                 command.help.c_str());
  }
  std::cerr << "\n'hyselam COMMAND --help' shows a command's arguments; "
               "docs/cli.md has "
               "examples.\n";
}

void PrintCommandUsage(const Command& command) {
  std::cerr << "usage: hyselam " << command.path << " " << command.usage
            << "\n  " << command.help << "\n";
}

#ifdef HYSELAM_OFFLINE_ONLY
int ExecClient(char** argv) {
  std::string self = "/proc/self/exe";
  char path[4096];
  const ssize_t n = readlink(self.c_str(), path, sizeof(path) - 1);
  std::string dir =
      n > 0 ? std::string(path, static_cast<size_t>(n)) : std::string(argv[0]);
  dir = dir.substr(0, dir.find_last_of('/') + 1);
  const std::string client = dir + "hyselam-client";
  execv(client.c_str(), argv);
  std::cerr << "error: cannot run " << client << "\n";
  return kUsage;
}
#endif

bool IsOption(const std::string& token) {
  return token.size() > 2 && token[0] == '-' && token[1] == '-';
}

int Main(int argc, char** argv) {
  Connection connection;
  std::string token_file;
  if (const char* from_environment = std::getenv("HYSELAM_TOKEN")) {
    connection.token = from_environment;
  }
  if (const char* from_environment = std::getenv("HYSELAM_SERVER")) {
    connection.server = from_environment;
  }
  bool json = false, help = false;
  std::vector<std::string> tokens;
  // The options before the command: "--name VALUE" or "--name=VALUE".
  const std::vector<std::pair<std::string, std::string*>> global = {
      {"server", &connection.server},
      {"token", &connection.token},
      {"token-file", &token_file},
      {"tls-root", &connection.tls_root}};
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token == "--") {
      // Everything after "--" is the command's, even "--help" or "--json".
      for (; i < argc; ++i) tokens.push_back(argv[i]);
      break;
    }
    bool taken = false;
    for (const auto& [name, target] : global) {
      if (token == "--" + name) {
        if (i + 1 >= argc) {
          std::cerr << "error: --" << name << " needs a value\n";
          return kUsage;
        }
        *target = argv[++i];
        taken = true;
      } else if (token.rfind("--" + name + "=", 0) == 0) {
        *target = token.substr(name.size() + 3);
        taken = true;
      }
    }
    if (taken) continue;
    if (token == "--json") {
      json = true;
    } else if (token == "--help" || token == "-h") {
      help = true;
    } else {
      tokens.push_back(token);
    }
  }
  // The longest command path made of the leading words.
  const Command* command = nullptr;
  size_t words = 0;
  for (const Command& candidate : Registry()) {
    std::vector<std::string> path;
    for (size_t start = 0, end; start <= candidate.path.size();
         start = end + 1) {
      end = candidate.path.find(' ', start);
      if (end == std::string::npos) end = candidate.path.size();
      path.push_back(candidate.path.substr(start, end - start));
    }
    if (path.size() > tokens.size() || path.size() <= words) continue;
    bool match = true;
    for (size_t k = 0; k < path.size(); ++k) match &= tokens[k] == path[k];
    if (match) {
      command = &candidate;
      words = path.size();
    }
  }
  if (command == nullptr || (help && command == nullptr)) {
#ifdef HYSELAM_OFFLINE_ONLY
    // Not an offline command (or a request for the whole help): the client
    // beside this binary has them all.
    return ExecClient(argv);
#endif
    if (!tokens.empty() && !help)
      std::cerr << "error: unknown command '" << tokens[0] << "'\n";
    PrintUsage();
    return tokens.empty() && help ? kOk : kUsage;
  }
  if (help) {
    PrintCommandUsage(*command);
    return kOk;
  }
  Args args;
  const std::set<std::string> values(command->value_options.begin(),
                                     command->value_options.end());
  const std::set<std::string> flags(command->flag_options.begin(),
                                    command->flag_options.end());
  for (size_t i = words; i < tokens.size(); ++i) {
    const std::string& token = tokens[i];
    if (token == "--") {
      for (++i; i < tokens.size(); ++i) args.positional.push_back(tokens[i]);
      break;
    }
    if (!IsOption(token)) {
      args.positional.push_back(token);
      continue;
    }
    std::string name = token.substr(2), value;
    const size_t equals = name.find('=');
    const bool inline_value = equals != std::string::npos;
    if (inline_value) {
      value = name.substr(equals + 1);
      name = name.substr(0, equals);
    }
    if (flags.count(name) > 0 && !inline_value) {
      args.flags[name] = true;
    } else if (values.count(name) > 0) {
      if (!inline_value) {
        if (i + 1 >= tokens.size()) {
          std::cerr << "error: --" << name << " needs a value\n";
          return kUsage;
        }
        value = tokens[++i];
      }
      args.options[name].push_back(value);
    } else {
      std::cerr << "error: unknown option --" << name << " for '"
                << command->path << "'\n";
      PrintCommandUsage(*command);
      return kUsage;
    }
  }
  args.flags["json"] = json;
  const int count = static_cast<int>(args.positional.size());
  if (count < command->min_positional ||
      (command->max_positional >= 0 && count > command->max_positional)) {
    std::cerr << "error: wrong number of arguments for '" << command->path
              << "'\n";
    PrintCommandUsage(*command);
    return kUsage;
  }
  if (!token_file.empty()) {
    std::string contents;
    if (!ReadFile(token_file, &contents)) {
      std::cerr << "error: cannot read the token file " << token_file << "\n";
      return kUsage;
    }
    connection.token = contents.substr(0, contents.find_first_of("\r\n"));
  }
  Cli cli(connection, json);
  return command->run(cli, args);
}

}  // namespace
}  // namespace hyselam::cli

int main(int argc, char** argv) { return hyselam::cli::Main(argc, argv); }
