// libFuzzer targets beyond the map decoders (those are
// server/gr2to/fuzz_map_decoders.h): each takes any bytes and must return
// without crashing, leaking or tripping a sanitizer. `make fuzz` builds
// each as its own fuzzer; fuzz_regression_test runs them over the seeds
// and every crash ever found in the normal build.
#ifndef HYSELAM_TESTS_FUZZ_FUZZ_TARGETS_H_
#define HYSELAM_TESTS_FUZZ_FUZZ_TARGETS_H_

#include <cstddef>
#include <cstdint>

namespace hyselam::fuzz {

// TopoParser: Parse alone, and Parse knowing a map's names and open
// questions, as Converse reads an answer.
void FuzzLanguage(const uint8_t* data, size_t size);

// A whole conversation on a fresh in-memory map of six places: the bytes
// are up to four messages separated by "\n---\n", told through Converse by
// the same user and robot, so each is read in the context of the questions
// the one before left open; then the map is deleted.
void FuzzConverse(const uint8_t* data, size_t size);

// The camera-image path of AddSignature and Classify: header checks, PNG or
// JPEG decoding under the pixel limit, and the LBPbyHSV descriptor.
void FuzzImages(const uint8_t* data, size_t size);

// The daemon's files: the bytes as a ServerConfig (text format), and what
// the engines do with the options it gives; and as a tokens file, with a
// check of a bearer header against the table.
void FuzzConfigFiles(const uint8_t* data, size_t size);

}  // namespace hyselam::fuzz

#endif  // HYSELAM_TESTS_FUZZ_FUZZ_TARGETS_H_
