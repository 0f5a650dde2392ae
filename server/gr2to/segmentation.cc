// Gr2To's driver: stages 1 to 5 (see gr2to.h).

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "server/gr2to/gr2to.h"
#include "server/gr2to/internal.h"

namespace hyselam::gr2to {
namespace {

using internal::FilteredGrid;

// Union-find over basin ids.
class DisjointSets {
 public:
  int Add() {
    parent_.push_back(static_cast<int>(parent_.size()));
    return parent_.back();
  }
  int Find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // Makes `into` the root of both.
  void Join(int into, int other) { parent_[Find(other)] = Find(into); }
  int size() const { return static_cast<int>(parent_.size()); }

 private:
  std::vector<int> parent_;
};

// Where two basins touch: the highest touching cell is the neck (the
// saddle of the distance map between them).
struct Contact {
  float saddle = -1;
  int cell = -1;
  int length = 0;  // cells along the boundary
};

uint64_t PairKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

struct Basins {
  cv::Mat id;  // CV_32S: basin of each open cell (after Find), -1 elsewhere
  std::vector<float> peak;
  std::vector<int> peak_cell;
  DisjointSets sets;
  std::unordered_map<uint64_t, Contact> contacts;  // keyed by root pairs
};

// Floods the open cells from the distance map's maxima down. Basins whose
// meeting point is less than `persistence` below the lower peak are bumps
// of one space and are joined as they meet.
Basins Flood(const cv::Mat& open, const cv::Mat& distance, float persistence) {
  const int rows = open.rows, cols = open.cols;
  Basins basins;
  basins.id = cv::Mat(rows, cols, CV_32S, cv::Scalar(-1));
  // Counting sort of the open cells by distance, 1/16 cell levels, highest
  // first; ties in scan order, so the result is deterministic.
  double max_distance = 0;
  cv::minMaxLoc(distance, nullptr, &max_distance);
  const int levels = static_cast<int>(max_distance * 16) + 2;
  std::vector<int> count(levels + 1, 0);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* o = open.ptr<uint8_t>(r);
    const float* d = distance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      if (o[c]) ++count[levels - 1 - static_cast<int>(d[c] * 16)];
    }
  }
  std::vector<int> start(levels + 1, 0);
  for (int l = 0; l < levels; ++l) start[l + 1] = start[l] + count[l];
  std::vector<int> order(start[levels]);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* o = open.ptr<uint8_t>(r);
    const float* d = distance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      if (o[c]) order[start[levels - 1 - static_cast<int>(d[c] * 16)]++] = r * cols + c;
    }
  }

  int* id = basins.id.ptr<int>();
  const float* dist = distance.ptr<float>();
  int roots[8];
  for (int cell : order) {
    const int r = cell / cols, c = cell % cols;
    const float d = dist[cell];
    int n = 0;
    for (int dr = -1; dr <= 1; ++dr) {
      const int rr = r + dr;
      if (rr < 0 || rr >= rows) continue;
      for (int dc = -1; dc <= 1; ++dc) {
        const int cc = c + dc;
        if ((dr == 0 && dc == 0) || cc < 0 || cc >= cols) continue;
        const int neighbour = id[rr * cols + cc];
        if (neighbour < 0) continue;
        const int root = basins.sets.Find(neighbour);
        if (std::find(roots, roots + n, root) == roots + n) roots[n++] = root;
      }
    }
    if (n == 0) {
      id[cell] = basins.sets.Add();
      basins.peak.push_back(d);
      basins.peak_cell.push_back(cell);
      continue;
    }
    // The highest basin takes the cell; the others meet it here.
    for (int i = 1; i < n; ++i) {  // insertion sort: at most 8
      for (int j = i; j > 0; --j) {
        const int a = roots[j - 1], b = roots[j];
        const bool before = basins.peak[b] != basins.peak[a] ? basins.peak[b] > basins.peak[a]
                                                             : b < a;
        if (!before) break;
        std::swap(roots[j - 1], roots[j]);
      }
    }
    int owner = roots[0];
    for (int k = 1; k < n; ++k) {
      const int a = basins.sets.Find(owner), b = basins.sets.Find(roots[k]);
      if (a == b) continue;
      const float lower_peak = std::min(basins.peak[a], basins.peak[b]);
      if (lower_peak - d < persistence) {
        const int high = basins.peak[a] >= basins.peak[b] ? a : b;
        basins.sets.Join(high, high == a ? b : a);
        owner = high;
        continue;
      }
      Contact& contact = basins.contacts[PairKey(a, b)];
      if (d > contact.saddle) {
        contact.saddle = d;
        contact.cell = cell;
      }
      ++contact.length;
    }
    id[cell] = basins.sets.Find(owner);
  }
  // Contacts recorded between basins that were joined later: re-key them by
  // the final roots, keeping the highest saddle.
  std::unordered_map<uint64_t, Contact> merged;
  for (const auto& [key, contact] : basins.contacts) {
    const int a = basins.sets.Find(static_cast<int>(key >> 32));
    const int b = basins.sets.Find(static_cast<int>(key & 0xffffffffu));
    if (a == b) continue;
    Contact& into = merged[PairKey(a, b)];
    if (contact.saddle > into.saddle) {
      into.saddle = contact.saddle;
      into.cell = contact.cell;
    }
    into.length += contact.length;
  }
  basins.contacts = std::move(merged);
  for (int k = 0, total = rows * cols; k < total; ++k) {
    if (id[k] >= 0) id[k] = basins.sets.Find(id[k]);
  }
  return basins;
}

struct Edge {
  int a = 0, b = 0;
  Contact contact;
  bool door = false;
  bool apart = false;  // too narrow to pass: neither joined nor a door
  internal::Neck neck;
};

}  // namespace

absl::StatusOr<Result> Segment(const OccupancyGrid& grid, const config::Gr2ToOptions& options,
                               const Wanted& wanted, const ProgressFn& progress) {
  auto report = [&](const char* stage, double fraction) {
    if (progress) progress(stage, fraction);
  };
  if (grid.cells.empty() || grid.cells.type() != CV_8U) {
    return absl::InvalidArgumentError("the grid is empty");
  }
  if (!(grid.frame.resolution > 0) || grid.frame.width != grid.cells.cols ||
      grid.frame.height != grid.cells.rows) {
    return absl::InvalidArgumentError("the grid's frame does not match its cells");
  }
  const double res = grid.frame.resolution;
  const int rows = grid.cells.rows, cols = grid.cells.cols;

  // Stage 1.
  report("filtering", 0);
  const FilteredGrid filtered = internal::FilterGrid(grid, options);
  if (cv::countNonZero(filtered.free) == 0) {
    return absl::InvalidArgumentError("the map has no free space: nothing to segment");
  }

  // Stage 2: the distance map.
  report("doors", 0.15);
  cv::Mat distance;
  cv::distanceTransform(filtered.open, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double door_min = options.door_min() / res;  // cells
  const double door_max = options.door_max() / res;

  // Stage 4: basins, then the necks between them that are doors.
  report("places", 0.3);
  const float persistence = static_cast<float>(std::max(1.5, 0.1 / res));
  Basins basins = Flood(filtered.open, distance, persistence);
  std::vector<Edge> edges;
  edges.reserve(basins.contacts.size());
  for (const auto& [key, contact] : basins.contacts) {
    Edge edge;
    edge.a = static_cast<int>(key >> 32);
    edge.b = static_cast<int>(key & 0xffffffffu);
    edge.contact = contact;
    edges.push_back(edge);
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    if (x.contact.saddle != y.contact.saddle) return x.contact.saddle > y.contact.saddle;
    return x.contact.cell < y.contact.cell;
  });
  DisjointSets regions;
  for (int k = 0; k < basins.sets.size(); ++k) regions.Add();
  for (Edge& edge : edges) {
    // A neck narrower than any door is no way through (two walls nearly
    // meeting): the places on either side stay apart, without a door.
    const double width = 2 * edge.contact.saddle;
    if (width <= door_min) {
      edge.apart = true;
      continue;
    }
    if (width <= door_max * 1.05) {
      const cv::Point cell(edge.contact.cell % cols, edge.contact.cell / cols);
      edge.neck = internal::MeasureNeck(filtered.open, cell, edge.contact.saddle, options, res);
      edge.door = edge.neck.found && edge.neck.opens_out && edge.neck.width >= door_min * 0.85 &&
                  edge.neck.width <= door_max * 1.1;
    }
    if (getenv("GR2TO_DEBUG")) fprintf(stderr, "edge %d-%d saddle %.1f at (%d,%d) peaks %.1f %.1f len %d found %d width %.1f open %d door %d\n", edge.a, edge.b, edge.contact.saddle, edge.contact.cell % cols, edge.contact.cell / cols, basins.peak[edge.a], basins.peak[edge.b], edge.contact.length, edge.neck.found, edge.neck.width, edge.neck.opens_out, edge.door);
    if (!edge.door) regions.Join(edge.a, edge.b);
  }

  // Areas of the regions, to fold places too small to be one into their
  // best-connected neighbour.
  int* basin_of = basins.id.ptr<int>();
  std::vector<int64_t> area(basins.sets.size(), 0);
  for (int k = 0, total = rows * cols; k < total; ++k) {
    if (basin_of[k] >= 0) ++area[regions.Find(basin_of[k])];
  }
  const int64_t min_cells = static_cast<int64_t>(options.min_place_area() / (res * res));
  for (bool changed = true; changed;) {
    changed = false;
    for (const Edge& edge : edges) {
      const int a = regions.Find(edge.a), b = regions.Find(edge.b);
      if (a == b) continue;
      if (area[a] < min_cells || area[b] < min_cells) {
        const int big = area[a] >= area[b] ? a : b, small = big == a ? b : a;
        regions.Join(big, small);
        area[big] += area[small];
        area[small] = 0;
        changed = true;
      }
    }
  }

  // Labels 1..K in scan order of the regions' first free cell.
  Result result;
  result.frame = grid.frame;
  result.labels = cv::Mat(rows, cols, CV_16U, cv::Scalar(0));
  std::vector<int> label_of(basins.sets.size(), -1);  // region root -> k
  cv::Mat region_map(rows, cols, CV_32S, cv::Scalar(0));  // k on open cells
  int places = 0;
  for (int r = 0; r < rows; ++r) {
    const uint8_t* free = filtered.free.ptr<uint8_t>(r);
    const uint8_t* open = filtered.open.ptr<uint8_t>(r);
    uint16_t* out = result.labels.ptr<uint16_t>(r);
    int* region = region_map.ptr<int>(r);
    for (int c = 0; c < cols; ++c) {
      if (!open[c]) continue;
      const int root = regions.Find(basin_of[r * cols + c]);
      if (area[root] < min_cells) continue;  // an isolated scrap of free space
      if (label_of[root] < 0) {
        if (places >= 65535) {
          return absl::ResourceExhaustedError("the map has more than 65535 places");
        }
        label_of[root] = ++places;
      }
      region[c] = label_of[root];
      if (free[c]) out[c] = static_cast<uint16_t>(label_of[root]);
    }
  }

  // Per place: cells, area, centre, the largest circle, clearance stats.
  result.places.resize(places);
  std::vector<double> sum_x(places, 0), sum_y(places, 0), sum_d(places, 0);
  std::vector<int64_t> open_cells(places, 0);
  std::vector<cv::Point> circle(places);
  std::vector<float> radius(places, -1);
  for (int r = 0; r < rows; ++r) {
    const uint16_t* label = result.labels.ptr<uint16_t>(r);
    const int* region = region_map.ptr<int>(r);
    const float* d = distance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const int k = region[c] - 1;
      if (k < 0) continue;
      ++open_cells[k];
      sum_d[k] += d[c];
      if (d[c] > radius[k]) {
        radius[k] = d[c];
        circle[k] = {c, r};
      }
      if (label[c]) {
        ++result.places[k].cells;
        sum_x[k] += c + 0.5;
        sum_y[k] += r + 0.5;
      }
    }
  }

  // Doors between different places.
  std::vector<int> doors_of(places, 0);
  {
    std::unordered_map<uint64_t, std::vector<int>> by_pair;
    for (const Edge& edge : edges) {
      if (!edge.door) continue;
      const int ra = regions.Find(edge.a), rb = regions.Find(edge.b);
      if (ra == rb || label_of[ra] < 0 || label_of[rb] < 0) continue;
      Door door;
      door.place_a = std::min(label_of[ra], label_of[rb]);
      door.place_b = std::max(label_of[ra], label_of[rb]);
      const cv::Point cell(edge.contact.cell % cols, edge.contact.cell / cols);
      door.center = grid.frame.CellPoint(cell.x + 0.5, cell.y + 0.5);
      door.jamb_a = grid.frame.CellPoint(edge.neck.jamb_a.x, edge.neck.jamb_a.y);
      door.jamb_b = grid.frame.CellPoint(edge.neck.jamb_b.x, edge.neck.jamb_b.y);
      door.width = edge.neck.width * res;
      door.real = true;
      // Two necks of one doorway (a wide door seen twice) make one door.
      std::vector<int>& same = by_pair[PairKey(door.place_a, door.place_b)];
      bool duplicate = false;
      for (int other : same) {
        if (Distance(result.doors[other].center, door.center) < 1.0) duplicate = true;
      }
      if (duplicate) continue;
      same.push_back(static_cast<int>(result.doors.size()));
      door.index = static_cast<int>(result.doors.size()) + 1;
      ++doors_of[door.place_a - 1];
      ++doors_of[door.place_b - 1];
      result.doors.push_back(door);
    }
  }

  for (int k = 0; k < places; ++k) {
    Place& place = result.places[k];
    place.index = k + 1;
    place.area = place.cells * res * res;
    place.center = place.cells > 0 ? grid.frame.CellPoint(sum_x[k] / place.cells,
                                                          sum_y[k] / place.cells)
                                   : grid.frame.CellPoint(circle[k].x + 0.5, circle[k].y + 0.5);
    place.circle_center = grid.frame.CellPoint(circle[k].x + 0.5, circle[k].y + 0.5);
    place.circle_radius = radius[k] * res;
    // A corridor is long for its width; the mean clearance of a strip is a
    // quarter of its width.
    const double width = 4 * (sum_d[k] / std::max<int64_t>(1, open_cells[k])) * res;
    const double aspect = open_cells[k] * res * res / std::max(1e-9, width * width);
    place.corridor = aspect >= 5 || (aspect >= 3 && doors_of[k] >= 3);
  }

  // Stage 5: delimitation and walls.
  if (wanted.walls) {
    report("walls", 0.7);
    const cv::Mat occupied = grid.cells == kOccupied;
    std::vector<cv::Point2f> centres(places);
    std::vector<double> radii(places);
    for (int k = 0; k < places; ++k) {
      centres[k] = cv::Point2f(circle[k].x + 0.5f, circle[k].y + 0.5f);
      radii[k] = radius[k];
    }
    for (int k = 0; k < places; ++k) {
      internal::DelimitPlace(region_map, occupied, k + 1, centres, radii, grid.frame,
                             &result.places[k]);
    }
  }
  if (wanted.walls || wanted.voronoi) {
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        if (filtered.open.at<uint8_t>(r, c) &&
            internal::IsDoorCandidate(distance, {c, r}, door_min / 2, door_max / 2)) {
          result.door_candidates.push_back(grid.frame.CellPoint(c + 0.5, r + 0.5));
        }
      }
    }
  }
  // Stage 3, when asked for.
  if (wanted.voronoi) {
    report("voronoi", 0.85);
    result.voronoi = internal::VoronoiOf(filtered.open, distance, grid.frame);
  }
  report("done", 1);
  return result;
}

}  // namespace hyselam::gr2to
