// Gr2To against human room segmentations.
//
//   segmentation [--data DIR] [--cli PATH] [--out DIR] [--runs N] [--options TEXT]
//
// For every map of DIR (default ../shared/data/room_segmentation/ipa), plain
// and furnished, runs the whole command
//   hyselam segment FILE --resolution 0.05 --labels OUT.png
// N times (default 3), takes the median wall time, and scores the labels
// against the ground truth with the metric of the data's README
// (bench/segmentation_metric.h). Prints per map and per set: recall,
// precision, segments against ground-truth rooms, and runtime.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "bench/segmentation_metric.h"

namespace {

namespace fs = std::filesystem;

// Runs argv, returns its exit code.
int Run(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Row {
  std::string map;
  bool furnished = false;
  hyselam::bench::SegmentationScore score;
  double seconds = 0;
};

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data/room_segmentation/ipa";
  std::string cli = HYSELAM_CLI_PATH;
  std::string out = (fs::temp_directory_path() / "hyselam-segmentation-bench").string();
  int runs = 3;
  std::string options;  // Gr2ToOptions in text format, for experiments
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--data") data = argv[i + 1];
    else if (flag == "--cli") cli = argv[i + 1];
    else if (flag == "--out") out = argv[i + 1];
    else if (flag == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
    else if (flag == "--options") options = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  fs::create_directories(out);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(data) / "gt")) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = "_gt_segmentation.png";
    if (file.size() > suffix.size() && file.substr(file.size() - suffix.size()) == suffix) {
      names.push_back(file.substr(0, file.size() - suffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) {
    std::fprintf(stderr, "no ground truth under %s/gt\n", data.c_str());
    return 1;
  }
  std::vector<Row> rows;
  std::printf("%-28s %5s %5s %8s %9s %9s\n", "map", "segs", "rooms", "recall", "precision",
              "runtime");
  for (bool furnished : {false, true}) {
    for (const std::string& name : names) {
      const std::string map_name = furnished ? name + "_furnitures" : name;
      const fs::path map = fs::path(data) / "maps" / (map_name + ".png");
      if (!fs::exists(map)) continue;
      const std::string labels = (fs::path(out) / (map_name + "_labels.png")).string();
      std::vector<double> times;
      for (int run = 0; run < runs; ++run) {
        const auto start = std::chrono::steady_clock::now();
        std::vector<std::string> command = {cli, "segment", map.string(), "--resolution", "0.05",
                                            "--labels", labels};
        if (!options.empty()) command.insert(command.end(), {"--options", options});
        const int code = Run(command);
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        if (code != 0) {
          std::fprintf(stderr, "%s: hyselam segment exited with %d\n", map_name.c_str(), code);
          return 1;
        }
      }
      const cv::Mat truth = cv::imread(
          (fs::path(data) / "gt" / (name + "_gt_segmentation.png")).string(), cv::IMREAD_GRAYSCALE);
      const cv::Mat result = cv::imread(labels, cv::IMREAD_UNCHANGED);
      if (truth.empty() || result.empty() || result.type() != CV_16U ||
          result.size() != truth.size()) {
        std::fprintf(stderr, "%s: bad label image or ground truth\n", map_name.c_str());
        return 1;
      }
      Row row;
      row.map = map_name;
      row.furnished = furnished;
      row.score = hyselam::bench::ScoreSegmentation(truth, result);
      row.seconds = Median(times);
      std::printf("%-28s %5d %5d %7.1f%% %8.1f%% %8.3fs\n", map_name.c_str(), row.score.segments,
                  row.score.rooms, 100 * row.score.recall, 100 * row.score.precision, row.seconds);
      rows.push_back(row);
    }
  }
  std::printf("\n%-10s %5s %8s %9s %15s   %s\n", "set", "maps", "recall", "precision",
              "median runtime", "goal");
  for (bool furnished : {false, true}) {
    double recall = 0, precision = 0;
    std::vector<double> times;
    int n = 0;
    for (const Row& row : rows) {
      if (row.furnished != furnished) continue;
      recall += row.score.recall;
      precision += row.score.precision;
      times.push_back(row.seconds);
      ++n;
    }
    if (n == 0) continue;
    std::printf("%-10s %5d %7.1f%% %8.1f%% %14.3fs   %s\n", furnished ? "furnished" : "plain", n,
                100 * recall / n, 100 * precision / n, Median(times),
                furnished ? ">= 92 / >= 95, <= 0.1 s" : ">= 97 / >= 95, <= 0.1 s");
  }
  return 0;
}
