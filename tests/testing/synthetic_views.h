// Camera images of a synthetic office floor, for SeLoViS tests and
// benchmarks: a column ray caster over the floor plan of MakeOfficeFloor,
// 640x480 colour frames of a robot walking through the corridor and every
// room, with the true place of each frame.
//
// Made to be hard for a place classifier:
// - rooms share their wall and floor palettes in pairs and differ in texture
//   (stripes, bricks, speckle; tiles, planks, carpet), and every texture is
//   used by two rooms of different palettes, so neither colour alone nor
//   texture alone tells all rooms apart;
// - furniture (tables, cabinets, chairs: colours shared within a palette
//   pair, layout per room) and people walking about clutter the view;
// - camera noise, vignetting and a gamma response;
// - the light has a brightness and a colour temperature (Planck's law at
//   three wavelengths), so test runs can be lit differently from training.
//
// Nothing here is stored: images are computed on demand.
//
// Thread-safety: a SyntheticScene is immutable after construction; Render
// may be called from any number of threads.
#ifndef HYSELAM_TESTS_TESTING_SYNTHETIC_VIEWS_H_
#define HYSELAM_TESTS_TESTING_SYNTHETIC_VIEWS_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "server/common/geometry.h"
#include "tests/testing/synthetic_floor.h"

namespace hyselam::testing {

struct Lighting {
  // Gain on the image's pixel values (1: the training light).
  double brightness = 1.0;
  // Colour temperature of the light in kelvin; 6500 renders colours as
  // they are, lower is warmer (redder), higher is colder (bluer).
  double kelvin = 6500;
};

// The light of training runs and the light of test runs of the benchmarks:
// 45% darker and 42% lower in colour temperature.
Lighting TrainingLight();
Lighting TestLight();

struct CameraModel {
  int width = 640;
  int height = 480;
  double horizontal_fov = 1.2217;  // radians (70 degrees)
  double height_above_floor = 1.1;  // metres
  // The row of the horizon as a share of the height from the top: below
  // one half the camera sees more floor, as a lens shifted down does.
  double horizon = 0.4;
  // Standard deviation of the sensor noise, in 8-bit pixel values.
  double noise_sigma = 4.0;
};

struct ViewPose {
  Vec2 position;
  double yaw = 0;  // radians, counter-clockwise from +x
};

struct SceneOptions {
  // Furniture layout and the random details of textures: the building.
  uint32_t seed = 7;
  // Who is about: their clothes and where they walk.
  uint32_t people_seed = 1;
  int people_per_place = 2;
};

class SyntheticScene {
 public:
  // REQUIRES: `floor` made by MakeOfficeFloor with origin_yaw 0.
  SyntheticScene(const SyntheticFloor& floor, const SceneOptions& options);

  // Place 0 is the corridor, place 1 + i the floor's room i.
  int place_count() const { return static_cast<int>(places_.size()); }
  std::string PlaceName(int place) const;
  // The place at p, door openings counted in their room; -1 when none.
  int PlaceAt(Vec2 p) const;
  // The outline of a place: its rectangle with the door opening of a room
  // added, counter-clockwise.
  std::vector<Vec2> PlacePolygon(int place) const;
  // The doors: (corridor, room) pairs with the door's centre.
  struct Door {
    int place_a = 0;
    int place_b = 0;
    Vec2 center;
  };
  const std::vector<Door>& doors() const { return doors_; }
  const SyntheticFloor& floor() const { return floor_; }

  // The view from `pose` at `time` seconds (people move). `noise_seed`
  // draws the sensor noise. Returns a BGR image (CV_8UC3).
  cv::Mat Render(const ViewPose& pose, double time, const Lighting& light,
                 const CameraModel& camera, uint32_t noise_seed) const;

  // True when a disc of `radius` at p is in free space of one place and
  // clear of furniture.
  bool Clear(Vec2 p, double radius) const;

 private:
  struct PlaceLook {
    int palette = 0;
    int texture = 0;
  };
  struct Box {
    Rect footprint;
    double height = 0;
    cv::Vec3f colour;  // linear RGB
  };
  struct Person {
    int place = 0;
    Vec2 center;  // of the loop it walks
    double radius = 0, speed = 0, phase = 0;
    cv::Vec3f shirt, trousers, skin;  // linear RGB
  };

  Vec2 PersonAt(const Person& person, double time) const;
  cv::Vec3f WallAlbedo(int place, double s, double z) const;
  cv::Vec3f FloorAlbedo(int place, double x, double y) const;
  cv::Vec3f CeilingRadiance(double x, double y) const;

  SyntheticFloor floor_;
  SceneOptions options_;
  std::vector<Rect> places_;     // the place rectangles
  std::vector<Rect> openings_;   // per place: its door opening (rooms)
  std::vector<PlaceLook> looks_;
  std::vector<Door> doors_;
  std::vector<Box> boxes_;
  std::vector<Person> people_;
  cv::Mat labels_;  // CV_16S at the floor's resolution: place or -1
};

struct WalkOptions {
  // Waypoints in the rooms, the corridor's lateral offsets and people's
  // timing.
  uint32_t seed = 1;
  // Metres per frame when walking, radians per frame when turning.
  double step = 0.12;
  double turn = 0.2;
  // Random waypoints per room visit.
  int waypoints_per_room = 5;
  // Seconds per frame (people move meanwhile).
  double frame_seconds = 0.25;
};

struct WalkFrame {
  ViewPose pose;
  double time = 0;
  int place = -1;  // the true place (SyntheticScene::PlaceAt)
};

// A walk along the corridor, into every room through its door, around some
// random waypoints there and back out, and back along the corridor; one
// frame per step.
std::vector<WalkFrame> PlanWalk(const SyntheticScene& scene,
                                const WalkOptions& options);

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_SYNTHETIC_VIEWS_H_
