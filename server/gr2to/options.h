// Gr2To's options with their documented defaults filled in.
#ifndef HYSELAM_SERVER_GR2TO_OPTIONS_H_
#define HYSELAM_SERVER_GR2TO_OPTIONS_H_

#include "absl/status/status.h"
#include "hyselam/config/options.pb.h"

namespace hyselam::gr2to {

// Every unset (zero) field replaced by its default (see options.proto).
config::Gr2ToOptions WithDefaults(config::Gr2ToOptions options);

// INVALID_ARGUMENT naming the field for a value that is not finite or out
// of its range (a door wider than 20 m, an area above 10,000 m2, p_max
// above p_min...): the engine computes cell counts from them.
// REQUIRES: `options` has its defaults (WithDefaults).
absl::Status ValidateOptions(const config::Gr2ToOptions& options);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_OPTIONS_H_
