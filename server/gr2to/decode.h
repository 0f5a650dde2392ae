// From uploaded bytes to the 2D occupancy grid Gr2To works on, whatever the
// format: ROS YAML + image, bare image, occupancy array, OctoMap (compressed
// to 2D by stage 1).
#ifndef HYSELAM_SERVER_GR2TO_DECODE_H_
#define HYSELAM_SERVER_GR2TO_DECODE_H_

#include <string>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "server/gr2to/gridmap_io.h"

namespace hyselam::gr2to {

struct GridmapSource {
  // The ROS YAML text, when `data` is the image it names.
  std::string yaml;
  // The file: image, octree or occupancy array bytes.
  std::string data;
  // Read `data` as a nav_msgs/OccupancyGrid array of width x height.
  bool occupancy_array = false;
  int width = 0;
  int height = 0;
  // For bare images and arrays: metres per cell (0 means 0.05) and the
  // lower-left cell's pose.
  double resolution = 0;
  double origin_x = 0;
  double origin_y = 0;
  double origin_yaw = 0;
};

struct DecodedGridmap {
  GridmapFormat format = GridmapFormat::kPng;
  std::string image_encoding;  // "pgm" / "png" for images
  RosMapYaml yaml;             // for kRosYaml
  OccupancyGrid grid;
  // For OctoMaps: the tree's resolution and bounding box.
  double octree_resolution = 0;
  double octree_min[3] = {0, 0, 0};
  double octree_max[3] = {0, 0, 0};
};

// Decodes and checks everything: INVALID_ARGUMENT naming the problem (bad
// YAML, corrupt image, bad resolution or origin, an OctoMap that fails its
// checks, no free cell at all), RESOURCE_EXHAUSTED over the cell limit.
absl::StatusOr<DecodedGridmap> DecodeGridmap(const GridmapSource& source,
                                             const config::Gr2ToOptions& options);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_DECODE_H_
