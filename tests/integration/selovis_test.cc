// SeLoViS end to end: hyselamd on 127.0.0.1:0 with a real SQLite file,
// driven by the real hyselam CLI, on camera images of a synthetic floor.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include <opencv2/imgcodecs.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "hyselam/v1/localization_service.pb.h"
#include "hyselam/v1/place_service.pb.h"
#include "server/imaging/png_codec.h"
#include "tests/testing/json.h"
#include "tests/testing/process.h"
#include "tests/testing/synthetic_views.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

using ::testing::HasSubstr;

std::string Number(double v) { return absl::StrCat(v); }

std::string PoseArg(const ViewPose& pose) {
  return absl::StrCat(pose.position.x, ",", pose.position.y, ",", pose.yaw);
}

class SelovisTest : public ::testing::Test {
 protected:
  static constexpr int kPixelLimit = 400000;  // 640x480 fits, 700x600 not

  void SetUp() override {
    std::ofstream(dir_.File("hyselamd.conf"))
        << "localization { max_pixels: " << kPixelLimit << " }\n";
    StartDaemon();
    FloorSpec spec;
    spec.seed = 11;
    spec.rooms_above = 2;
    spec.rooms_below = 1;
    floor_ = MakeOfficeFloor(spec);
    scene_ = std::make_unique<SyntheticScene>(floor_, SceneOptions());
    WalkOptions walk;
    walk.seed = 5;
    walk.waypoints_per_room = 3;
    frames_ = PlanWalk(*scene_, walk);
  }

  void StartDaemon() {
    daemon_ = std::make_unique<Daemon>(dir_.File("var/hyselam.db"), dir_.path(),
                                       std::vector<std::string>{"--config",
                                                                dir_.File("hyselamd.conf")});
  }

  RunResult Hy(const std::vector<std::string>& args) { return Cli(*daemon_, args); }

  // The map with one place per synthetic place, named as the scene names
  // them, and a connection through every door.
  void MakeMap() {
    ASSERT_EQ(Hy({"map", "create", "office"}).exit_code, 0);
    for (int place = 0; place < scene_->place_count(); ++place) {
      std::vector<std::string> points;
      for (const Vec2& p : scene_->PlacePolygon(place)) {
        points.push_back(absl::StrCat(p.x, ",", p.y));
      }
      RunResult add = Hy({"--json", "place", "add", "office", "--name", scene_->PlaceName(place),
                          "--polygon", absl::StrJoin(points, ";")});
      ASSERT_EQ(add.exit_code, 0) << add.err;
      place_ids_.push_back(FromJson<v1::AddPlaceResponse>(add).place().id());
    }
    for (const SyntheticScene::Door& door : scene_->doors()) {
      ASSERT_EQ(Hy({"connect", "office", scene_->PlaceName(door.place_a),
                    scene_->PlaceName(door.place_b), "--door",
                    absl::StrCat(door.center.x, ",", door.center.y)})
                    .exit_code,
                0);
    }
  }

  // A PNG (or JPEG) of walk frame `index`, written to the test's folder.
  std::string FrameFile(size_t index, bool jpeg = false) {
    CameraModel camera;
    camera.width = 320;
    camera.height = 240;
    const WalkFrame& frame = frames_[index];
    const cv::Mat image =
        scene_->Render(frame.pose, frame.time, TrainingLight(), camera, 100 + index);
    const std::string path = dir_.File(absl::StrCat("frame", index, jpeg ? ".jpg" : ".png"));
    if (jpeg) {
      cv::imwrite(path, image, {cv::IMWRITE_JPEG_QUALITY, 90});
    } else {
      std::ofstream(path, std::ios::binary) << imaging::EncodePng(image);
    }
    return path;
  }

  // Frames well inside a place (away from doors), spread over the walk.
  std::vector<size_t> FramesIn(int place, size_t count) {
    std::vector<size_t> inside;
    for (size_t i = 0; i < frames_.size(); ++i) {
      if (frames_[i].place == place && scene_->Clear(frames_[i].pose.position, 0.5)) {
        inside.push_back(i);
      }
    }
    std::vector<size_t> picked;
    for (size_t k = 0; k < count && !inside.empty(); ++k) {
      picked.push_back(inside[k * inside.size() / count]);
    }
    return picked;
  }

  TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
  SyntheticFloor floor_;
  std::unique_ptr<SyntheticScene> scene_;
  std::vector<WalkFrame> frames_;
  std::vector<std::string> place_ids_;
};

TEST_F(SelovisTest, SignaturesTrainClassifyAndFollowARobot) {
  MakeMap();
  // Nothing to classify with yet.
  const std::string probe = FrameFile(FramesIn(1, 1)[0]);
  RunResult early = Hy({"classify", "office", probe});
  EXPECT_EQ(early.exit_code, 1);
  EXPECT_THAT(early.err, HasSubstr("FAILED_PRECONDITION"));
  EXPECT_THAT(early.err, HasSubstr("hyselam train office"));

  // 6 signatures in the corridor and rooms 1 and 2, 2 in room 3; some
  // with their image, some from a robot.
  ASSERT_EQ(Hy({"robot", "register", "r1"}).exit_code, 0);
  std::map<int, std::vector<size_t>> training;
  for (int place = 0; place < scene_->place_count(); ++place) {
    training[place] = FramesIn(place, place == 3 ? 2 : 6);
    ASSERT_EQ(training[place].size(), place == 3 ? 2u : 6u) << "place " << place;
    for (size_t index : training[place]) {
      std::vector<std::string> args = {"--json", "signature", "add", "office", FrameFile(index),
                                       "--pose", PoseArg(frames_[index].pose)};
      if (index % 2 == 0) args.push_back("--keep-image");
      if (index % 3 == 0) args.insert(args.end(), {"--robot", "r1"});
      RunResult add = Hy(args);
      ASSERT_EQ(add.exit_code, 0) << add.err;
      const auto signature = FromJson<v1::AddSignatureResponse>(add).signature();
      EXPECT_EQ(signature.place_id(), place_ids_[place]);
      EXPECT_EQ(signature.has_image(), index % 2 == 0);
      EXPECT_GT(signature.features_size(), 1000);
      EXPECT_TRUE(signature.image().empty()) << "the answer does not echo the image";
    }
  }

  // The plain report first; the model the steps below use is the RBF one.
  RunResult plain_train = Hy({"train", "office", "--kernel", "linear"});
  ASSERT_EQ(plain_train.exit_code, 0) << plain_train.err;
  EXPECT_THAT(plain_train.out, HasSubstr("skipped room 3"));
  EXPECT_THAT(plain_train.out, HasSubstr("only 2 signatures"));
  RunResult train = Hy({"--json", "train", "office", "--kernel", "rbf"});
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const auto info = FromJson<v1::ClassifierInfo>(train);
  EXPECT_EQ(info.classes(), 3);
  EXPECT_EQ(info.samples(), 18);
  EXPECT_EQ(info.kernel(), "rbf");
  ASSERT_EQ(info.skipped_places_size(), 1);
  EXPECT_EQ(info.skipped_places(0), place_ids_[3]);
  EXPECT_GT(info.holdout_samples(), 0);
  EXPECT_GE(info.brier_score(), 0);
  EXPECT_GE(info.expected_calibration_error(), 0);
  EXPECT_THAT(train.err, HasSubstr("done")) << "progress on stderr";

  // A JPEG of a training view of room 1: ranked places, room 1 first.
  const std::string room1 = FrameFile(training[1][3], /*jpeg=*/true);
  RunResult classify = Hy({"--json", "classify", "office", room1});
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  const auto ranked = FromJson<v1::ClassifyResponse>(classify);
  ASSERT_EQ(ranked.ranked_size(), 3);
  EXPECT_EQ(ranked.ranked(0).place_id(), place_ids_[1]);
  EXPECT_EQ(ranked.ranked(0).name(), "room 1");
  double total = 0;
  for (int k = 0; k < ranked.ranked_size(); ++k) {
    total += ranked.ranked(k).probability();
    if (k > 0) {
      EXPECT_LE(ranked.ranked(k).probability(), ranked.ranked(k - 1).probability());
    }
  }
  EXPECT_NEAR(total, 1.0, 1e-6);
  EXPECT_FALSE(ranked.has_belief());
  // The JSON lists the ranked places before the belief.
  RunResult with_robot = Hy({"--json", "classify", "office", room1, "--robot", "r1"});
  ASSERT_EQ(with_robot.exit_code, 0) << with_robot.err;
  EXPECT_LT(with_robot.out.find("\"ranked\""), with_robot.out.find("\"belief\""));

  // The robot's pose says corridor while its camera sees room 1: lost
  // after the configured 5 frames.
  const Vec2 corridor = floor_.corridor.Center();
  ASSERT_EQ(Hy({"robot", "pose", "office", "r1", Number(corridor.x), Number(corridor.y), "0"})
                .exit_code,
            0);
  v1::Belief belief;
  int first_lost = -1;
  for (int frame = 0; frame < 6; ++frame) {
    RunResult step = Hy({"--json", "classify", "office", room1, "--robot", "r1"});
    ASSERT_EQ(step.exit_code, 0) << step.err;
    belief = FromJson<v1::ClassifyResponse>(step).belief();
    EXPECT_EQ(belief.place_id(), place_ids_[1]);
    EXPECT_EQ(belief.pose_place_id(), place_ids_[0]);
    if (belief.lost() && first_lost < 0) first_lost = frame;
  }
  // The classification before the pose report had no pose place to
  // disagree with: lost at the fifth frame after it.
  EXPECT_EQ(first_lost, 4);
  EXPECT_TRUE(belief.lost());
  RunResult human = Hy({"classify", "office", room1, "--robot", "r1"});
  EXPECT_THAT(human.out, HasSubstr("LOST"));
  // Back where the pose says: no longer lost.
  ASSERT_EQ(Hy({"robot", "pose", "office", "r1", Number(frames_[training[1][3]].pose.position.x),
                Number(frames_[training[1][3]].pose.position.y), "0"})
                .exit_code,
            0);
  belief = FromJson<v1::ClassifyResponse>(
               Hy({"--json", "classify", "office", room1, "--robot", "r1"}))
               .belief();
  EXPECT_FALSE(belief.lost());
  EXPECT_EQ(belief.disagreeing_frames(), 0);

  // The classifier survives a restart.
  RunResult shown = Hy({"--json", "classifier", "office"});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_EQ(daemon_->Stop(), 0) << daemon_->Log();
  StartDaemon();
  EXPECT_EQ(Hy({"--json", "classifier", "office"}).out, shown.out);
  RunResult again = Hy({"--json", "classify", "office", room1});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(FromJson<v1::ClassifyResponse>(again).ranked(0).place_id(), place_ids_[1]);
}

TEST_F(SelovisTest, BadInputGetsTheRightCodes) {
  MakeMap();
  const size_t index = FramesIn(1, 1)[0];
  const std::string good = FrameFile(index);
  const std::string pose = PoseArg(frames_[index].pose);
  std::ofstream(dir_.File("notes.txt")) << "these bytes are not an image";
  std::ofstream(dir_.File("empty.png"), std::ios::binary);
  std::ofstream(dir_.File("big.png"), std::ios::binary)
      << imaging::EncodePng(cv::Mat(600, 700, CV_8UC3, cv::Scalar(10, 20, 30)));
  const std::string png = imaging::EncodePng(cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  std::ofstream(dir_.File("truncated.png"), std::ios::binary) << png.substr(0, png.size() / 2);

  auto expect = [&](const std::vector<std::string>& args, const std::string& code,
                    const std::string& message) {
    RunResult run = Hy(args);
    EXPECT_EQ(run.exit_code, 1) << absl::StrJoin(args, " ");
    EXPECT_THAT(run.err, HasSubstr(code)) << absl::StrJoin(args, " ");
    EXPECT_THAT(run.err, HasSubstr(message)) << absl::StrJoin(args, " ");
  };
  // Every image check, for the command `base` followed by the file.
  auto bad_images = [&](const std::vector<std::string>& base, const std::vector<std::string>& tail) {
    auto with = [&](const std::string& file) {
      std::vector<std::string> args = base;
      args.push_back(file);
      args.insert(args.end(), tail.begin(), tail.end());
      return args;
    };
    expect(with(dir_.File("notes.txt")), "INVALID_ARGUMENT", "not a PNG or JPEG");
    expect(with(dir_.File("empty.png")), "INVALID_ARGUMENT", "empty");
    expect(with(dir_.File("big.png")), "INVALID_ARGUMENT", "over the limit of 400000 pixels");
    expect(with(dir_.File("truncated.png")), "INVALID_ARGUMENT", "corrupt");
  };
  bad_images({"signature", "add", "office"}, {"--pose", pose});
  expect({"signature", "add", "office", good, "--pose", "-50,-50,0"}, "FAILED_PRECONDITION",
         "in no place");
  expect({"signature", "add", "nowhere", good, "--pose", pose}, "NOT_FOUND", "unknown map");
  expect({"signature", "add", "office", good, "--pose", pose, "--robot", "ghost"}, "NOT_FOUND",
         "unknown robot");
  expect({"train", "office"}, "FAILED_PRECONDITION", "at least two places");
  expect({"classify", "nowhere", good}, "NOT_FOUND", "unknown map");
  expect({"classifier", "office"}, "NOT_FOUND", "hyselam train office");
  EXPECT_EQ(Hy({"signature", "add", "office", good}).exit_code, 2) << "--pose is required";
  EXPECT_EQ(Hy({"signature", "add", "office", good, "--pose", "1,2"}).exit_code, 2);
  EXPECT_EQ(Hy({"train", "office", "--kernel", "poly"}).exit_code, 2);

  // Bytes that cannot be an image are refused before the missing
  // classifier is; corrupt data past a good header needs a classifier to
  // be found out (the image is decoded only then).
  expect({"classify", "office", dir_.File("notes.txt")}, "INVALID_ARGUMENT",
         "not a PNG or JPEG");
  expect({"classify", "office", dir_.File("big.png")}, "INVALID_ARGUMENT",
         "over the limit of 400000 pixels");
  // With a classifier, every bad image is refused by classify too.
  for (int place = 0; place < 2; ++place) {
    for (size_t i : FramesIn(place, 5)) {
      ASSERT_EQ(Hy({"signature", "add", "office", FrameFile(i), "--pose",
                    PoseArg(frames_[i].pose)})
                    .exit_code,
                0);
    }
  }
  RunResult train = Hy({"train", "office"});
  ASSERT_EQ(train.exit_code, 0) << train.err;
  bad_images({"classify", "office"}, {});
  expect({"classify", "office", good, "--robot", "ghost"}, "NOT_FOUND", "unknown robot");
  expect({"classify", "office", good, "--taken", "-5"}, "INVALID_ARGUMENT", "taken");
  // A frame taken before the robot's last one moves its filter by nothing.
  ASSERT_EQ(Hy({"robot", "register", "r9"}).exit_code, 0);
  EXPECT_EQ(Hy({"classify", "office", good, "--robot", "r9", "--taken", "2000"}).exit_code, 0);
  EXPECT_EQ(Hy({"classify", "office", good, "--robot", "r9", "--taken", "1000.5"}).exit_code, 0);
  EXPECT_TRUE(daemon_->running());
}

}  // namespace
}  // namespace hyselam::testing
