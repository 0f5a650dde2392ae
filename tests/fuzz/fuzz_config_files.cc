#include <string>

#include "absl/strings/str_split.h"
#include "server/core/event_hub.h"
#include "server/core/options.h"
#include "server/gr2to/decode.h"
#include "server/gr2to/gr2to.h"
#include "server/gr2to/options.h"
#include "server/localization/options.h"
#include "server/service/auth.h"
#include "tests/fuzz/fuzz_targets.h"

namespace hyselam::fuzz {
namespace {

// Two rooms and a door, 48 x 32 cells: what Gr2To does with the options.
const gr2to::OccupancyGrid& SmallFloor() {
  static const gr2to::OccupancyGrid* grid = [] {
    const int width = 48, height = 32;
    std::string pgm = "P5\n48 32\n255\n";
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) {
        const bool border =
            r == 0 || c == 0 || r == height - 1 || c == width - 1;
        const bool wall = c == 24 && !(r >= 12 && r < 20);
        pgm.push_back(static_cast<char>(border || wall ? 0 : 254));
      }
    }
    gr2to::GridmapSource source;
    source.data = pgm;
    auto decoded = gr2to::DecodeGridmap(
        source, gr2to::WithDefaults(config::Gr2ToOptions()));
    if (!decoded.ok()) std::abort();
    return new gr2to::OccupancyGrid(decoded->grid);
  }();
  return *grid;
}

void UseConfig(const std::string& text) {
  absl::StatusOr<config::ServerConfig> parsed = core::ParseServerConfig(text);
  if (!parsed.ok()) return;
  // What the daemon does at start: defaults, then the checks that refuse
  // to start; whatever passes must be safe for the engines to use.
  const config::ServerConfig config = core::WithDefaults(*parsed);
  if (!localization::ValidateLocalizationOptions(config.localization()).ok()) {
    return;
  }
  (void)localization::DescriptorOptionsFrom(config.localization());
  core::EventHub events(config.limits().watch_buffer());
  config::Gr2ToOptions gr2to = gr2to::WithDefaults(config.gr2to());
  (void)gr2to::Segment(SmallFloor(), gr2to);
}

void UseTokens(const std::string& text) {
  absl::StatusOr<service::TokenTable> table =
      service::TokenTable::Parse(text, "fuzz");
  if (!table.ok()) return;
  service::Authorizer authorizer("fuzz-tokens", *table);
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    for (absl::string_view word : absl::StrSplit(line, ' ')) {
      (void)table->Find(word);
      (void)authorizer.CheckHeader(std::string("Bearer ") + std::string(word),
                                   "GetMap");
      (void)authorizer.CheckHeader(word, "DeleteMap");
    }
  }
  (void)authorizer.CheckHeader(std::nullopt, "GetMap");
}

}  // namespace

void FuzzConfigFiles(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  UseConfig(text);
  UseTokens(text);
}

}  // namespace hyselam::fuzz
