// Gr2To against human room segmentations.
//
//   segmentation [--data DIR] [--set ipa|real|all] [--cli PATH] [--out DIR]
//   [--runs N]
//                [--options TEXT] [--render]
//
// For every map under DIR (default ../shared/data/room_segmentation): the ipa
// set (ipa/, plain and furnished) and the real robot maps (real/rose2/),
// runs the whole command
//   hyselam segment FILE --resolution 0.05 --labels OUT.png
// N times (default 3), takes the median wall time, and scores the labels
// against the ground truth with the metric of the data's README
// (bench/segmentation_metric.h). Prints per map and per set: recall,
// precision, segments against ground-truth rooms, and runtime. --render also
// writes each map's render (walls, doors, places) beside its labels.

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
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// One map to segment and the rooms to score it against.
struct Case {
  std::string set;  // "plain", "furnished", "real"
  std::string name;
  fs::path map;
  fs::path truth;
  bool coloured_truth = false;
};

struct Row {
  Case what;
  hyselam::bench::SegmentationScore score;
  double seconds = 0;
};

// The ipa set: maps/NAME.png and maps/NAME_furnitures.png against
// gt/NAME_gt_segmentation.png.
std::vector<Case> IpaCases(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::is_directory(dir / "gt")) return {};
  for (const auto& entry : fs::directory_iterator(dir / "gt")) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = "_gt_segmentation.png";
    if (file.size() > suffix.size() &&
        file.substr(file.size() - suffix.size()) == suffix) {
      names.push_back(file.substr(0, file.size() - suffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  std::vector<Case> cases;
  for (bool furnished : {false, true}) {
    for (const std::string& name : names) {
      Case c;
      c.set = furnished ? "furnished" : "plain";
      c.name = furnished ? name + "_furnitures" : name;
      c.map = dir / "maps" / (c.name + ".png");
      c.truth = dir / "gt" / (name + "_gt_segmentation.png");
      if (fs::exists(c.map)) cases.push_back(c);
    }
  }
  return cases;
}

// The real robot maps (real/rose2): maps/NAME.png against gt_colored/NAME.png.
std::vector<Case> RealCases(const fs::path& dir) {
  std::vector<Case> cases;
  if (!fs::is_directory(dir / "maps")) return cases;
  for (const auto& entry : fs::directory_iterator(dir / "maps")) {
    if (entry.path().extension() != ".png") continue;
    Case c;
    c.set = "real";
    c.name = entry.path().stem().string();
    c.map = entry.path();
    c.truth = dir / "gt_colored" / entry.path().filename();
    c.coloured_truth = true;
    if (fs::exists(c.truth)) cases.push_back(c);
  }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.name < b.name; });
  return cases;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data/room_segmentation";
  std::string cli = HYSELAM_CLI_PATH;
  std::string out =
      (fs::temp_directory_path() / "hyselam-segmentation-bench").string();
  std::string sets = "all";
  int runs = 3;
  bool render = false;
  std::string options;  // Gr2ToOptions in text format, for experiments
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--render") {
      render = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", flag.c_str());
      return 2;
    }
    const std::string value = argv[++i];
    if (flag == "--data")
      data = value;
    else if (flag == "--cli")
      cli = value;
    else if (flag == "--out")
      out = value;
    else if (flag == "--set")
      sets = value;
    else if (flag == "--runs")
      runs = std::max(1, std::atoi(value.c_str()));
    else if (flag == "--options")
      options = value;
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (sets != "all" && sets != "ipa" && sets != "real") {
    std::fprintf(stderr, "--set is ipa, real or all\n");
    return 2;
  }
  fs::create_directories(out);
  std::vector<Case> cases;
  if (sets != "real") cases = IpaCases(fs::path(data) / "ipa");
  if (sets != "ipa") {
    for (Case& c : RealCases(fs::path(data) / "real" / "rose2"))
      cases.push_back(c);
  }
  if (cases.empty()) {
    std::fprintf(stderr,
                 "no maps with ground truth under %s (ipa/, real/rose2/)\n",
                 data.c_str());
    return 1;
  }
  std::vector<Row> rows;
  std::printf("%-30s %5s %5s %8s %9s %9s\n", "map", "segs", "rooms", "recall",
              "precision", "runtime");
  for (const Case& what : cases) {
    const std::string labels =
        (fs::path(out) / (what.name + "_labels.png")).string();
    std::vector<double> times;
    for (int run = 0; run < runs; ++run) {
      const auto start = std::chrono::steady_clock::now();
      std::vector<std::string> command = {
          cli,        "segment", what.map.string(), "--resolution", "0.05",
          "--labels", labels};
      if (!options.empty())
        command.insert(command.end(), {"--options", options});
      const int code = Run(command);
      times.push_back(std::chrono::duration<double>(
                          std::chrono::steady_clock::now() - start)
                          .count());
      if (code != 0) {
        std::fprintf(stderr, "%s: hyselam segment exited with %d\n",
                     what.name.c_str(), code);
        return 1;
      }
    }
    if (render) {
      std::vector<std::string> command = {
          cli,
          "segment",
          what.map.string(),
          "--resolution",
          "0.05",
          "--render",
          (fs::path(out) / (what.name + "_render.png")).string()};
      if (!options.empty())
        command.insert(command.end(), {"--options", options});
      Run(command);
    }
    const cv::Mat result = cv::imread(labels, cv::IMREAD_UNCHANGED);
    cv::Mat truth;
    int rooms = 0;
    if (what.coloured_truth) {
      const cv::Mat coloured =
          cv::imread(what.truth.string(), cv::IMREAD_COLOR);
      if (!coloured.empty())
        truth = hyselam::bench::ColouredGroundTruthRooms(coloured, 200, &rooms);
    } else {
      const cv::Mat grey =
          cv::imread(what.truth.string(), cv::IMREAD_GRAYSCALE);
      if (!grey.empty()) truth = hyselam::bench::GroundTruthRooms(grey, &rooms);
    }
    if (truth.empty() || result.empty() || result.type() != CV_16U ||
        result.size() != truth.size()) {
      std::fprintf(stderr, "%s: bad label image or ground truth\n",
                   what.name.c_str());
      return 1;
    }
    Row row;
    row.what = what;
    row.score = hyselam::bench::ScoreAgainstRooms(truth, rooms, result);
    row.seconds = Median(times);
    std::printf("%-30s %5d %5d %7.1f%% %8.1f%% %8.3fs\n", what.name.c_str(),
                row.score.segments, row.score.rooms, 100 * row.score.recall,
                100 * row.score.precision, row.seconds);
    rows.push_back(row);
  }
  std::printf("\n%-10s %5s %8s %9s %15s   %s\n", "set", "maps", "recall",
              "precision", "median runtime", "goal");
  const std::pair<const char*, const char*> goals[] = {
      {"plain", ">= 97 / >= 95, <= 0.1 s"},
      {"furnished", ">= 92 / >= 95, <= 0.1 s"},
      {"real", ">= 94 / >= 92, <= 0.2 s"},
  };
  for (const auto& [set, goal] : goals) {
    double recall = 0, precision = 0;
    std::vector<double> times;
    int n = 0;
    for (const Row& row : rows) {
      if (row.what.set != set) continue;
      recall += row.score.recall;
      precision += row.score.precision;
      times.push_back(row.seconds);
      ++n;
    }
    if (n == 0) continue;
    std::printf("%-10s %5d %7.1f%% %8.1f%% %14.3fs   %s\n", set, n,
                100 * recall / n, 100 * precision / n, Median(times), goal);
  }
  return 0;
}
