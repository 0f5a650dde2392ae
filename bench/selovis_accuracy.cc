// SeLoViS accuracy on synthetic camera sequences: train under one light,
// test under another, LBPbyHSV beside the grey-LBP and HSV-histogram
// baselines.
//
//   selovis_accuracy [--stride N] [--threads T] [--kernel rbf|linear|both]
//                    [--no-control] [--sweep] [--spacing] [--floor SEED]
//                    [--test-light GAIN,KELVIN] [--options 'TEXT'] [--dump
//                    FILE]
//                    [--training-walks N] [--pose-noise METRES]
//
// --options: LocalizationOptions (proto/hyselam/config/options.proto) in
// text format over the server's defaults, e.g. 'smoothing: 2 regions: 4'.
// --sweep: filtered accuracy of LBPbyHSV over a grid of filter options.
// --spacing: the test walk's frames 0.1, 0.5, 1 and 2 m of path apart, the
// filter stepped once per frame (as before) and by the motion between
// frames (seconds without a pose; with one, doors near the path).
// --floor: another floor than seed 3, on which the defaults were tuned.
// --test-light: another test light than TestLight(), e.g. 0.55,6500 to
// tell the share of brightness from the share of colour.
// --pose-noise: the error of the poses the filter with a pose sees, a slowly
// drifting offset with this standard deviation (default 0: exact poses).
// --dump: writes LBPbyHSV's class probabilities of every test frame as CSV
// (door lines "door,place_a,place_b,x,y" first, then per frame: kernel,
// frame, true state, x, y, yaw, then one column per state), to study filters
// offline. States are the places in the classifier's label order.
//
// The floor: MakeOfficeFloor (seed 3 unless --floor) with 3 rooms on each side
// of a corridor; rooms share palettes in pairs and textures in pairs (see
// tests/testing/synthetic_views.h), with furniture and people. Training: a
// walk (seed 1) under TrainingLight (6500 K); test: another walk (seed 2,
// other people) under TestLight (45% darker, 3800 K). Every frame is
// 640x480. The descriptors, the classifier and the filter run with the
// server's default options. "filtered" is the filter as for an image
// classified without a robot's pose; "+pose" as for a robot whose pose is
// known (doors near the pose raise the chance of changing place). The
// control column is the test walk under the training light, to tell the
// light's share of the errors from the views'.

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "server/localization/classifier.h"
#include "server/localization/descriptor.h"
#include "server/localization/options.h"
#include "server/localization/place_filter.h"
#include "tests/testing/synthetic_views.h"

namespace {

using namespace hyselam;
using namespace hyselam::localization;
using testing::CameraModel;
using testing::Lighting;
using testing::SyntheticScene;
using testing::WalkFrame;

constexpr int kKinds = 3;
const char* const kKindNames[kKinds] = {"LBPbyHSV", "grey LBP",
                                        "HSV histogram"};

double Seconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Frames {
  std::vector<int> place;
  std::vector<testing::ViewPose> pose;
  std::vector<double> time;  // seconds
  std::vector<double> path;  // metres walked since the walk's first frame
  std::vector<std::vector<float>> features[kKinds];
  double mean_grey = 0;
};

// Renders the frames in `threads` threads and computes every descriptor.
Frames Describe(const SyntheticScene& scene, const std::vector<WalkFrame>& walk,
                int stride, const Lighting& light, uint32_t noise_seed,
                const std::vector<DescriptorExtractor>& extractors,
                int threads) {
  std::vector<size_t> indices;
  for (size_t i = 0; i < walk.size(); i += stride) indices.push_back(i);
  Frames frames;
  frames.place.resize(indices.size());
  frames.pose.resize(indices.size());
  frames.time.resize(indices.size());
  frames.path.resize(indices.size());
  double walked = 0;
  for (size_t k = 0; k < indices.size(); ++k) {
    if (k > 0) {
      const Vec2 a = walk[indices[k - 1]].pose.position,
                 b = walk[indices[k]].pose.position;
      walked += std::hypot(b.x - a.x, b.y - a.y);
    }
    frames.time[k] = walk[indices[k]].time;
    frames.path[k] = walked;
  }
  for (auto& f : frames.features) f.resize(indices.size());
  std::vector<double> grey(indices.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    const CameraModel camera;
    for (size_t k; (k = next++) < indices.size();) {
      const WalkFrame& frame = walk[indices[k]];
      const cv::Mat image =
          scene.Render(frame.pose, frame.time, light, camera,
                       noise_seed + static_cast<uint32_t>(indices[k]));
      frames.place[k] = frame.place;
      frames.pose[k] = frame.pose;
      for (int d = 0; d < kKinds; ++d)
        frames.features[d][k] = *extractors[d].Compute(image);
      cv::Mat g;
      cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
      grey[k] = cv::mean(g)[0];
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
  for (double g : grey) frames.mean_grey += g / grey.size();
  return frames;
}

struct Evaluation {
  double accuracy = 0, filtered = 0, filtered_with_pose = 0, brier = 0, ece = 0;
};

// The poses a robot's SLAM would report: the true ones plus an offset that
// drifts slowly (AR(1), standard deviation `sigma`).
std::vector<testing::ViewPose> NoisyPoses(
    const std::vector<testing::ViewPose>& poses, double sigma, uint32_t seed) {
  std::vector<testing::ViewPose> noisy = poses;
  if (sigma <= 0) return noisy;
  std::mt19937 random(seed);
  constexpr double kKeep = 0.95;
  std::normal_distribution<double> step(0,
                                        sigma * std::sqrt(1 - kKeep * kKeep));
  Vec2 offset{0, 0};
  for (testing::ViewPose& pose : noisy) {
    offset = {kKeep * offset.x + step(random), kKeep * offset.y + step(random)};
    pose.position = {pose.position.x + offset.x, pose.position.y + offset.y};
  }
  return noisy;
}

// Every frame, or only frames at least `spacing` metres of path apart (a
// robot that sends fewer frames).
std::vector<size_t> FramesApart(const Frames& frames, double spacing) {
  std::vector<size_t> chosen;
  for (size_t i = 0; i < frames.place.size(); ++i) {
    if (chosen.empty() ||
        frames.path[i] - frames.path[chosen.back()] >= spacing - 1e-9) {
      chosen.push_back(i);
    }
  }
  return chosen;
}

// How the filter is told what the robot did between frames: not at all
// (one step per frame, as before issue 20), or by the motion (seconds
// without a pose, metres with one; doors judged against the path).
enum class Steps { kPerFrame, kByMotion };

Evaluation Evaluate(const PlaceClassifier& classifier, const Frames& frames,
                    int kind, const std::vector<SyntheticScene::Door>& doors,
                    int places, const FilterOptions& filter_options,
                    double pose_noise = 0, FILE* dump = nullptr,
                    const char* dump_tag = "", double spacing = 0,
                    Steps steps = Steps::kPerFrame) {
  // Classes are place numbers as text.
  std::vector<int> state_of_place(places, -1);
  for (size_t k = 0; k < classifier.labels().size(); ++k) {
    state_of_place[std::stoi(classifier.labels()[k])] = static_cast<int>(k);
  }
  const int states = static_cast<int>(classifier.labels().size());
  std::vector<std::pair<int, int>> door_places;
  for (const auto& door : doors)
    door_places.push_back({door.place_a, door.place_b});
  const std::vector<std::pair<int, int>> edges =
      StateEdges(state_of_place, door_places);
  PlaceFilter filter(states), filter_with_pose(states);
  const std::vector<testing::ViewPose> poses =
      NoisyPoses(frames.pose, pose_noise, 7);
  Evaluation e;
  std::vector<std::vector<double>> probabilities;
  std::vector<int> truth;
  const std::vector<size_t> chosen = FramesApart(frames, spacing);
  for (size_t c = 0; c < chosen.size(); ++c) {
    const size_t i = chosen[c];
    const size_t before = c > 0 ? chosen[c - 1] : i;
    // Without a pose the filter knows only the seconds between frames; with
    // one, the doors near the path between them (see below).
    std::optional<Motion> motion, motion_with_pose;
    if (steps == Steps::kByMotion && c > 0) {
      motion = Motion{frames.time[i] - frames.time[before], std::nullopt};
      const Vec2 a = poses[before].position, b = poses[i].position;
      motion_with_pose = Motion{frames.time[i] - frames.time[before],
                                std::hypot(b.x - a.x, b.y - a.y)};
    }
    auto transitions =
        TransitionModel::CreateForMotion(states, edges, motion, filter_options);
    const std::vector<double> p =
        *classifier.Probabilities(frames.features[kind][i]);
    const int top =
        static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
    const auto step =
        filter.Update(*transitions, p, std::nullopt, filter_options);
    std::vector<DoorNearPose> near;
    for (const auto& door : doors) {
      const int a = state_of_place[door.place_a],
                b = state_of_place[door.place_b];
      if (a < 0 || b < 0) continue;
      const Vec2 from = steps == Steps::kByMotion ? poses[before].position
                                                  : poses[i].position;
      near.push_back(
          {a, b,
           DistanceToSegment(door.center.x, door.center.y, from.x, from.y,
                             poses[i].position.x, poses[i].position.y)});
    }
    auto at_pose = TransitionModel::CreateAtPose(
        states, edges, near, filter_options, motion_with_pose);
    const auto step_with_pose =
        filter_with_pose.Update(*at_pose, p, std::nullopt, filter_options);
    const int state = state_of_place[frames.place[i]];
    e.accuracy += top == state;
    e.filtered += step->place == state;
    e.filtered_with_pose += step_with_pose->place == state;
    probabilities.push_back(p);
    truth.push_back(state);
    if (dump != nullptr) {
      const testing::ViewPose& pose = frames.pose[i];
      std::fprintf(dump, "%s,%zu,%d,%.3f,%.3f,%.3f", dump_tag, i, state,
                   pose.position.x, pose.position.y, pose.yaw);
      for (double x : p) std::fprintf(dump, ",%.6g", x);
      std::fprintf(dump, "\n");
    }
  }
  e.accuracy /= chosen.size();
  e.filtered /= chosen.size();
  e.filtered_with_pose /= chosen.size();
  e.brier = BrierScore(probabilities, truth);
  e.ece = ExpectedCalibrationError(probabilities, truth);
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  int stride = 1, threads = 2;
  std::string kernels = "both";
  bool control = true, sweep = false, spacing_sweep = false;
  config::LocalizationOptions overrides;
  Lighting test_light = testing::TestLight();
  int floor_seed = 3;
  int training_walks = 1;
  double pose_noise = 0;
  FILE* dump = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--stride" && i + 1 < argc)
      stride = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--threads" && i + 1 < argc)
      threads = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--kernel" && i + 1 < argc)
      kernels = argv[++i];
    else if (arg == "--no-control")
      control = false;
    else if (arg == "--sweep")
      sweep = true;
    else if (arg == "--spacing")
      spacing_sweep = true;
    else if (arg == "--floor" && i + 1 < argc)
      floor_seed = std::atoi(argv[++i]);
    else if (arg == "--pose-noise" && i + 1 < argc)
      pose_noise = std::atof(argv[++i]);
    else if (arg == "--training-walks" && i + 1 < argc)
      training_walks = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--test-light" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%lf,%lf", &test_light.brightness,
                      &test_light.kelvin) != 2) {
        std::fprintf(stderr, "--test-light: GAIN,KELVIN\n");
        return 2;
      }
    } else if (arg == "--dump" && i + 1 < argc) {
      dump = std::fopen(argv[++i], "w");
      if (dump == nullptr) {
        std::fprintf(stderr, "--dump: cannot write %s\n", argv[i]);
        return 2;
      }
    } else if (arg == "--options" && i + 1 < argc) {
      if (!google::protobuf::TextFormat::ParseFromString(argv[++i],
                                                         &overrides)) {
        std::fprintf(stderr,
                     "--options: not LocalizationOptions in text format\n");
        return 2;
      }
    } else {
      std::fprintf(stderr,
                   "usage: selovis_accuracy [--stride N] [--threads T] "
                   "[--kernel rbf|linear|both] [--no-control] [--sweep] "
                   "[--spacing] [--floor SEED] "
                   "[--test-light GAIN,KELVIN] [--options TEXT] [--dump FILE] "
                   "[--training-walks N] [--pose-noise METRES]\n");
      return 2;
    }
  }
  const config::LocalizationOptions server = WithDefaults(overrides);
  if (absl::Status valid = ValidateLocalizationOptions(server); !valid.ok()) {
    std::fprintf(stderr, "--options: %s\n",
                 std::string(valid.message()).c_str());
    return 2;
  }
  std::vector<DescriptorExtractor> extractors;
  std::vector<DescriptorOptions> descriptors;
  for (DescriptorKind kind :
       {DescriptorKind::kLbpByHsv, DescriptorKind::kGreyLbp,
        DescriptorKind::kHsvHistogram}) {
    DescriptorOptions options = *DescriptorOptionsFrom(server);
    options.kind = kind;
    descriptors.push_back(options);
    extractors.emplace_back(options);
  }
  const TrainOptions train_defaults = *TrainOptionsFrom(server);
  const FilterOptions filter_options = *FilterOptionsFrom(server);

  testing::FloorSpec spec;
  spec.seed = floor_seed;
  spec.rooms_above = 3;
  spec.rooms_below = 3;
  const testing::SyntheticFloor floor = testing::MakeOfficeFloor(spec);
  // Training walks k = 0, 1, ... take odd seeds for the people and the
  // waypoints; the test walk takes seed 2.
  testing::SceneOptions test_people;
  test_people.people_seed = 2;
  const SyntheticScene test_scene(floor, test_people);
  testing::WalkOptions test_walk;
  test_walk.seed = 2;
  const auto test = PlanWalk(test_scene, test_walk);
  const std::vector<SyntheticScene::Door>& doors = test_scene.doors();
  const int places = test_scene.place_count();
  if (dump != nullptr) {
    // Door lines first, so that a replay can see where the crossings are.
    for (const auto& door : test_scene.doors()) {
      std::fprintf(dump, "door,%d,%d,%.3f,%.3f\n", door.place_a, door.place_b,
                   door.center.x, door.center.y);
    }
  }

  const double start = Seconds();
  Frames train_frames;
  for (int k = 0; k < training_walks; ++k) {
    testing::SceneOptions people;
    people.people_seed = 1 + 2 * k;
    const SyntheticScene scene(floor, people);
    testing::WalkOptions walk;
    walk.seed = 1 + 2 * k;
    const Frames frames =
        Describe(scene, PlanWalk(scene, walk), stride, testing::TrainingLight(),
                 1 + 1000000 * 2 * k, extractors, threads);
    const size_t before = train_frames.place.size();
    train_frames.place.insert(train_frames.place.end(), frames.place.begin(),
                              frames.place.end());
    for (int d = 0; d < kKinds; ++d) {
      train_frames.features[d].insert(train_frames.features[d].end(),
                                      frames.features[d].begin(),
                                      frames.features[d].end());
    }
    train_frames.mean_grey = (train_frames.mean_grey * before +
                              frames.mean_grey * frames.place.size()) /
                             train_frames.place.size();
  }
  const Frames test_frames = Describe(test_scene, test, stride, test_light,
                                      1000000, extractors, threads);
  Frames control_frames;
  if (control) {
    control_frames =
        Describe(test_scene, test, stride, testing::TrainingLight(), 1000000,
                 extractors, threads);
  }
  const Lighting a = testing::TrainingLight(), b = test_light;
  std::printf(
      "floor %d: %d places; %d training walk(s) %zu frames, test walk %zu "
      "frames "
      "(stride %d), 640x480, rendered and described in %.0f s\n",
      floor_seed, places, training_walks, train_frames.place.size(),
      test_frames.place.size(), stride, Seconds() - start);
  std::printf(
      "light: training %.0f K, gain %.2f; test %.0f K (%.0f%% lower), gain "
      "%.2f; "
      "mean grey level %.1f -> %.1f (%.0f%% darker)\n",
      a.kelvin, a.brightness, b.kelvin, 100 * (1 - b.kelvin / a.kelvin),
      b.brightness, train_frames.mean_grey, test_frames.mean_grey,
      100 * (1 - test_frames.mean_grey / train_frames.mean_grey));
  std::printf(
      "filter: stay %.2f, jump %.3f, floor %.2f; with a pose: stay %.3f away "
      "from "
      "doors, crossing %.2f at a door, radius %.2f m; pose noise %.2f m\n\n",
      filter_options.stay_probability, filter_options.jump_probability,
      filter_options.observation_floor,
      filter_options.stay_probability_away_from_doors,
      filter_options.door_crossing_probability, filter_options.door_radius,
      pose_noise);

  std::vector<Kernel> kernel_list;
  if (kernels == "rbf" || kernels == "both")
    kernel_list.push_back(Kernel::kRbf);
  if (kernels == "linear" || kernels == "both")
    kernel_list.push_back(Kernel::kLinear);
  std::printf("%-7s %-14s %6s | %-26s | %-42s | %7s\n", "kernel", "descriptor",
              "train s", "held out: acc  Brier  ECE",
              "test light: frame filtered +pose Brier  ECE", "control");
  for (Kernel kernel : kernel_list) {
    Evaluation results[kKinds];
    std::optional<PlaceClassifier> lbp_hsv;
    for (int d = 0; d < kKinds; ++d) {
      std::vector<Sample> samples;
      for (size_t i = 0; i < train_frames.place.size(); ++i) {
        samples.push_back({std::to_string(train_frames.place[i]),
                           train_frames.features[d][i],
                           (i * 0x9E3779B97F4A7C15ull) >> 20});
      }
      TrainOptions options = train_defaults;
      options.kernel = kernel;
      TrainReport report;
      const double t0 = Seconds();
      auto classifier = PlaceClassifier::Train(samples, descriptors[d], options,
                                               nullptr, &report);
      const double seconds = Seconds() - t0;
      if (!classifier.ok()) {
        std::fprintf(stderr, "%s\n",
                     std::string(classifier.status().message()).c_str());
        return 1;
      }
      results[d] =
          Evaluate(*classifier, test_frames, d, doors, places, filter_options,
                   pose_noise, d == 0 ? dump : nullptr, KernelName(kernel));
      if (d == 0) lbp_hsv = *classifier;
      const double control_accuracy =
          control ? Evaluate(*classifier, control_frames, d, doors, places,
                             filter_options)
                        .accuracy
                  : 0;
      std::printf(
          "%-7s %-14s %6.1f | %10.3f %6.3f %5.3f | %10.3f %8.3f %5.3f %6.3f "
          "%5.3f | "
          "%7.3f\n",
          KernelName(kernel), kKindNames[d], seconds, report.holdout_accuracy,
          report.brier_score, report.expected_calibration_error,
          results[d].accuracy, results[d].filtered,
          results[d].filtered_with_pose, results[d].brier, results[d].ece,
          control_accuracy);
    }
    if (sweep) {
      std::printf(
          "        filter sweep, LBPbyHSV under the test light (filtered "
          "accuracy):\n");
      const double floors[] = {0.05, 0.1, 0.2, 0.3, 0.4};
      for (double jump : {0.01, 0.001, 0.0001}) {
        std::printf("        jump %-6g stay \\ floor", jump);
        for (double f : floors) std::printf("  %5.2f", f);
        std::printf("\n");
        for (double stay : {0.9, 0.95, 0.98, 0.99}) {
          std::printf("        %-25.3f", stay);
          for (double f : floors) {
            FilterOptions o = filter_options;
            o.stay_probability = stay;
            o.observation_floor = f;
            o.jump_probability = std::min(jump, (1 - stay) / 2);
            std::printf(
                "  %5.3f",
                Evaluate(*lbp_hsv, test_frames, 0, doors, places, o).filtered);
          }
          std::printf("\n");
        }
      }
      std::printf(
          "        with a pose (floor %.2f), stay away from doors x radius \\ "
          "crossing:\n",
          filter_options.observation_floor);
      const double crossings[] = {0.1, 0.2, 0.3, 0.5};
      std::printf("        %-26s", "");
      for (double c : crossings) std::printf("  %5.2f", c);
      std::printf("\n");
      for (double away : {0.99, 0.995, 0.998}) {
        for (double radius : {0.25, 0.5, 0.75}) {
          std::printf("        %-5.3f %-20.2f", away, radius);
          for (double c : crossings) {
            FilterOptions o = filter_options;
            o.stay_probability_away_from_doors = away;
            o.door_radius = radius;
            o.door_crossing_probability = c;
            std::printf("  %5.3f", Evaluate(*lbp_hsv, test_frames, 0, doors,
                                            places, o, pose_noise)
                                       .filtered_with_pose);
          }
          std::printf("\n");
        }
      }
    }
    if (spacing_sweep) {
      std::printf(
          "        frame spacing (LBPbyHSV, test light): per frame | filtered: "
          "one step "
          "per frame, by motion | +pose: at the frame, along the path\n");
      for (double spacing : {0.1, 0.5, 1.0, 2.0}) {
        const Evaluation old_steps =
            Evaluate(*lbp_hsv, test_frames, 0, doors, places, filter_options,
                     pose_noise, nullptr, "", spacing, Steps::kPerFrame);
        const Evaluation by_motion =
            Evaluate(*lbp_hsv, test_frames, 0, doors, places, filter_options,
                     pose_noise, nullptr, "", spacing, Steps::kByMotion);
        std::printf(
            "        %.1f m (%4zu frames)   %.3f | %.3f %.3f (%+.3f) | %.3f "
            "%.3f\n",
            spacing, FramesApart(test_frames, spacing).size(),
            by_motion.accuracy, old_steps.filtered, by_motion.filtered,
            by_motion.filtered - by_motion.accuracy,
            old_steps.filtered_with_pose, by_motion.filtered_with_pose);
      }
    }
    std::printf(
        "        LBPbyHSV / HSV histogram: frame %.2f, filtered %.2f; "
        "LBPbyHSV / grey LBP: frame %.2f, filtered %.2f\n",
        results[0].accuracy / results[2].accuracy,
        results[0].filtered / results[2].filtered,
        results[0].accuracy / results[1].accuracy,
        results[0].filtered / results[1].filtered);
    std::printf(
        "        goal (>= 0.90 per frame, >= 0.97 filtered): %s per frame, %s "
        "filtered "
        "(%s with a pose); HSV baseline %s the goal\n\n",
        results[0].accuracy >= 0.90 ? "met" : "NOT met",
        results[0].filtered >= 0.97 ? "met" : "NOT met",
        results[0].filtered_with_pose >= 0.97 ? "met" : "NOT met",
        results[2].accuracy >= 0.90 && results[2].filtered >= 0.97
            ? "reaches"
            : "does not reach");
  }
  if (dump != nullptr) std::fclose(dump);
  return 0;
}
