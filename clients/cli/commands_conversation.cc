// tell, ask, merge undo, descriptions: talking to the server in English.

#include <iostream>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "clients/cli/cli.h"
#include "hyselam/v1/conversation_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

const char* EffectKind(v1::Effect::Kind kind) {
  switch (kind) {
    case v1::Effect::KIND_STORED: return "stored";
    case v1::Effect::KIND_PENDING: return "pending";
    case v1::Effect::KIND_CONFLICT: return "conflict";
    case v1::Effect::KIND_ANSWER: return "answer";
    case v1::Effect::KIND_NOTE: return "note";
    default: return "effect";
  }
}

// TEXT may come in several words: `hyselam tell MAP you are in the corridor`.
std::string JoinedText(const Args& args) {
  return absl::StrJoin(args.positional.begin() + 1, args.positional.end(), " ");
}

// Tell and ask are the same call; tell also lists what it changed.
int Converse(Cli& cli, const Args& args, bool verbose) {
  v1::ConverseRequest request;
  request.set_map(args.positional[0]);
  request.set_text(JoinedText(args));
  if (auto robot = args.Option("robot")) request.set_robot(*robot);
  if (auto user = args.Option("user")) request.set_user(*user);
  auto stub = v1::ConversationService::NewStub(cli.channel());
  v1::ConverseResponse response;
  // A large floor's merge is bounded by the server's budget; be generous.
  grpc::Status status = stub->Converse(cli.Context(120).get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  std::cout << response.reply() << "\n";
  if (!verbose) return kOk;
  if (response.has_merge() && response.merge().version() > 0) {
    const v1::MergeReport& merge = response.merge();
    std::cout << absl::StrFormat("  merge: version %d, fitness %.3f%s, %.1f ms\n",
                                 merge.version(), merge.fitness(),
                                 merge.proven_optimal() ? " (proven optimal)" : "",
                                 merge.seconds() * 1000);
    for (const v1::MergeMatch& match : merge.matches()) {
      std::cout << absl::StrFormat(
          "    %-24s -> %s (confidence %.2f)\n", match.human_place(),
          match.place_ids().empty() ? "nothing" : absl::StrJoin(match.place_ids(), ", "),
          match.confidence());
    }
  }
  for (const v1::Effect& effect : response.effects()) {
    if (effect.place_ids().empty() && effect.object_ids().empty()) continue;
    std::vector<std::string> ids(effect.place_ids().begin(), effect.place_ids().end());
    ids.insert(ids.end(), effect.object_ids().begin(), effect.object_ids().end());
    std::cout << "  " << EffectKind(effect.kind()) << ": " << absl::StrJoin(ids, " ") << "\n";
  }
  std::cout << "  map version " << response.map_version() << "\n";
  return kOk;
}

int Tell(Cli& cli, const Args& args) { return Converse(cli, args, /*verbose=*/true); }
int Ask(Cli& cli, const Args& args) { return Converse(cli, args, /*verbose=*/false); }

int MergeUndo(Cli& cli, const Args& args) {
  v1::UndoMergeRequest request;
  request.set_map(args.positional[0]);
  double version = 0;
  if (!ParseDouble(args.positional[1], "VERSION", &version) || version < 1 ||
      version != static_cast<int64_t>(version)) {
    std::cerr << "VERSION must be a map version (a positive whole number)\n";
    return kUsage;
  }
  request.set_version(static_cast<int64_t>(version));
  auto stub = v1::ConversationService::NewStub(cli.channel());
  v1::UndoMergeResponse response;
  grpc::Status status = stub->UndoMerge(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    std::cout << "undid the merge of version " << request.version() << ": map version "
              << response.version() << ", " << response.places_restored_size()
              << " place(s) restored\n";
  }
  return kOk;
}

int Descriptions(Cli& cli, const Args& args) {
  v1::ListDescriptionsRequest request;
  request.set_map(args.positional[0]);
  auto stub = v1::ConversationService::NewStub(cli.channel());
  v1::ListDescriptionsResponse response;
  grpc::Status status = stub->ListDescriptions(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  if (response.descriptions().empty()) std::cout << "nothing told on this map yet\n";
  for (const v1::StoredDescription& told : response.descriptions()) {
    std::cout << told.id() << "  " << told.status();
    if (told.merge().version() > 0) std::cout << " (version " << told.merge().version() << ")";
    if (!told.speaker().empty()) std::cout << "  by " << told.speaker();
    std::cout << "\n  \"" << told.text() << "\"\n";
    if (!told.reason().empty()) std::cout << "  " << told.reason() << "\n";
  }
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"tell", "MAP [--robot ROBOT] [--user NAME] TEXT",
                     "tell the server something in English (descriptions, names, objects)", 2,
                     -1, {"robot", "user"}, {}, Tell}),
    RegisterCommand({"ask", "MAP [--robot ROBOT] [--user NAME] TEXT",
                     "ask the server a question in English", 2, -1, {"robot", "user"}, {}, Ask}),
    RegisterCommand({"merge undo", "MAP VERSION", "undo the merge that created VERSION", 2, 2,
                     {}, {}, MergeUndo}),
    RegisterCommand({"descriptions", "MAP", "what was told on a map and what became of it", 1,
                     1, {}, {}, Descriptions}),
};

}  // namespace
}  // namespace hyselam::cli
