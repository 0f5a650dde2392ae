// hyselamd killed with SIGKILL under load, again and again, on one
// database: after each restart every write the server acknowledged must be
// there, SQLite's integrity check must pass, nothing half-written may show,
// and Watch must resume at the version it stopped. Used by the crash test
// (a few kills) and by bench/crash_kills (hundreds).
#ifndef HYSELAM_TESTS_TESTING_CRASH_CYCLES_H_
#define HYSELAM_TESTS_TESTING_CRASH_CYCLES_H_

#include <cstdint>
#include <string>
#include <vector>

namespace hyselam::testing {

struct CrashReport {
  int kills = 0;
  int64_t acknowledged = 0;  // writes the server said were done
  int64_t lost = 0;          // of those, missing after the restart
  int integrity_errors = 0;  // PRAGMA integrity_check not "ok"
  int half_written = 0;      // a place without its name or outline, counts off
  int watch_errors = 0;  // Watch did not resume right after the last version
  int crashes = 0;       // hyselamd died before the kill (an abort, a crash)
  std::vector<std::string> problems;  // the first few, for a failure message
};

// Runs `kills` cycles in `work_dir` (which must exist): start hyselamd, write
// from three clients (places, robot poses, objects), SIGKILL it after a
// random 20-250 ms, check. Deterministic for a `seed` up to timing.
CrashReport RunCrashCycles(const std::string& work_dir, int kills,
                           uint32_t seed);

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_CRASH_CYCLES_H_
