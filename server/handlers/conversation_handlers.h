// Handlers of ConversationService: one function per RPC.
#ifndef HYSELAM_SERVER_HANDLERS_CONVERSATION_HANDLERS_H_
#define HYSELAM_SERVER_HANDLERS_CONVERSATION_HANDLERS_H_

#include "absl/status/statusor.h"
#include "hyselam/v1/conversation_service.pb.h"
#include "server/core/server_context.h"

namespace hyselam::handlers {

using core::ServerContext;

absl::StatusOr<v1::ParseResponse> HandleParse(ServerContext&, const v1::ParseRequest&);
// Acts on a message in this order: place descriptions, namings (and the
// virtual places and glass walls of PlaceMan), object facts, confirmations,
// then questions and missions. Every effect is committed before it returns.
absl::StatusOr<v1::ConverseResponse> HandleConverse(ServerContext&, const v1::ConverseRequest&);
absl::StatusOr<v1::UndoMergeResponse> HandleUndoMerge(ServerContext&,
                                                      const v1::UndoMergeRequest&);
absl::StatusOr<v1::ListDescriptionsResponse> HandleListDescriptions(
    ServerContext&, const v1::ListDescriptionsRequest&);

}  // namespace hyselam::handlers

#endif  // HYSELAM_SERVER_HANDLERS_CONVERSATION_HANDLERS_H_
