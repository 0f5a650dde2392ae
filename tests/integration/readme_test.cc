// The README's walkthrough runs as written, on the example floor, against a
// fresh server; and examples/ is what its generator makes.

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <sstream>

#include "tests/testing/process.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first ```sh block after `heading`.
std::string ShellBlockAfter(const std::string& markdown, const std::string& heading) {
  const size_t at = markdown.find(heading);
  if (at == std::string::npos) return "";
  const size_t open = markdown.find("```sh\n", at);
  if (open == std::string::npos) return "";
  const size_t close = markdown.find("\n```", open + 6);
  return markdown.substr(open + 6, close - open - 6);
}

TEST(ReadmeTest, TheWalkthroughRunsAsWritten) {
  std::string block = ShellBlockAfter(Read(HYSELAM_SOURCE_DIR "/README.md"), "## Using it");
  ASSERT_NE(block.find("B=build/bin\n"), std::string::npos) << block;
  // The same commands, with this build's binaries.
  block.replace(block.find("B=build/bin\n"), 12, "B=" HYSELAM_BINARY_DIR "/bin\n");
  TempDir dir;
  Daemon daemon(dir.File("h.db"), dir.path());
  const RunResult run = hyselam::testing::Run(
      {"/usr/bin/env", "HYSELAM_SERVER=" + daemon.address(), "/bin/bash", "-euo", "pipefail",
           "-c", "cd " HYSELAM_SOURCE_DIR "\n" + block},
          120);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  for (const char* said : {"named 6 places", "kitchen", "Dr. Silva's office",
                           "in the corridor, at", "the red mug", "into the kitchen"}) {
    EXPECT_NE(run.out.find(said), std::string::npos) << said << "\n" << run.out;
  }
  EXPECT_NE(run.out.find("\"text\": \"kitchen\""), std::string::npos) << run.out;
}

TEST(ReadmeTest, TheExampleFloorIsWhatItsGeneratorMakes) {
  TempDir dir;
  const RunResult made = hyselam::testing::Run({HYSELAM_BINARY_DIR "/bin/make_example_floor", dir.path()}, 60);
  ASSERT_EQ(made.exit_code, 0) << made.err;
  for (const char* file : {"floor.yaml", "robot.txt", "description.txt"}) {
    EXPECT_EQ(Read(dir.File(file)), Read(std::string(HYSELAM_SOURCE_DIR "/examples/") + file))
        << file << ": run build/bin/make_example_floor examples";
  }
  const cv::Mat made_png = cv::imread(dir.File("floor.png"), cv::IMREAD_UNCHANGED);
  const cv::Mat shipped = cv::imread(HYSELAM_SOURCE_DIR "/examples/floor.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(shipped.empty());
  ASSERT_EQ(made_png.size(), shipped.size());
  EXPECT_EQ(cv::countNonZero(made_png != shipped), 0);
}

}  // namespace
}  // namespace hyselam::testing
