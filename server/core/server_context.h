// What every handler reaches: the options and the registries. The store is
// not here: handlers reach it only through the registries (map changes
// through MapRegistry::Mutate).
#ifndef HYSELAM_SERVER_CORE_SERVER_CONTEXT_H_
#define HYSELAM_SERVER_CORE_SERVER_CONTEXT_H_

#include "hyselam/config/options.pb.h"
#include "server/core/event_hub.h"
#include "server/core/localization_registry.h"
#include "server/core/map_registry.h"
#include "server/core/metrics.h"
#include "server/core/object_dictionary.h"
#include "server/core/robot_registry.h"

namespace hyselam::core {

// Thread-safety: the members are thread-safe; the struct is built once and
// not changed while serving.
struct ServerContext {
  config::ServerConfig config;  // with defaults filled in
  MapRegistry* maps = nullptr;
  RobotRegistry* robots = nullptr;
  EventHub* events = nullptr;
  LocalizationRegistry* localization = nullptr;
  ObjectDictionary* dictionary = nullptr;
  Metrics* metrics = nullptr;  // null: nothing is counted
};

}  // namespace hyselam::core

#endif  // HYSELAM_SERVER_CORE_SERVER_CONTEXT_H_
