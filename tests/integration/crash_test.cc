// hyselamd killed with SIGKILL at random moments under load (places, poses
// and objects written at once), restarted on the same database each time:
// no acknowledged write lost, SQLite's integrity check passes, nothing
// half-written, Watch resumes. `build/bench/crash_kills --kills 200` runs
// the same for longer.

#include <gtest/gtest.h>

#include <iostream>

#include "absl/strings/str_join.h"
#include "tests/testing/crash_cycles.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

TEST(CrashTest, KilledUnderLoadItLosesNoAcknowledgedWrite) {
  TempDir dir;
  const CrashReport report =
      RunCrashCycles(dir.path(), /*kills=*/8, /*seed=*/7);
  EXPECT_EQ(report.kills, 8);
  // At least some writes each time, or the kills tested nothing.
  EXPECT_GT(report.acknowledged, 2 * report.kills)
      << "the load did not get going";
  std::cout << "[ NOTE     ] " << report.kills << " kills, "
            << report.acknowledged << " acknowledged writes checked\n";
  EXPECT_EQ(report.lost, 0);
  EXPECT_EQ(report.integrity_errors, 0);
  EXPECT_EQ(report.half_written, 0);
  EXPECT_EQ(report.watch_errors, 0);
  EXPECT_EQ(report.crashes, 0);
  EXPECT_TRUE(report.problems.empty()) << absl::StrJoin(report.problems, "\n");
}

}  // namespace
}  // namespace hyselam::testing
