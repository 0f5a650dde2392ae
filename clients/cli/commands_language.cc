// parse (offline), tell and ask (through the server).

#include <iostream>

#include "clients/cli/cli.h"
#include "google/protobuf/text_format.h"
#include "server/common/text.h"
#include "server/language/parser.h"

namespace hyselam::cli {
namespace {

int Parse(Cli& cli, const Args& args) {
  const std::string& text = args.positional[0];
  absl::Status valid = ValidateText(text, "the text");
  if (!valid.ok()) return cli.Fail(std::string(valid.message()));
  v1::ParseResult result = language::Parse(text);
  if (cli.json() || args.Flag("json")) {
    cli.PrintJson(result);
  } else {
    std::string out;
    google::protobuf::TextFormat::PrintToString(result, &out);
    std::cout << out;
  }
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"parse", "TEXT [--json]", "show how a message is understood (offline)", 1, 1,
                     {}, {"json"}, Parse, true}),
};

}  // namespace
}  // namespace hyselam::cli
