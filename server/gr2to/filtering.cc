// Stage 1 on a 2D grid: the free space places are made of.

#include <opencv2/imgproc.hpp>

#include "server/gr2to/internal.h"

namespace hyselam::gr2to::internal {
namespace {

// Whether component k (of connectedComponentsWithStats) reaches the edge
// of a cols x rows image: the outside of the map, not something in it.
bool TouchesEdge(const cv::Mat& stats, int k, int cols, int rows) {
  const int x = stats.at<int>(k, cv::CC_STAT_LEFT),
            y = stats.at<int>(k, cv::CC_STAT_TOP);
  const int w = stats.at<int>(k, cv::CC_STAT_WIDTH),
            h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
  return x == 0 || y == 0 || x + w == cols || y + h == rows;
}

// A thin, long piece is a stretch of wall (drawn in grey on some maps), not
// a hole: across a strip w cells thick, the distances to its border run 1,
// 2, .., w/2, .., 1, so w is about 4 * mean - 2; its length is its area
// over w. Bends do not make such a measure thick, unlike a bounding box.
bool IsWallLike(const cv::Mat& components, const cv::Mat& stats, int k,
                double resolution) {
  const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT) - 1,
                     stats.at<int>(k, cv::CC_STAT_TOP) - 1,
                     stats.at<int>(k, cv::CC_STAT_WIDTH) + 2,
                     stats.at<int>(k, cv::CC_STAT_HEIGHT) + 2);
  const cv::Rect inside_image =
      box & cv::Rect(0, 0, components.cols, components.rows);
  const cv::Mat piece = components(inside_image) == k;
  cv::Mat inside;
  cv::distanceTransform(piece, inside, cv::DIST_L2, cv::DIST_MASK_3);
  const double thickness = std::max(1.0, 4 * cv::mean(inside, piece)[0] - 2);
  const double length =
      stats.at<int>(k, cv::CC_STAT_AREA) / std::max(1.0, thickness);
  return thickness <= 0.4 / resolution && length >= 1.0 / resolution;
}

// A robot's map has holes of unknown cells inside its rooms: under a
// table, behind a chair, where the scan never reached. A hole that free
// space surrounds (most of its rim free, away from the map's edge) is part
// of the room around it: it shapes places as free space does. Holes are no
// bigger than clutter, and not walls drawn in grey. Unknown space walled in
// (an unexplored room, the outside) keeps shaping places.
cv::Mat UnseenHoles(const cv::Mat& cells, const config::Gr2ToOptions& options,
                    double resolution) {
  cv::Mat holes(cells.size(), CV_8U, cv::Scalar(0));
  const cv::Mat unknown = cells == kUnknown;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(unknown, components, stats,
                                                 centroids, 4, CV_32S);
  if (n <= 1) return holes;
  const int rows = cells.rows, cols = cells.cols;
  // Candidates by size first: the outside, one big component, is skipped
  // without looking at its rim.
  std::vector<uint8_t> candidate(n, 0);
  bool any = false;
  for (int k = 1; k < n; ++k) {
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH),
              h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const bool at_edge = TouchesEdge(stats, k, cols, rows);
    const double area =
        stats.at<int>(k, cv::CC_STAT_AREA) * resolution * resolution;
    if (at_edge || area > options.clutter_area() ||
        std::max(w, h) * resolution > options.clutter_extent()) {
      continue;
    }
    candidate[k] = 1;
    any = true;
  }
  if (!any) return holes;
  std::vector<int64_t> rim_free(n, 0), rim_occupied(n, 0);
  auto count_rim = [&](int k, uint8_t cell) {
    if (cell == kFree)
      ++rim_free[k];
    else if (cell == kOccupied)
      ++rim_occupied[k];
  };
  // Candidates never touch the map's edge: their neighbours are inside.
  for (int r = 1; r + 1 < rows; ++r) {
    const int* component = components.ptr<int>(r);
    const uint8_t* above = cells.ptr<uint8_t>(r - 1);
    const uint8_t* row = cells.ptr<uint8_t>(r);
    const uint8_t* below = cells.ptr<uint8_t>(r + 1);
    for (int c = 1; c + 1 < cols; ++c) {
      const int k = component[c];
      if (!candidate[k]) continue;
      count_rim(k, row[c - 1]);
      count_rim(k, row[c + 1]);
      count_rim(k, above[c]);
      count_rim(k, below[c]);
    }
  }
  for (int k = 1; k < n; ++k) {
    if (!candidate[k] || rim_free[k] <= rim_occupied[k] ||
        IsWallLike(components, stats, k, resolution)) {
      continue;
    }
    const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT),
                       stats.at<int>(k, cv::CC_STAT_TOP),
                       stats.at<int>(k, cv::CC_STAT_WIDTH),
                       stats.at<int>(k, cv::CC_STAT_HEIGHT));
    holes(box).setTo(255, components(box) == k);
  }
  return holes;
}

}  // namespace

FilteredGrid FilterGrid(const OccupancyGrid& grid,
                        const config::Gr2ToOptions& options) {
  const double cell_area = grid.frame.resolution * grid.frame.resolution;
  FilteredGrid out;
  out.free = grid.cells == kFree;

  // Free cells with no free 8-neighbour are noise.
  cv::Mat free_neighbours;
  cv::boxFilter(out.free / 255, free_neighbours, CV_16U, cv::Size(3, 3),
                cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  out.free.setTo(0, (free_neighbours == 1) & out.free);

  // Obstacle components standing in free space: speckle becomes free,
  // clutter becomes open (free for shaping places, still not a free cell).
  cv::Mat obstacles = out.free == 0;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(obstacles, components, stats,
                                                 centroids, 8, CV_32S);
  const int64_t speckle_cells =
      static_cast<int64_t>(options.speckle_area() / cell_area);
  const int64_t clutter_cells =
      static_cast<int64_t>(options.clutter_area() / cell_area);
  const int clutter_extent =
      static_cast<int>(options.clutter_extent() / grid.frame.resolution);
  std::vector<uint8_t> kind(n, 0);        // 0 structure, 1 speckle, 2 clutter
  std::vector<bool> candidate(n, false);  // small enough to be clutter
  bool any_candidate = false;
  for (int k = 1; k < n; ++k) {
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH),
              h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    const int64_t area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (TouchesEdge(stats, k, grid.cells.cols, grid.cells.rows)) continue;
    if (area <= speckle_cells) {
      kind[k] = 1;
    } else if (area <= clutter_cells && std::max(w, h) <= clutter_extent) {
      candidate[k] = any_candidate = true;
    }
  }
  // A thin, long piece is a stretch of wall between two doors (straight,
  // or an L or T of walls), not furniture: it stays structure.
  for (int k = 1; any_candidate && k < n; ++k) {
    if (candidate[k] &&
        !IsWallLike(components, stats, k, grid.frame.resolution))
      kind[k] = 2;
  }
  out.open = out.free.clone();
  for (int r = 0; r < components.rows; ++r) {
    const int* component = components.ptr<int>(r);
    uint8_t* free_row = out.free.ptr<uint8_t>(r);
    uint8_t* open_row = out.open.ptr<uint8_t>(r);
    for (int c = 0; c < components.cols; ++c) {
      const uint8_t k = kind[component[c]];
      if (k == 1)
        free_row[c] = open_row[c] = 255;
      else if (k == 2)
        open_row[c] = 255;
    }
  }
  // Holes that are not clutter already shape places but are not theirs.
  const cv::Mat holes = UnseenHoles(grid.cells, options, grid.frame.resolution);
  out.unseen = holes & (out.open == 0);
  out.open.setTo(255, holes);
  return out;
}

}  // namespace hyselam::gr2to::internal
