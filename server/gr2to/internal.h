// Pieces of Gr2To shared between its stages; not part of the engine's API.
#ifndef HYSELAM_SERVER_GR2TO_INTERNAL_H_
#define HYSELAM_SERVER_GR2TO_INTERNAL_H_

#include <opencv2/core.hpp>
#include <vector>

#include "hyselam/config/options.pb.h"
#include "server/gr2to/gr2to.h"

namespace hyselam::gr2to::internal {

// Stage 1. `free` (CV_8U, 255/0) is the input's free space without isolated
// cells and speckle; `open` adds the clutter (small obstacles standing free
// in a room), so that furniture does not shape places.
struct FilteredGrid {
  cv::Mat free;
  cv::Mat open;
  // Open cells never seen (unknown holes inside rooms): they shape places
  // as free space does, and belong to none.
  cv::Mat unseen;
};
FilteredGrid FilterGrid(const OccupancyGrid& grid, const config::Gr2ToOptions& options);

// The geometry of a neck between two places, found around a saddle of the
// distance map.
struct Neck {
  bool found = false;
  cv::Point2f jamb_a, jamb_b;  // obstacle points on either side (cells)
  double width = 0;            // cells, between the jambs
  bool opens_out = false;      // free space widens on both sides
  bool in_wall = false;        // each jamb ends a thin wall along the door line
  // Length of the narrow part along the passage (cells), and the chords
  // across its two ends.
  double depth = 0;
  cv::Point2f end[2][2];
};

// A line across free space that separates two places: a door between its
// jambs, or an opening in a wall. Cell coordinates.
struct Cut {
  enum Kind { kDoor, kNarrow, kOpening };
  cv::Point2f a, b;
  double length = 0;
  Kind kind = kDoor;
};

// Openings in straight walls (see openings.cc).
std::vector<Cut> OpeningCuts(const cv::Mat& open, const config::Gr2ToOptions& options,
                             double resolution);

// Looks for the two obstacle points bounding a passage at `cell` (the
// door's jambs) and checks that free space opens out on both sides of the
// line between them. `open` is the free space (255) the passage is in.
Neck MeasureNeck(const cv::Mat& open, cv::Point cell, double clearance,
                 const config::Gr2ToOptions& options, double resolution);

// Whether free space opens out on both sides of a door line through
// `centre` along `along` (a unit vector): a little past the wall, the free
// chord parallel to the line, not crossing `blockers`, is clearly longer
// than `width` (cells).
bool OpensOut(const cv::Mat& open, cv::Point2f centre, cv::Point2f along, double width,
              double resolution, const std::vector<Cut>& blockers);

// The thesis' door-candidate test (stage 2, eq. 4.2): Door_min/(2 res) <
// d(x, y) < Door_max/(2 res), and two roughly opposite samples of the
// distance map at radius Door_min/(2 res) both exceed d(x, y).
bool IsDoorCandidate(const cv::Mat& distance, cv::Point cell, double d_min, double d_max);

// Stage 5 for one place: the 8-vertex polygon of eq. 4.4 and its walls.
// `labels` (CV_32S) holds region ids, `occupied` (CV_8U) the real
// obstacles.
void DelimitPlace(const cv::Mat& labels, const cv::Mat& occupied, int region,
                  const std::vector<cv::Point2f>& circle_centres,
                  const std::vector<double>& circle_radii, const GridFrame& frame,
                  Place* place);

// Stage 3: the Voronoi graph (skeleton) of `open`, with clearances from
// `distance` (cells).
VoronoiGraph VoronoiOf(const cv::Mat& open, const cv::Mat& distance, const GridFrame& frame);

}  // namespace hyselam::gr2to::internal

#endif  // HYSELAM_SERVER_GR2TO_INTERNAL_H_
