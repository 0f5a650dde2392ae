// hyselamd killed with SIGKILL under load N times on one database.
//
//   crash_kills [--kills N] [--seed S]
//
// Each cycle starts hyselamd, writes places, robot poses and objects from
// three clients, kills it after a random 20-250 ms and restarts it to
// check: every acknowledged write there, PRAGMA integrity_check ok, no
// half-written place, Watch resuming after the last version. Prints the
// counts; exits 1 on any loss.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/flags.h"
#include "tests/testing/crash_cycles.h"
#include "tests/testing/temp_dir.h"

int main(int argc, char** argv) {
  int kills = 200;
  unsigned seed = 1;
  if (!hyselam::bench::CheckFlags(argc, argv, {"--kills", "--seed"},
                                   "crash_kills [--kills N] [--seed S]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--kills")
      kills = std::max(1, std::atoi(argv[i + 1]));
    else if (flag == "--seed")
      seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  hyselam::testing::TempDir dir;
  const hyselam::testing::CrashReport report =
      hyselam::testing::RunCrashCycles(dir.path(), kills, seed);
  std::printf(
      "%d SIGKILLs under load: %lld acknowledged writes, %lld lost, %d "
      "integrity errors, "
      "%d half-written, %d Watch resumptions wrong, %d crashes before the "
      "kill\n",
      report.kills, static_cast<long long>(report.acknowledged),
      static_cast<long long>(report.lost), report.integrity_errors,
      report.half_written, report.watch_errors, report.crashes);
  for (const std::string& problem : report.problems)
    std::printf("  %s\n", problem.c_str());
  return report.lost == 0 && report.integrity_errors == 0 &&
                 report.half_written == 0 && report.watch_errors == 0 &&
                 report.crashes == 0
             ? 0
             : 1;
}
