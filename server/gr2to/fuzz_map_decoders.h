// The map decoders' fuzz entry point, shared by the libFuzzer target and the
// regression test that replays mutated files.
#ifndef HYSELAM_SERVER_GR2TO_FUZZ_MAP_DECODERS_H_
#define HYSELAM_SERVER_GR2TO_FUZZ_MAP_DECODERS_H_

#include <cstddef>
#include <cstdint>

namespace hyselam::gr2to {

// Feeds `data` to every decoder (format detection, YAML, PNG, PGM, OctoMap,
// occupancy arrays, and Gr2To on whatever decodes). Must never crash,
// whatever the bytes.
void FuzzMapDecoders(const uint8_t* data, size_t size);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_FUZZ_MAP_DECODERS_H_
