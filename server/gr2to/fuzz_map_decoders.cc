#include "server/gr2to/fuzz_map_decoders.h"

#include <string>

#include "server/gr2to/decode.h"
#include "server/gr2to/gr2to.h"
#include "server/gr2to/options.h"

namespace hyselam::gr2to {

void FuzzMapDecoders(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  config::Gr2ToOptions options = WithDefaults(config::Gr2ToOptions());
  options.set_max_cells(1 << 20);  // keep each run small
  (void)ParseRosMapYaml(bytes);
  (void)DetectFormat(bytes);
  (void)ImageSize(bytes);
  (void)CheckOctree(bytes);

  GridmapSource source;
  source.data = bytes;
  auto decoded = DecodeGridmap(source, options);
  if (decoded.ok() && decoded->grid.cells.total() <= (1u << 16)) {
    (void)Segment(decoded->grid, options);
  }
  // The same bytes as the image of a YAML, and as an occupancy array.
  source.yaml = "image: x.png\nresolution: 0.05\norigin: [0, 0, 0]\n";
  (void)DecodeGridmap(source, options);
  source.yaml.clear();
  source.occupancy_array = true;
  source.width = static_cast<int>(size % 97) + 1;
  source.height = static_cast<int>(size / source.width);
  (void)DecodeGridmap(source, options);
}

}  // namespace hyselam::gr2to

#ifdef HYSELAM_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hyselam::gr2to::FuzzMapDecoders(data, size);
  return 0;
}
#endif
