#include "server/handlers/conversation_handlers.h"

#include <algorithm>
#include <chrono>

#include "absl/strings/ascii.h"
#include "absl/strings/str_format.h"
#include "server/common/status_macros.h"
#include "server/common/text.h"
#include "server/conversation/conversation.h"
#include "server/handlers/map_handlers.h"
#include "server/language/parser.h"

namespace hyselam::handlers {
namespace {

// Counts the time since `start` as `stage`, when the server counts.
void RecordStage(const ServerContext& context, core::Stage stage,
                 std::chrono::steady_clock::time_point start) {
  if (context.metrics != nullptr) context.metrics->RecordStageSince(stage, start);
}

absl::Status CheckText(const ServerContext& context, const std::string& text) {
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return absl::ascii_isspace(static_cast<unsigned char>(c)); })) {
    return absl::InvalidArgumentError("the text is empty");
  }
  const int64_t limit = context.config.limits().max_text_bytes();
  if (static_cast<int64_t>(text.size()) > limit) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "the text is %d bytes; messages are limited to %d bytes", text.size(), limit));
  }
  return ValidateText(text, "the text");
}

// The conversation's view of one map, over the registries.
class RegistryMap : public conversation::MapAccess, public conversation::DescriptionLog {
 public:
  RegistryMap(ServerContext& context, std::string map_id)
      : context_(context), map_id_(std::move(map_id)) {}

  absl::StatusOr<conversation::SnapshotPtr> Commit(
      const conversation::Mutation& mutation) override {
    return context_.maps->Mutate(map_id_, mutation);
  }
  absl::StatusOr<conversation::SnapshotPtr> Current() const override {
    return context_.maps->Get(map_id_);
  }
  absl::StatusOr<std::vector<storage::ChangeRecord>> History(int64_t after_version,
                                                             int limit) const override {
    return context_.maps->History(map_id_, after_version, limit);
  }
  absl::StatusOr<gr2to::DecodedGridmap> Gridmap(const map::MapSnapshot& snapshot) const override {
    return LoadStoredGridmap(context_, snapshot);
  }
  absl::StatusOr<std::vector<v1::StoredDescription>> List() const override {
    return context_.maps->ListDescriptions(map_id_);
  }
  absl::Status Put(const v1::StoredDescription& told) override {
    return context_.maps->PutDescription(map_id_, told);
  }

 private:
  ServerContext& context_;
  const std::string map_id_;
};

class RegistryWords : public conversation::ObjectWords {
 public:
  explicit RegistryWords(core::ObjectDictionary* dictionary) : dictionary_(dictionary) {}
  std::shared_ptr<const objects::Dictionary> Current() override { return dictionary_->Current(); }
  absl::Status Learn(const v1::GenericObject& entry) override { return dictionary_->Put(entry); }

 private:
  core::ObjectDictionary* const dictionary_;
};

}  // namespace

absl::StatusOr<v1::ParseResponse> HandleParse(ServerContext& context,
                                              const v1::ParseRequest& request) {
  RETURN_IF_ERROR(CheckText(context, request.text()));
  v1::ParseResponse response;
  const auto start = std::chrono::steady_clock::now();
  *response.mutable_result() = language::Parse(request.text());
  RecordStage(context, core::Stage::kParse, start);
  return response;
}

absl::StatusOr<v1::ConverseResponse> HandleConverse(ServerContext& context,
                                                    const v1::ConverseRequest& request) {
  RETURN_IF_ERROR(CheckText(context, request.text()));
  if (request.map().empty()) return absl::InvalidArgumentError("no map given");
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  conversation::Speaker speaker;
  if (!request.robot().empty()) {
    ASSIGN_OR_RETURN(v1::Robot robot, context.robots->Resolve(request.robot()));
    speaker.robot_id = robot.id();
    speaker.robot_name = robot.name();
    speaker.pose = context.robots->LastPose(robot.id(), *snapshot);
  }
  if (!request.user().empty()) RETURN_IF_ERROR(ValidateName(request.user(), "the user"));
  speaker.who = !request.user().empty() ? request.user() : speaker.robot_name;

  const std::string map_id = snapshot->id();
  RegistryMap map_access(context, map_id);
  RegistryWords words(context.dictionary);
  conversation::ConversationParts parts;
  parts.map = &map_access;
  parts.descriptions = &map_access;
  parts.dictionary = &words;
  parts.robots = [&context, &map_id] {
    std::vector<conversation::RobotOnMap> robots;
    for (const v1::RobotState& state : context.robots->List(map_id)) {
      for (const v1::RobotPose& pose : state.poses()) {
        if (pose.map_id() == map_id) {
          robots.push_back({state.robot().id(), state.robot().name(), pose});
        }
      }
    }
    return robots;
  };
  parts.merge_options = context.config.merge();
  parts.parse_timer = [&context](std::chrono::steady_clock::time_point start) {
    RecordStage(context, core::Stage::kParse, start);
  };
  parts.merge_timer = [&context](std::chrono::steady_clock::time_point start) {
    RecordStage(context, core::Stage::kMerge, start);
  };
  return conversation::Converse(parts, std::move(snapshot), speaker, request.text());
}

absl::StatusOr<v1::UndoMergeResponse> HandleUndoMerge(ServerContext& context,
                                                      const v1::UndoMergeRequest& request) {
  if (request.map().empty()) return absl::InvalidArgumentError("no map given");
  ASSIGN_OR_RETURN(core::SnapshotPtr snapshot, context.maps->Get(request.map()));
  RegistryMap map_access(context, snapshot->id());
  return conversation::UndoMerge(map_access, map_access, request.version());
}

absl::StatusOr<v1::ListDescriptionsResponse> HandleListDescriptions(
    ServerContext& context, const v1::ListDescriptionsRequest& request) {
  ASSIGN_OR_RETURN(std::vector<v1::StoredDescription> told,
                   context.maps->ListDescriptions(request.map()));
  v1::ListDescriptionsResponse response;
  for (v1::StoredDescription& description : told) {
    *response.add_descriptions() = std::move(description);
  }
  return response;
}

}  // namespace hyselam::handlers
