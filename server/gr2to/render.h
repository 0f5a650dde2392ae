// Pictures of segmented maps: each place coloured, doors and walls drawn,
// names written where known.
#ifndef HYSELAM_SERVER_GR2TO_RENDER_H_
#define HYSELAM_SERVER_GR2TO_RENDER_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "server/gr2to/gr2to.h"

namespace hyselam::gr2to {

struct RenderPlace {
  int index = 0;  // the label k of its cells (a place may have several)
  std::vector<int> labels;
  std::string name;
  Vec2 center;
  std::vector<WallSegment> walls;
};

struct RenderInput {
  const OccupancyGrid* grid = nullptr;
  const cv::Mat* labels = nullptr;  // CV_16U
  std::vector<RenderPlace> places;
  std::vector<Door> doors;
  const VoronoiGraph* voronoi = nullptr;
  // Debugging: every cut considered, coloured by kind (existence 1 door,
  // 0.5 opening, 0.25 narrow gap).
  std::vector<WallSegment> cuts;
};

// A BGR picture, scaled up for small maps so that names stay readable.
cv::Mat Render(const RenderInput& input);

// The grid alone, one pixel per cell, grey as map_server writes it (free
// 254, unknown 205, occupied 0), row 0 at the top.
cv::Mat GridPicture(const OccupancyGrid& grid);

// The render input of a fresh segmentation (places unnamed, "k" shown).
RenderInput RenderInputOf(const OccupancyGrid& grid, const Result& result, bool voronoi,
                          bool cuts = false);

// PNG bytes with fast compression.
std::string EncodePng(const cv::Mat& image);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_RENDER_H_
