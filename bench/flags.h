// Flags of the benchmark programs: "--name value" pairs, checked before a
// long run starts, so that a typo or --help does not start ten minutes of
// load with the defaults.
#ifndef HYSELAM_BENCH_FLAGS_H_
#define HYSELAM_BENCH_FLAGS_H_

#include <cstdio>
#include <cstring>
#include <initializer_list>

namespace hyselam::bench {

// Returns true when argv[1..] are pairs of a flag from `known` and a value.
// Otherwise (an unknown flag, a flag without a value, --help) prints
// `usage` and returns false.
inline bool CheckFlags(int argc, char** argv,
                       std::initializer_list<const char*> known,
                       const char* usage) {
  for (int i = 1; i < argc; i += 2) {
    bool is_known = false;
    for (const char* flag : known) is_known |= std::strcmp(argv[i], flag) == 0;
    const bool help = std::strcmp(argv[i], "--help") == 0 ||
                      std::strcmp(argv[i], "-h") == 0;
    if (!is_known || i + 1 >= argc) {
      if (!help) {
        std::fprintf(stderr, is_known ? "%s needs a value\n" : "unknown flag %s\n",
                     argv[i]);
      }
      std::fprintf(help ? stdout : stderr, "usage: %s\n", usage);
      return false;
    }
  }
  return true;
}

}  // namespace hyselam::bench

#endif  // HYSELAM_BENCH_FLAGS_H_
