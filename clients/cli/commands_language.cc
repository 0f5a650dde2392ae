// parse (offline), tell and ask (through the server).

#include <iostream>

#include "clients/cli/cli.h"
#include "google/protobuf/text_format.h"
#include "server/common/text.h"
#include "server/language/chunker.h"
#include "server/language/notation.h"
#include "server/language/parser.h"
#include "server/language/tokenizer.h"

namespace hyselam::cli {
namespace {

int Parse(Cli& cli, const Args& args) {
  const std::string& text = args.positional[0];
  absl::Status valid = ValidateText(text, "the text");
  if (!valid.ok()) return cli.Fail(std::string(valid.message()));
  if (args.Flag("chunks")) {
    // The chunker's view: what each stretch of words was taken for, after
    // data (JSON, tables, key = value) was written as sentences.
    const language::Normalized normalized = language::NormalizeNotation(text);
    if (normalized.changed) std::cout << "as sentences: " << normalized.text << "\n";
    std::cout << language::DebugString(
                     language::ChunkTokens(normalized.text, language::Tokenize(normalized.text)))
              << "\n";
  }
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
    RegisterCommand({"parse", "TEXT [--json] [--chunks]",
                     "show how a message is understood (offline); --chunks also shows the "
                     "chunks it was read from",
                     1, 1, {}, {"json", "chunks"}, Parse, true}),
};

}  // namespace
}  // namespace hyselam::cli
