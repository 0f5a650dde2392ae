// The fuzz targets in the normal build: over the committed seeds and every
// input that ever crashed one (corpus/<target>/), and over mutations of
// them, so a fixed crash stays fixed without clang or libFuzzer.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"

namespace hyselam::fuzz {
namespace {

using Target = std::function<void(const uint8_t*, size_t)>;

std::vector<std::string> Inputs(const std::string& target) {
  std::vector<std::string> inputs;
  const std::filesystem::path dir =
      std::filesystem::path(HYSELAM_FUZZ_CORPUS) / target;
  // In name order, so the mutations below are the same on every machine.
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    inputs.emplace_back(std::istreambuf_iterator<char>(in),
                        std::istreambuf_iterator<char>());
  }
  return inputs;
}

void Run(const Target& target, const std::string& bytes) {
  target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

// Each seed as it is, then cut, with bytes flipped, and spliced with the
// next one, as a fuzzer's first mutations would be.
void RunCorpus(const std::string& name, const Target& target, int mutations) {
  const std::vector<std::string> inputs = Inputs(name);
  ASSERT_GE(inputs.size(), 3u) << "corpus/" << name << " has too few seeds";
  std::mt19937 random(7);
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::string& seed = inputs[i];
    Run(target, seed);
    for (int m = 0; m < mutations && !seed.empty(); ++m) {
      std::string mutated = seed;
      switch (m % 3) {
        case 0:
          mutated.resize(random() % seed.size());
          break;
        case 1:
          for (int k = 0; k < 4; ++k)
            mutated[random() % mutated.size()] ^= 1 << (random() % 8);
          break;
        default: {
          const std::string& next = inputs[(i + 1) % inputs.size()];
          mutated = seed.substr(0, random() % seed.size()) +
                    next.substr(std::min<size_t>(random() % 8, next.size()));
        }
      }
      Run(target, mutated);
    }
  }
  Run(target, "");
}

TEST(FuzzRegressionTest, Language) { RunCorpus("language", FuzzLanguage, 30); }
TEST(FuzzRegressionTest, Converse) { RunCorpus("converse", FuzzConverse, 6); }
TEST(FuzzRegressionTest, Images) { RunCorpus("images", FuzzImages, 30); }
TEST(FuzzRegressionTest, ConfigFiles) {
  RunCorpus("config_files", FuzzConfigFiles, 30);
}

}  // namespace
}  // namespace hyselam::fuzz
