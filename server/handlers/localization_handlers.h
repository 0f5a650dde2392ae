// Handlers of LocalizationService (SeLoViS): one function per RPC.
//
// Error codes: NOT_FOUND for an unknown map or robot; INVALID_ARGUMENT for
// bytes that are not a PNG or JPEG image, a zero-sized image, an image over
// localization.max_pixels, or a non-finite pose; FAILED_PRECONDITION for a
// signature whose pose is in no place, for training a map without two
// places of enough signatures, and for classifying on a map that has no
// trained classifier (the message says to run `hyselam train MAP`).
#ifndef HYSELAM_SERVER_HANDLERS_LOCALIZATION_HANDLERS_H_
#define HYSELAM_SERVER_HANDLERS_LOCALIZATION_HANDLERS_H_

#include <functional>

#include "absl/status/statusor.h"
#include "hyselam/v1/localization_service.pb.h"
#include "server/core/server_context.h"

namespace hyselam::handlers {

using core::ServerContext;

// Stores the image's descriptor (and the image itself when keep_image) on
// the place the pose is in. The response's signature has no image bytes.
absl::StatusOr<v1::AddSignatureResponse> HandleAddSignature(
    ServerContext& context, const v1::AddSignatureRequest& request);

using TrainProgressFn = std::function<void(const v1::TrainProgress&)>;

// Trains the map's classifier on its stored signatures, stores it and makes
// it the one Classify uses. Places with too few signatures are left out and
// listed in the result. Reports progress through `progress`.
absl::StatusOr<v1::ClassifierInfo> HandleTrain(ServerContext& context,
                                               const v1::TrainRequest& request,
                                               const TrainProgressFn& progress);

// The places ranked by probability; with a robot, one step of its filter.
absl::StatusOr<v1::ClassifyResponse> HandleClassify(
    ServerContext& context, const v1::ClassifyRequest& request);

// NOT_FOUND when the map has no trained classifier.
absl::StatusOr<v1::GetClassifierResponse> HandleGetClassifier(
    ServerContext& context, const v1::GetClassifierRequest& request);

}  // namespace hyselam::handlers

#endif  // HYSELAM_SERVER_HANDLERS_LOCALIZATION_HANDLERS_H_
