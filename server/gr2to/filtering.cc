// Stage 1 on a 2D grid: the free space places are made of.

#include <opencv2/imgproc.hpp>

#include "server/gr2to/internal.h"

namespace hyselam::gr2to::internal {

FilteredGrid FilterGrid(const OccupancyGrid& grid, const config::Gr2ToOptions& options) {
  const double cell_area = grid.frame.resolution * grid.frame.resolution;
  FilteredGrid out;
  out.free = grid.cells == kFree;

  // Free cells with no free 8-neighbour are noise.
  cv::Mat free_neighbours;
  cv::boxFilter(out.free / 255, free_neighbours, CV_16U, cv::Size(3, 3), cv::Point(-1, -1),
                false, cv::BORDER_CONSTANT);
  out.free.setTo(0, (free_neighbours == 1) & out.free);

  // Obstacle components standing in free space: speckle becomes free,
  // clutter becomes open (free for shaping places, still not a free cell).
  cv::Mat obstacles = out.free == 0;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(obstacles, components, stats, centroids, 8,
                                                 CV_32S);
  const int64_t speckle_cells = static_cast<int64_t>(options.speckle_area() / cell_area);
  const int64_t clutter_cells = static_cast<int64_t>(options.clutter_area() / cell_area);
  const int clutter_extent = static_cast<int>(options.clutter_extent() / grid.frame.resolution);
  std::vector<uint8_t> kind(n, 0);  // 0 structure, 1 speckle, 2 clutter
  std::vector<bool> candidate(n, false);  // small enough to be clutter
  bool any_candidate = false;
  for (int k = 1; k < n; ++k) {
    const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const int64_t area = stats.at<int>(k, cv::CC_STAT_AREA);
    const bool at_edge = x == 0 || y == 0 || x + w == grid.cells.cols || y + h == grid.cells.rows;
    if (at_edge) continue;
    if (area <= speckle_cells) {
      kind[k] = 1;
    } else if (area <= clutter_cells && std::max(w, h) <= clutter_extent) {
      candidate[k] = any_candidate = true;
    }
  }
  // A thin, long piece is a stretch of wall between two doors (straight,
  // or an L or T of walls), not furniture: it stays structure. Across a
  // strip w cells thick, the distances to its border run 1, 2, .., w/2, ..,
  // 1, so w is about 4 * mean - 2; its length is its area over w. Bends do
  // not make such a measure thick, unlike the piece's bounding box.
  if (any_candidate) {
    const double wall_thickness = 0.4 / grid.frame.resolution;
    const double wall_length = 1.0 / grid.frame.resolution;
    for (int k = 1; k < n; ++k) {
      if (!candidate[k]) continue;
      const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT) - 1, stats.at<int>(k, cv::CC_STAT_TOP) - 1,
                         stats.at<int>(k, cv::CC_STAT_WIDTH) + 2,
                         stats.at<int>(k, cv::CC_STAT_HEIGHT) + 2);
      const cv::Mat piece = components(box) == k;
      cv::Mat inside;
      cv::distanceTransform(piece, inside, cv::DIST_L2, cv::DIST_MASK_3);
      const double thickness = std::max(1.0, 4 * cv::mean(inside, piece)[0] - 2);
      const double length = stats.at<int>(k, cv::CC_STAT_AREA) / std::max(1.0, thickness);
      const bool wall_like = thickness <= wall_thickness && length >= wall_length;
      if (!wall_like) kind[k] = 2;
    }
  }
  out.open = out.free.clone();
  for (int r = 0; r < components.rows; ++r) {
    const int* component = components.ptr<int>(r);
    uint8_t* free_row = out.free.ptr<uint8_t>(r);
    uint8_t* open_row = out.open.ptr<uint8_t>(r);
    for (int c = 0; c < components.cols; ++c) {
      const uint8_t k = kind[component[c]];
      if (k == 1) free_row[c] = open_row[c] = 255;
      else if (k == 2) open_row[c] = 255;
    }
  }
  return out;
}

}  // namespace hyselam::gr2to::internal
