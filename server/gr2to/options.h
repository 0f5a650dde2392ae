// Gr2To's options with their documented defaults filled in.
#ifndef HYSELAM_SERVER_GR2TO_OPTIONS_H_
#define HYSELAM_SERVER_GR2TO_OPTIONS_H_

#include "hyselam/config/options.pb.h"

namespace hyselam::gr2to {

// Every unset (zero) field replaced by its default (see options.proto).
config::Gr2ToOptions WithDefaults(config::Gr2ToOptions options);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_OPTIONS_H_
