// watch: the change stream of a map, one line per event.

#include <iostream>

#include "absl/strings/str_format.h"
#include "clients/cli/cli.h"
#include "clients/cli/format.h"
#include "google/protobuf/util/json_util.h"
#include "hyselam/v1/map_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

std::string EventLine(const v1::WatchResponse& event) {
  switch (event.event_case()) {
    case v1::WatchResponse::kSnapshot: {
      const v1::MapSnapshot& s = event.snapshot();
      return absl::StrFormat("v%d snapshot: %d places, %d connections, %d objects",
                             s.info().version(), s.places_size(), s.connections_size(),
                             s.objects_size());
    }
    case v1::WatchResponse::kDelta: {
      const v1::MapDelta& d = event.delta();
      std::string line = absl::StrFormat("v%d %s:", d.version(), d.cause().empty() ? "change" : d.cause());
      auto part = [&](int n, const char* what) {
        if (n > 0) line += absl::StrFormat(" %d %s", n, what);
      };
      part(d.places_changed_size(), "places changed");
      part(d.places_removed_size(), "places removed");
      part(d.connections_changed_size(), "connections changed");
      part(d.connections_removed_size(), "connections removed");
      part(d.objects_changed_size(), "objects changed");
      part(d.objects_removed_size(), "objects removed");
      for (const v1::Place& place : d.places_changed()) {
        line += "\n    " + PlaceLine(place);
      }
      return line;
    }
    case v1::WatchResponse::kPose:
      return "pose " + PoseLine(event.pose());
    case v1::WatchResponse::kAskForName: {
      const v1::AskForName& ask = event.ask_for_name();
      if (ask.cancelled()) {
        return absl::StrFormat("ask-for-name %s withdrawn: %s", ask.event_id(), ask.reason());
      }
      return absl::StrFormat("ask-for-name %s: robot %s is in %s, which has no name",
                             ask.event_id(), ask.robot_id(), ask.place_id());
    }
    default:
      return "unknown event";
  }
}

int Watch(Cli& cli, const Args& args) {
  v1::WatchRequest request;
  request.set_map(args.positional[0]);
  double from = 0, count = 0;
  if (auto text = args.Option("from")) {
    if (!ParseDouble(*text, "--from", &from) || from < 0) return kUsage;
  }
  if (auto text = args.Option("count")) {
    if (!ParseDouble(*text, "--count", &count) || count < 0) return kUsage;
  }
  request.set_from_version(static_cast<int64_t>(from));
  request.set_include_poses(args.Flag("poses"));
  auto stub = v1::MapService::NewStub(cli.channel());
  double seconds = 0;  // no deadline: watch until interrupted
  if (auto text = args.Option("seconds")) {
    if (!ParseDouble(*text, "--seconds", &seconds) || seconds <= 0) return kUsage;
  }
  std::unique_ptr<grpc::ClientContext> context = cli.Context(seconds);
  std::unique_ptr<grpc::ClientReader<v1::WatchResponse>> reader =
      stub->Watch(context.get(), request);
  v1::WatchResponse event;
  int64_t seen = 0;
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  while (reader->Read(&event)) {
    if (cli.json()) {
      std::string line;
      (void)google::protobuf::util::MessageToJsonString(event, &line, options);
      std::cout << line << "\n";
    } else {
      std::cout << EventLine(event) << "\n";
    }
    std::cout.flush();
    if (count > 0 && ++seen >= count) {
      context->TryCancel();
      break;
    }
  }
  grpc::Status status = reader->Finish();
  if (count > 0 && seen >= count) return kOk;
  if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED && seconds > 0) return kOk;
  if (!status.ok()) return cli.Fail(status);
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"watch", "MAP [--from VERSION] [--poses] [--count N] [--seconds S]",
                     "stream a map's changes (with --json, one JSON object per line)", 1, 1,
                     {"from", "count", "seconds"}, {"poses"}, Watch}),
};

}  // namespace
}  // namespace hyselam::cli
