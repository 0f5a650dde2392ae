// The libFuzzer entry point of one target; CMake compiles this file once
// per target with HYSELAM_FUZZ_FUNCTION set to its function.
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hyselam::fuzz::HYSELAM_FUZZ_FUNCTION(data, size);
  return 0;
}
