// Reading the gridmap formats users already have: ROS map_server YAML with a
// PGM/PNG image, bare PGM/PNG images, nav_msgs/OccupancyGrid arrays and
// OctoMap .bt/.ot trees. Every reader checks sizes and headers before it
// allocates or hands bytes to a third-party decoder, so a corrupt or hostile
// file gets an INVALID_ARGUMENT (or RESOURCE_EXHAUSTED past the cell limit),
// never a crash.
#ifndef HYSELAM_SERVER_GR2TO_GRIDMAP_IO_H_
#define HYSELAM_SERVER_GR2TO_GRIDMAP_IO_H_

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/common/grid_frame.h"

namespace octomap {
class OcTree;
}

namespace hyselam::gr2to {

// Cell values of an OccupancyGrid.
inline constexpr uint8_t kOccupied = 0;
inline constexpr uint8_t kUnknown = 128;
inline constexpr uint8_t kFree = 255;

// A 2D grid in three states. Row 0 of `cells` is the top of the map.
struct OccupancyGrid {
  GridFrame frame;
  cv::Mat cells;  // CV_8U: kOccupied, kUnknown or kFree
};

// The fields of a ROS map_server YAML file.
struct RosMapYaml {
  std::string image;
  double resolution = 0;
  double origin_x = 0, origin_y = 0, origin_yaw = 0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
};

// Parses the YAML map_server reads. INVALID_ARGUMENT naming a missing or bad
// field (image, resolution > 0, finite origin of 2 or 3 numbers,
// thresholds in [0, 1] with free < occupied, mode trinary/scale/raw).
absl::StatusOr<RosMapYaml> ParseRosMapYaml(absl::string_view text);

enum class GridmapFormat {
  kRosYaml,
  kPgm,
  kPng,
  kOctomapBinary,
  kOctomapFull,
  kOccupancyArray,
};
const char* FormatName(GridmapFormat format);

// Recognises PNG, PGM, OctoMap .bt/.ot and ROS YAML text by their first
// bytes. INVALID_ARGUMENT for anything else (an occupancy array has no
// signature: it is only read when asked for).
absl::StatusOr<GridmapFormat> DetectFormat(absl::string_view bytes);

// Width and height of a PNG or PGM from its header, without decoding.
absl::StatusOr<std::pair<int, int>> ImageSize(absl::string_view bytes);

// Decodes a PNG or PGM into 8-bit grey (colour averaged, alpha dropped,
// 16-bit scaled). Refuses images over `max_cells` before decoding.
absl::StatusOr<cv::Mat> DecodeGreyImage(absl::string_view bytes,
                                        int64_t max_cells);

// map_server's reading of an image: occupancy p = (255 - v) / 255 (v / 255
// when negated); p > occupied_thresh occupied, p < free_thresh free,
// unknown between. "scale" and "raw" are read with the same thresholds.
OccupancyGrid GridFromRosImage(const cv::Mat& grey, const RosMapYaml& yaml);

// A bare image: v >= 250 free, v < 128 occupied, unknown between (both
// not free). Origin (0, 0, 0) unless given.
OccupancyGrid GridFromBareImage(const cv::Mat& grey, double resolution,
                                double origin_x = 0, double origin_y = 0,
                                double origin_yaw = 0);

// nav_msgs/OccupancyGrid data: width * height signed bytes, row 0 at the
// bottom, -1 unknown, 0..100 occupancy in percent (>= 65 occupied, <= 19
// free, unknown between).
absl::StatusOr<OccupancyGrid> GridFromOccupancyArray(absl::string_view data,
                                                     int width, int height,
                                                     double resolution,
                                                     double origin_x,
                                                     double origin_y,
                                                     double origin_yaw,
                                                     int64_t max_cells);

// What an OctoMap file's header says.
struct OctreeHeader {
  bool binary = false;
  std::string id;
  int64_t size = 0;  // nodes
  double resolution = 0;
  size_t data_offset = 0;
};

// Parses and checks the header, then walks the node data to check it is
// complete and consistent with the header, before any OctoMap code reads
// it.
absl::StatusOr<OctreeHeader> CheckOctree(absl::string_view bytes);

// Reads an OcTree from .bt or .ot bytes (checked with CheckOctree first).
absl::StatusOr<std::unique_ptr<octomap::OcTree>> ReadOctree(
    absl::string_view bytes);

// Encodes a grid back into the map_server pair: a PGM (254 free, 0
// occupied, 205 unknown) and its YAML naming `image_name`.
std::string EncodePgm(const OccupancyGrid& grid);
std::string EncodeRosYaml(const OccupancyGrid& grid, absl::string_view image_name);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_GRIDMAP_IO_H_
