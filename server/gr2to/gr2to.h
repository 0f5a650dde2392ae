// Gr2To: from a 2D occupancy grid to places, doors and walls (thesis
// chapter 4; DESIGN.md section 3).
//
// The stages:
//   1. filtering: isolated cells, sensor speckle, and clutter (small
//      obstacles standing free inside rooms: furniture) are taken out of the
//      obstacles that delimit places;
//   2. distance map and door candidates (Door_min, Door_max, eq. 4.2);
//   3. the Voronoi graph of free space (computed when asked for);
//   4. places and door validation: free space is flooded from the distance
//      map's maxima down (its basins are the circles of the thesis grown to
//      regions); where two basins meet, the meeting point is a neck, and the
//      two stay apart only when the neck is a door: narrow (Door_min to
//      Door_max), bounded by obstacles on both sides, and with space opening
//      out on both sides of it. Corridors (long narrow places) are marked;
//   5. space delimitation: each place gets the 8-vertex polygon of eq. 4.4
//      and its edges become walls, real when over 80% of an edge lies on
//      occupied cells and virtual otherwise.
//
// Thread-safety: Segment is a pure function.
#ifndef HYSELAM_SERVER_GR2TO_GR2TO_H_
#define HYSELAM_SERVER_GR2TO_GR2TO_H_

#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "hyselam/config/options.pb.h"
#include "server/common/geometry.h"
#include "server/gr2to/gridmap_io.h"

namespace hyselam::gr2to {

struct WallSegment {
  Vec2 start;
  Vec2 end;
  // 1 real (over 80% occupied), 0 virtual.
  double existence = 0;
};

struct Place {
  int index = 0;  // k >= 1, its value in the label image
  bool corridor = false;
  int64_t cells = 0;
  double area = 0;  // m²
  Vec2 center;      // centroid of its cells
  // The largest free circle in the place (the thesis' vertex circle).
  Vec2 circle_center;
  double circle_radius = 0;
  // Eq. 4.4: 8 vertices, and the walls along its edges (when asked for).
  std::vector<Vec2> polygon;
  std::vector<WallSegment> walls;
};

struct Door {
  int index = 0;
  Vec2 center;
  double width = 0;  // metres
  // A real door (a narrow passage in a wall) or a virtual one (an opening
  // between places that are apart for another reason).
  bool real = true;
  int place_a = 0;
  int place_b = 0;
  Vec2 jamb_a;
  Vec2 jamb_b;
};

struct VoronoiNode {
  Vec2 position;
  double clearance = 0;  // metres to the nearest obstacle
  int degree = 0;
};
struct VoronoiEdge {
  int node_a = 0;
  int node_b = 0;
  double length = 0;  // metres
};
struct VoronoiGraph {
  std::vector<VoronoiNode> nodes;
  std::vector<VoronoiEdge> edges;
};

struct Result {
  GridFrame frame;
  // CV_16U, the size of the input: 0 where no place, k on the free cells of
  // place k.
  cv::Mat labels;
  // The same, with the clutter that stage 1 took away (furniture standing in
  // a room) labelled as the place it stands in: what a position is looked
  // up in.
  cv::Mat regions;
  std::vector<Place> places;  // places[k - 1].index == k
  std::vector<Door> doors;
  VoronoiGraph voronoi;
  // Cells passing the door-candidate test of stage 2 (when walls or the
  // Voronoi graph were asked for), for rendering and debugging.
  std::vector<Vec2> door_candidates;
  // Every cut considered (door necks, narrow gaps, openings), also those
  // that ended inside one place: for rendering and debugging.
  std::vector<WallSegment> cuts;
  // Seconds spent per stage, in order.
  std::vector<std::pair<std::string, double>> timings;
};

// What to compute beyond the labels and the places' areas and centres.
struct Wanted {
  bool walls = true;
  bool voronoi = true;
};

// Called with a stage name ("filtering", "doors", "voronoi", "places",
// "walls") and the fraction of the work done, in [0, 1].
using ProgressFn = std::function<void(const char* stage, double fraction)>;

// REQUIRES: options with defaults filled (gr2to::WithDefaults).
// INVALID_ARGUMENT for an empty grid or one without free cells.
absl::StatusOr<Result> Segment(const OccupancyGrid& grid, const config::Gr2ToOptions& options,
                               const Wanted& wanted = {}, const ProgressFn& progress = nullptr);

}  // namespace hyselam::gr2to

#endif  // HYSELAM_SERVER_GR2TO_GR2TO_H_
