#include "server/gr2to/compress.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"

namespace hyselam::gr2to {

absl::StatusOr<OccupancyGrid> CompressOctree(const octomap::OcTree& tree,
                                             const config::Gr2ToOptions& options) {
  if (tree.getRoot() == nullptr || tree.size() == 0) {
    return absl::InvalidArgumentError("the OctoMap is empty");
  }
  const double res = tree.getResolution();
  double min_x, min_y, min_z, max_x, max_y, max_z;
  tree.getMetricMin(min_x, min_y, min_z);
  tree.getMetricMax(max_x, max_y, max_z);
  const int64_t cols = static_cast<int64_t>(std::ceil((max_x - min_x) / res - 1e-6));
  const int64_t rows = static_cast<int64_t>(std::ceil((max_y - min_y) / res - 1e-6));
  if (cols <= 0 || rows <= 0) {
    return absl::InvalidArgumentError("the OctoMap has no extent in x or y");
  }
  if (cols * rows > options.max_cells()) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "the OctoMap compresses to ", cols, "x", rows, " cells, over the limit of ",
        options.max_cells()));
  }
  const double band_low = std::max(options.zmin(), min_z);
  const double band_high = std::min(options.zmax(), max_z);
  if (!(band_low < band_high)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the height band [", options.zmin(), ", ", options.zmax(),
        "] m misses the OctoMap, which spans z in [", min_z, ", ", max_z, "]"));
  }
  const int band_voxels = std::max(1, static_cast<int>(std::lround((band_high - band_low) / res)));
  const int nf_max = options.nf_max() > 0 ? options.nf_max() : band_voxels / 2;
  const int no_min = options.no_min();

  std::vector<uint16_t> occupied(static_cast<size_t>(cols * rows), 0);
  std::vector<uint16_t> free(static_cast<size_t>(cols * rows), 0);
  const octomap::point3d bbx_min(min_x, min_y, band_low);
  const octomap::point3d bbx_max(max_x, max_y, band_high);
  for (auto it = tree.begin_leafs_bbx(bbx_min, bbx_max), end = tree.end_leafs_bbx();
       it != end; ++it) {
    const double p = it->getOccupancy();
    const bool is_occupied = p > options.p_min();
    const bool is_free = p < options.p_max();
    if (!is_occupied && !is_free) continue;
    const double size = it.getSize();
    const octomap::point3d centre = it.getCoordinate();
    // A coarse leaf stands for size/res voxels along each axis.
    const int span = std::max(1, static_cast<int>(std::lround(size / res)));
    const double x0 = centre.x() - size / 2, y0 = centre.y() - size / 2,
                 z0 = centre.z() - size / 2;
    int z_count = 0;
    for (int k = 0; k < span; ++k) {
      const double z = z0 + (k + 0.5) * res;
      if (z >= band_low && z <= band_high) ++z_count;
    }
    if (z_count == 0) continue;
    for (int i = 0; i < span; ++i) {
      const int64_t col = static_cast<int64_t>(std::floor((x0 + (i + 0.5) * res - min_x) / res));
      if (col < 0 || col >= cols) continue;
      for (int j = 0; j < span; ++j) {
        const int64_t row_from_bottom =
            static_cast<int64_t>(std::floor((y0 + (j + 0.5) * res - min_y) / res));
        if (row_from_bottom < 0 || row_from_bottom >= rows) continue;
        const size_t index = static_cast<size_t>((rows - 1 - row_from_bottom) * cols + col);
        auto& counter = is_occupied ? occupied[index] : free[index];
        counter = static_cast<uint16_t>(std::min(65535, counter + z_count));
      }
    }
  }

  OccupancyGrid grid;
  grid.frame = {static_cast<int>(cols), static_cast<int>(rows), res, min_x, min_y, 0};
  grid.cells.create(static_cast<int>(rows), static_cast<int>(cols), CV_8U);
  for (int64_t r = 0; r < rows; ++r) {
    uint8_t* out = grid.cells.ptr<uint8_t>(static_cast<int>(r));
    for (int64_t c = 0; c < cols; ++c) {
      const size_t index = static_cast<size_t>(r * cols + c);
      const int no = occupied[index], nf = free[index];
      // Eq. 4.1 (with the labels the seed swaps put right).
      out[c] = (no > no_min && nf < nf_max) ? kOccupied
               : nf > nf_max                ? kFree
                                            : kUnknown;
    }
  }
  RemoveIsolatedCells(grid.cells);
  return grid;
}

void RemoveIsolatedCells(cv::Mat& cells) {
  const cv::Mat source = cells.clone();
  const int rows = cells.rows, cols = cells.cols;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const uint8_t v = source.at<uint8_t>(r, c);
      if (v == kUnknown) continue;
      bool has_same = false;
      for (int dr = -1; dr <= 1 && !has_same; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= rows || cc >= cols) continue;
          if (source.at<uint8_t>(rr, cc) == v) {
            has_same = true;
            break;
          }
        }
      }
      if (!has_same) cells.at<uint8_t>(r, c) = v == kOccupied ? kFree : kUnknown;
    }
  }
}

}  // namespace hyselam::gr2to
