// SeLoViS options: LocalizationOptions (options.proto) with their
// documented defaults, and the engine's option structs made from them.
#ifndef HYSELAM_SERVER_LOCALIZATION_OPTIONS_H_
#define HYSELAM_SERVER_LOCALIZATION_OPTIONS_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "hyselam/config/options.pb.h"
#include "server/localization/classifier.h"
#include "server/localization/descriptor.h"
#include "server/localization/place_filter.h"

namespace hyselam::localization {

// Every unset field replaced by its default (see options.proto).
config::LocalizationOptions WithDefaults(config::LocalizationOptions options);

// INVALID_ARGUMENT naming the field for an unknown name or a value out of
// range. REQUIRES: `options` has its defaults (WithDefaults).
absl::StatusOr<DescriptorOptions> DescriptorOptionsFrom(
    const config::LocalizationOptions& options);
absl::StatusOr<TrainOptions> TrainOptionsFrom(
    const config::LocalizationOptions& options);
absl::StatusOr<FilterOptions> FilterOptionsFrom(
    const config::LocalizationOptions& options);
// All three; OK when the daemon can start with these options.
absl::Status ValidateLocalizationOptions(
    const config::LocalizationOptions& options);

// "linear" or "rbf"; INVALID_ARGUMENT otherwise.
absl::StatusOr<Kernel> ParseKernel(absl::string_view name);

}  // namespace hyselam::localization

#endif  // HYSELAM_SERVER_LOCALIZATION_OPTIONS_H_
