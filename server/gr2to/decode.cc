#include "server/gr2to/decode.h"

#include <octomap/OcTree.h>

#include <cmath>

#include "absl/strings/str_cat.h"
#include "server/common/status_macros.h"
#include "server/gr2to/compress.h"

namespace hyselam::gr2to {
namespace {

absl::Status CheckResolution(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("the resolution must be a finite number > 0, not ", resolution));
  }
  if (resolution < 1e-4 || resolution > 100) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the resolution ", resolution, " m/cell is outside [0.0001, 100]"));
  }
  return absl::OkStatus();
}

absl::Status CheckOrigin(double x, double y, double yaw) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
    return absl::InvalidArgumentError("the origin must be finite numbers");
  }
  return absl::OkStatus();
}

absl::Status CheckHasFreeSpace(const OccupancyGrid& grid) {
  if (cv::countNonZero(grid.cells == kFree) == 0) {
    return absl::InvalidArgumentError("the map has no free space: nothing to segment");
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<DecodedGridmap> DecodeGridmap(const GridmapSource& source,
                                             const config::Gr2ToOptions& options) {
  DecodedGridmap decoded;
  const int64_t max_cells = options.max_cells() > 0 ? options.max_cells() : 100'000'000;
  const double resolution = source.resolution == 0 ? 0.05 : source.resolution;
  if (source.occupancy_array) {
    RETURN_IF_ERROR(CheckResolution(resolution));
    RETURN_IF_ERROR(CheckOrigin(source.origin_x, source.origin_y, source.origin_yaw));
    decoded.format = GridmapFormat::kOccupancyArray;
    ASSIGN_OR_RETURN(decoded.grid,
                     GridFromOccupancyArray(source.data, source.width, source.height,
                                            resolution, source.origin_x, source.origin_y,
                                            source.origin_yaw, max_cells));
    RETURN_IF_ERROR(CheckHasFreeSpace(decoded.grid));
    return decoded;
  }
  if (!source.yaml.empty()) {
    ASSIGN_OR_RETURN(decoded.yaml, ParseRosMapYaml(source.yaml));
    if (source.data.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the map YAML names the image '", decoded.yaml.image, "' but no image was sent"));
    }
  }
  ASSIGN_OR_RETURN(const GridmapFormat format, DetectFormat(source.data));
  switch (format) {
    case GridmapFormat::kPng:
    case GridmapFormat::kPgm: {
      decoded.image_encoding = format == GridmapFormat::kPng ? "png" : "pgm";
      ASSIGN_OR_RETURN(cv::Mat grey, DecodeGreyImage(source.data, max_cells));
      if (!source.yaml.empty()) {
        decoded.format = GridmapFormat::kRosYaml;
        decoded.grid = GridFromRosImage(grey, decoded.yaml);
      } else {
        RETURN_IF_ERROR(CheckResolution(resolution));
        RETURN_IF_ERROR(CheckOrigin(source.origin_x, source.origin_y, source.origin_yaw));
        decoded.format = format;
        decoded.grid = GridFromBareImage(grey, resolution, source.origin_x,
                                         source.origin_y, source.origin_yaw);
      }
      break;
    }
    case GridmapFormat::kOctomapBinary:
    case GridmapFormat::kOctomapFull: {
      if (!source.yaml.empty()) {
        return absl::InvalidArgumentError("a map YAML must name a PGM or PNG image");
      }
      decoded.format = format;
      ASSIGN_OR_RETURN(std::unique_ptr<octomap::OcTree> tree, ReadOctree(source.data));
      decoded.octree_resolution = tree->getResolution();
      tree->getMetricMin(decoded.octree_min[0], decoded.octree_min[1], decoded.octree_min[2]);
      tree->getMetricMax(decoded.octree_max[0], decoded.octree_max[1], decoded.octree_max[2]);
      ASSIGN_OR_RETURN(decoded.grid, CompressOctree(*tree, options));
      break;
    }
    case GridmapFormat::kRosYaml:
      return absl::InvalidArgumentError(
          "this is a map YAML: send its text as the YAML and its image as the data");
    case GridmapFormat::kOccupancyArray:
      return absl::InvalidArgumentError("unexpected occupancy array");
  }
  RETURN_IF_ERROR(CheckHasFreeSpace(decoded.grid));
  return decoded;
}

}  // namespace hyselam::gr2to
