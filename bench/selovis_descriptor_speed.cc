// Descriptor time per 640x480 frame, one thread: LBPbyHSV and the two
// baselines as the server computes them, beside a plain OpenCV HSV
// histogram (cv::cvtColor + cv::calcHist) and JPEG decoding measured in the
// same run.
//
//   selovis_descriptor_speed [--frames N] [--passes P]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/localization/descriptor.h"
#include "server/localization/options.h"
#include "tests/testing/synthetic_views.h"

namespace {

using namespace hyselam;
using namespace hyselam::localization;

double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Milliseconds per frame of `work` over all frames: the median of `passes`
// passes, so that a busy neighbour on the machine spoils one pass only.
template <typename Work>
double MillisPerFrame(int passes, size_t frames, Work work) {
  std::vector<double> times;
  for (int p = 0; p < passes; ++p) {
    const double start = Seconds();
    for (size_t i = 0; i < frames; ++i) work(i);
    times.push_back(1000 * (Seconds() - start) / frames);
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int count = 60, passes = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc) count = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--passes" && i + 1 < argc) passes = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: selovis_descriptor_speed [--frames N] [--passes P]\n");
      return 2;
    }
  }
  testing::FloorSpec spec;
  spec.seed = 3;
  spec.rooms_above = 3;
  spec.rooms_below = 3;
  const testing::SyntheticScene scene(testing::MakeOfficeFloor(spec), testing::SceneOptions());
  const auto walk = PlanWalk(scene, testing::WalkOptions());
  std::vector<cv::Mat> frames;
  std::vector<std::vector<uint8_t>> jpegs;
  for (int k = 0; k < count; ++k) {
    const auto& frame = walk[k * walk.size() / count];
    frames.push_back(scene.Render(frame.pose, frame.time, testing::TrainingLight(),
                                  testing::CameraModel(), k));
    jpegs.emplace_back();
    cv::imencode(".jpg", frames.back(), jpegs.back(), {cv::IMWRITE_JPEG_QUALITY, 90});
  }
  std::printf("%d frames of %dx%d, median of %d passes, one thread\n", count, frames[0].cols,
              frames[0].rows, passes);

  // The baseline: OpenCV's own HSV histogram of the same size.
  volatile float sink = 0;
  const double opencv = MillisPerFrame(passes, frames.size(), [&](size_t i) {
    cv::Mat hsv, histogram;
    cv::cvtColor(frames[i], hsv, cv::COLOR_BGR2HSV);
    const int channels[] = {0, 1, 2};
    const int sizes[] = {16, 4, 4};
    const float h[] = {0, 180}, s[] = {0, 256}, v[] = {0, 256};
    const float* ranges[] = {h, s, v};
    cv::calcHist(&hsv, 1, channels, cv::Mat(), histogram, 3, sizes, ranges);
    sink = sink + histogram.at<float>(0);
  });
  std::printf("  %-44s %6.3f ms  (baseline)\n", "OpenCV cvtColor HSV + calcHist 16x4x4", opencv);
  const double decode = MillisPerFrame(passes, jpegs.size(), [&](size_t i) {
    const cv::Mat image = cv::imdecode(jpegs[i], cv::IMREAD_COLOR);
    sink = sink + image.data[0];
  });
  std::printf("  %-44s %6.3f ms  %5.2fx baseline\n", "JPEG decode (imgcodecs, quality 90)", decode,
              decode / opencv);

  const config::LocalizationOptions server = WithDefaults(config::LocalizationOptions());
  for (DescriptorKind kind :
       {DescriptorKind::kLbpByHsv, DescriptorKind::kGreyLbp, DescriptorKind::kHsvHistogram}) {
    DescriptorOptions options = *DescriptorOptionsFrom(server);
    options.kind = kind;
    const DescriptorExtractor extractor(options);
    const double ms = MillisPerFrame(passes, frames.size(), [&](size_t i) {
      sink = sink + (*extractor.Compute(frames[i]))[0];
    });
    std::printf("  %-44s %6.3f ms  %5.2fx baseline%s\n", DescriptorName(options).c_str(), ms,
                ms / opencv,
                kind == DescriptorKind::kLbpByHsv ? (ms < 3 ? "  (goal < 3 ms: met)"
                                                            : "  (goal < 3 ms: NOT met)")
                                                  : "");
  }
  return 0;
}
