// Gr2To's driver: stages 1 to 5 (see gr2to.h).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "server/gr2to/gr2to.h"
#include "server/gr2to/internal.h"

namespace hyselam::gr2to {
namespace {

// Per place (labels 1..places of `regions`), its cells plus the cells its
// region encloses that no place has: the furniture standing in a room. A
// room's area is then its floor as people measure it, wall to wall, not
// the floor the furniture leaves free.
std::vector<int64_t> FootprintCells(const cv::Mat& regions, int places) {
  std::vector<cv::Rect> boxes(places);
  std::vector<int64_t> cells(places, 0);
  std::vector<bool> seen(places, false);
  for (int r = 0; r < regions.rows; ++r) {
    const uint16_t* row = regions.ptr<uint16_t>(r);
    for (int c = 0; c < regions.cols; ++c) {
      const int k = row[c];
      if (k == 0) continue;
      ++cells[k - 1];
      cv::Rect& box = boxes[k - 1];
      if (!seen[k - 1]) {
        box = cv::Rect(c, r, 1, 1);
        seen[k - 1] = true;
      } else {
        box |= cv::Rect(c, r, 1, 1);
      }
    }
  }
  for (int i = 0; i < places; ++i) {
    if (!seen[i]) continue;
    // The box with a margin of one cell, 255 where another label or none:
    // what the flood from the margin cannot reach is enclosed by place i.
    const cv::Rect& box = boxes[i];
    cv::Mat outside(box.height + 2, box.width + 2, CV_8U, cv::Scalar(255));
    for (int r = 0; r < box.height; ++r) {
      const uint16_t* row = regions.ptr<uint16_t>(box.y + r) + box.x;
      uint8_t* out = outside.ptr<uint8_t>(r + 1) + 1;
      for (int c = 0; c < box.width; ++c) {
        if (row[c] == i + 1) out[c] = 0;
      }
    }
    cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(128), nullptr, cv::Scalar(0),
                  cv::Scalar(0), 8);
    for (int r = 0; r < box.height; ++r) {
      const uint16_t* row = regions.ptr<uint16_t>(box.y + r) + box.x;
      const uint8_t* out = outside.ptr<uint8_t>(r + 1) + 1;
      for (int c = 0; c < box.width; ++c) {
        if (out[c] == 255 && row[c] == 0) ++cells[i];
      }
    }
  }
  return cells;
}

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
  // A one-cell border of -1 spares the bounds checks.
  const int stride = cols + 2;
  std::vector<int> id(static_cast<size_t>(rows + 2) * stride, -1);
  const int offsets[8] = {-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1};

  // Counting sort of the open cells by distance, 1/16 cell levels, highest
  // first; ties in scan order, so the result is deterministic.
  double max_distance = 0;
  cv::minMaxLoc(distance, nullptr, &max_distance);
  const int levels = static_cast<int>(max_distance * 16) + 2;
  std::vector<int> start(levels + 1, 0);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* o = open.ptr<uint8_t>(r);
    const float* d = distance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      if (o[c]) ++start[levels - static_cast<int>(d[c] * 16)];
    }
  }
  for (int l = 0; l < levels; ++l) start[l + 1] += start[l];
  std::vector<int> order(start[levels]);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* o = open.ptr<uint8_t>(r);
    const float* d = distance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      if (o[c]) order[start[levels - 1 - static_cast<int>(d[c] * 16)]++] = (r + 1) * stride + c + 1;
    }
  }

  Basins basins;
  int roots[8];
  for (const int cell : order) {
    const int r = cell / stride - 1, c = cell % stride - 1;
    const float d = distance.at<float>(r, c);
    int n = 0, last = -1;
    for (int k = 0; k < 8; ++k) {
      const int neighbour = id[cell + offsets[k]];
      if (neighbour < 0 || neighbour == last) continue;
      last = neighbour;
      const int root = basins.sets.Find(neighbour);
      bool seen = false;
      for (int i = 0; i < n; ++i) seen |= roots[i] == root;
      if (!seen) roots[n++] = root;
    }
    if (n == 0) {
      id[cell] = basins.sets.Add();
      basins.peak.push_back(d);
      basins.peak_cell.push_back(r * cols + c);
      continue;
    }
    // The highest basin takes the cell; the others meet it here.
    int owner = roots[0];
    for (int i = 1; i < n; ++i) {
      const float po = basins.peak[owner], pi = basins.peak[roots[i]];
      if (pi > po || (pi == po && roots[i] < owner)) owner = roots[i];
    }
    for (int i = 0; i < n; ++i) {
      const int a = basins.sets.Find(owner), b = basins.sets.Find(roots[i]);
      if (a == b) continue;
      if (std::min(basins.peak[a], basins.peak[b]) - d < persistence) {
        // a is the owner's root, the higher peak.
        basins.sets.Join(a, b);
        continue;
      }
      Contact& contact = basins.contacts[PairKey(a, b)];
      if (d > contact.saddle) {
        contact.saddle = d;
        contact.cell = r * cols + c;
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
  return basins;
}

// Draws a cut as a barrier, one cell past each end so that it meets the
// obstacles it joins.
void DrawCut(const internal::Cut& cut, cv::Mat& barrier) {
  const cv::Point2f along = (cut.b - cut.a) / static_cast<float>(std::max(1e-6, cut.length));
  const cv::Point2f a = cut.a - along * 1.5f, b = cut.b + along * 1.5f;
  cv::line(barrier, cv::Point(cvFloor(a.x), cvFloor(a.y)), cv::Point(cvFloor(b.x), cvFloor(b.y)),
           cv::Scalar(0), 1, cv::LINE_8);
}

}  // namespace

absl::StatusOr<Result> Segment(const OccupancyGrid& grid, const config::Gr2ToOptions& options,
                               const Wanted& wanted, const ProgressFn& progress) {
  auto clock = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> timings;
  const char* current = "filtering";
  auto report = [&](const char* stage, double fraction) {
    const auto now = std::chrono::steady_clock::now();
    if (stage != current) {
      timings.emplace_back(current, std::chrono::duration<double>(now - clock).count());
      clock = now;
      current = stage;
    }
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

  // Stage 2: the distance map; doors are necks of it between basins.
  report("doors", 0.15);
  cv::Mat distance;
  cv::distanceTransform(filtered.open, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double door_min = options.door_min() / res;  // cells
  const double door_max = options.door_max() / res;
  const float persistence = static_cast<float>(std::max(1.5, 0.1 / res));
  Basins basins = Flood(filtered.open, distance, persistence);
  std::vector<std::pair<uint64_t, Contact>> contacts(basins.contacts.begin(),
                                                     basins.contacts.end());
  std::sort(contacts.begin(), contacts.end(), [](const auto& x, const auto& y) {
    if (x.second.saddle != y.second.saddle) return x.second.saddle > y.second.saddle;
    return x.second.cell < y.second.cell;
  });
  std::vector<internal::Cut> cuts;
  std::vector<WallSegment> result_cuts;
  for (const auto& [key, contact] : contacts) {
    const double width = 2 * contact.saddle;
    if (width > door_max * 1.05) continue;  // too wide for a door: one space
    const cv::Point cell(contact.cell % cols, contact.cell / cols);
    const internal::Neck neck =
        internal::MeasureNeck(filtered.open, cell, contact.saddle, options, res);
    if (!neck.found) continue;
    internal::Cut cut;
    cut.a = neck.jamb_a;
    cut.b = neck.jamb_b;
    cut.length = neck.width;
    if (width <= door_min) {
      // Narrower than any door: two walls nearly meeting, no way through.
      cut.kind = internal::Cut::kNarrow;
    } else if (neck.opens_out && neck.in_wall && neck.width >= door_min * 0.85 && neck.width <= door_max * 1.1) {
      if (neck.depth > options.door_depth() / res) {
        // A narrow passage longer than a door is deep: it opens out at its
        // two ends (or it is the side of a cabinet, and its ends fold back).
        for (int side = 0; side < 2; ++side) {
          internal::Cut end;
          end.a = neck.end[side][0];
          end.b = neck.end[side][1];
          end.length = cv::norm(end.b - end.a);
          end.kind = internal::Cut::kOpening;
          if (end.length >= door_min * 0.85) cuts.push_back(end);
        }
        continue;
      }
      cut.kind = internal::Cut::kDoor;
    } else {
      continue;  // a narrowing of one space
    }
    cuts.push_back(cut);
  }
  // Openings in straight walls, unless a door already closes them.
  const std::vector<internal::Cut> openings = internal::OpeningCuts(filtered.open, options, res);
  // A door joins two spaces that open out past it. Where a passage crosses
  // a wall line between two side doors (a corridor past facing doors) the
  // neck seems to open out only through those doors: space must open out
  // with the cuts across the side passages at its jambs drawn in.
  {
    const double touch = 0.3 / res;
    std::vector<internal::Cut> all = cuts;
    all.insert(all.end(), openings.begin(), openings.end());
    std::vector<internal::Cut> kept;
    for (const internal::Cut& cut : cuts) {
      const cv::Point2f along = (cut.b - cut.a) / static_cast<float>(std::max(1e-6, cut.length));
      std::vector<internal::Cut> sides;
      if (cut.kind == internal::Cut::kDoor) {
        for (const internal::Cut& other : all) {
          if (other.a == cut.a && other.b == cut.b) continue;
          const cv::Point2f other_along =
              (other.b - other.a) / static_cast<float>(std::max(1e-6, other.length));
          double nearest = INFINITY;
          for (const cv::Point2f p : {other.a, other.b}) {
            for (const cv::Point2f q : {cut.a, cut.b}) {
              nearest = std::min<double>(nearest, cv::norm(p - q));
            }
          }
          // Across the door line (over 60 degrees to it), from a jamb.
          if (nearest <= touch && std::abs(other_along.dot(along)) <= 0.5) sides.push_back(other);
        }
      }
      if (sides.empty() ||
          internal::OpensOut(filtered.open, (cut.a + cut.b) * 0.5f, along, cut.length, res, sides)) {
        kept.push_back(cut);
      }
    }
    cuts.swap(kept);
  }
  for (const internal::Cut& opening : openings) {
    const cv::Point2f middle = (opening.a + opening.b) * 0.5f;
    bool covered = false;
    for (const internal::Cut& cut : cuts) {
      if (cv::norm((cut.a + cut.b) * 0.5f - middle) < std::max(0.5 / res, cut.length / 2)) {
        covered = true;
        break;
      }
    }
    if (!covered) cuts.push_back(opening);
  }

  for (const internal::Cut& cut : cuts) {
    WallSegment line;
    line.start = grid.frame.CellPoint(cut.a.x, cut.a.y);
    line.end = grid.frame.CellPoint(cut.b.x, cut.b.y);
    line.existence = cut.kind == internal::Cut::kOpening ? 0.5 : cut.kind == internal::Cut::kNarrow ? 0.25 : 1;
    result_cuts.push_back(line);
  }
  // Stage 4: places are the free space the cuts leave connected.
  report("places", 0.3);
  cv::Mat barrier = filtered.open.clone();
  for (const internal::Cut& cut : cuts) DrawCut(cut, barrier);
  cv::Mat region_map;  // CV_32S: region on open cells, 0 elsewhere
  const int components = cv::connectedComponents(barrier, region_map, 4, CV_32S);
  // Cells under a cut join a neighbouring region.
  {
    std::vector<int> pending;
    for (int r = 0; r < rows; ++r) {
      const uint8_t* open = filtered.open.ptr<uint8_t>(r);
      const int* region = region_map.ptr<int>(r);
      for (int c = 0; c < cols; ++c) {
        if (open[c] && region[c] == 0) pending.push_back(r * cols + c);
      }
    }
    int* region = region_map.ptr<int>();
    while (!pending.empty()) {
      std::vector<int> still;
      std::vector<std::pair<int, int>> assigned;
      for (int cell : pending) {
        const int r = cell / cols, c = cell % cols;
        int found = 0;
        if (r > 0 && region[cell - cols] > 0) found = region[cell - cols];
        else if (c > 0 && region[cell - 1] > 0) found = region[cell - 1];
        else if (c + 1 < cols && region[cell + 1] > 0) found = region[cell + 1];
        else if (r + 1 < rows && region[cell + cols] > 0) found = region[cell + cols];
        if (found > 0) assigned.emplace_back(cell, found);
        else still.push_back(cell);
      }
      if (assigned.empty()) break;  // cells walled in by cuts alone
      for (const auto& [cell, found] : assigned) region[cell] = found;
      pending.swap(still);
    }
  }

  // Areas, clearances and shared boundaries of the regions.
  std::vector<int64_t> area(components, 0);
  std::vector<double> clearance(components, 0);
  // Extreme cells of each region along x, y and the two diagonals: enough
  // to measure how far a region extends in any direction.
  struct Extremes {
    cv::Point lo[4], hi[4];
    void Add(cv::Point p) {
      const int v[4] = {p.x, p.y, p.x + p.y, p.x - p.y};
      for (int i = 0; i < 4; ++i) {
        const int lv[4] = {lo[i].x, lo[i].y, lo[i].x + lo[i].y, lo[i].x - lo[i].y};
        const int hv[4] = {hi[i].x, hi[i].y, hi[i].x + hi[i].y, hi[i].x - hi[i].y};
        if (v[i] < lv[i]) lo[i] = p;
        if (v[i] > hv[i]) hi[i] = p;
      }
    }
    void Merge(const Extremes& other) {
      for (int i = 0; i < 4; ++i) {
        Add(other.lo[i]);
        Add(other.hi[i]);
      }
    }
    double Extent(cv::Point2f along) const {
      double low = INFINITY, high = -INFINITY;
      for (int i = 0; i < 4; ++i) {
        for (cv::Point p : {lo[i], hi[i]}) {
          const double t = p.x * along.x + p.y * along.y;
          low = std::min(low, t);
          high = std::max(high, t);
        }
      }
      return high - low + 1;
    }
  };
  std::vector<Extremes> box(components);
  std::unordered_map<uint64_t, int> boundary;
  for (int r = 0; r < rows; ++r) {
    const int* region = region_map.ptr<int>(r);
    const int* below = r + 1 < rows ? region_map.ptr<int>(r + 1) : nullptr;
    const float* d = distance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const int k = region[c];
      if (k <= 0) continue;
      if (area[k]++ == 0) {
        for (int i = 0; i < 4; ++i) box[k].lo[i] = box[k].hi[i] = cv::Point(c, r);
      } else {
        box[k].Add(cv::Point(c, r));
      }
      clearance[k] += d[c];
      if (c + 1 < cols && region[c + 1] > 0 && region[c + 1] != k) ++boundary[PairKey(k, region[c + 1])];
      if (below != nullptr && below[c] > 0 && below[c] != k) ++boundary[PairKey(k, below[c])];
    }
  }
  DisjointSets regions;
  for (int k = 0; k < components; ++k) regions.Add();
  const int64_t min_cells = static_cast<int64_t>(options.min_place_area() / (res * res));
  auto join = [&](int into, int other) {
    into = regions.Find(into);
    other = regions.Find(other);
    if (into == other) return;
    regions.Join(into, other);
    area[into] += area[other];
    clearance[into] += clearance[other];
    box[into].Merge(box[other]);
    area[other] = 0;
    clearance[other] = 0;
  };
  // A strip's mean clearance is a quarter of its width.
  auto width_of = [&](int k) { return 4 * clearance[k] / std::max<int64_t>(1, area[k]); };
  // A corridor is long for its width: in area, and in its extent (a room
  // wrapped around a pillar has the area of a strip, not the length).
  constexpr double kCorridorAspect = 3;
  auto is_corridor = [&](int k) {
    const double width = std::max(1e-9, width_of(k));
    if (area[k] / (width * width) < kCorridorAspect) return false;
    double length = 0;
    for (const cv::Point2f along : {cv::Point2f(1, 0), cv::Point2f(0, 1),
                                    cv::Point2f(M_SQRT1_2, M_SQRT1_2),
                                    cv::Point2f(M_SQRT1_2, -M_SQRT1_2)}) {
      length = std::max(length, box[k].Extent(along));
    }
    return length >= kCorridorAspect * width;
  };

  // Cuts judged by what they separate: none leaves a scrap too small to be
  // a place or a sliver narrower than a door; and an opening between two
  // corridors is a junction of one corridor network, not a boundary.
  {
    struct Sides {
      int a = 0, b = 0;
      bool opening = false;
      double length = 0;
      cv::Point2f along, normal, middle;
    };
    // How wide region `x` (with what it was joined to) is just behind the
    // cut on the side `sign`: its longest chord parallel to the cut, a
    // little way in, past the jambs' corners.
    auto chord_behind = [&](const Sides& side, int x, float sign) {
      const int limit = static_cast<int>(3 * side.length) + 4;
      double widest = 0;
      for (const double offset : {0.15 / res, 0.3 / res}) {
        const cv::Point2f from = side.middle + side.normal * static_cast<float>(sign * offset);
        double chord = 0;
        for (const float direction : {1.f, -1.f}) {
          for (int t = 0; t < limit; ++t) {
            const cv::Point2f p = from + side.along * (direction * t);
            const int c = cvFloor(p.x), r = cvFloor(p.y);
            if (r < 0 || c < 0 || r >= rows || c >= cols) break;
            const int k = region_map.at<int>(r, c);
            if (k <= 0 || regions.Find(k) != x) break;
            chord += 1;
          }
        }
        widest = std::max(widest, chord);
      }
      return widest;
    };
    std::vector<Sides> sides;
    for (const internal::Cut& cut : cuts) {
      const cv::Point2f along = (cut.b - cut.a) / static_cast<float>(std::max(1e-6, cut.length));
      const cv::Point2f normal(-along.y, along.x);
      const cv::Point2f middle = (cut.a + cut.b) * 0.5f;
      auto at = [&](cv::Point2f p) {
        const int c = cvFloor(p.x), r = cvFloor(p.y);
        return r < 0 || c < 0 || r >= rows || c >= cols ? 0 : region_map.at<int>(r, c);
      };
      Sides side{at(middle + normal * 2.0f), at(middle - normal * 2.0f),
                 cut.kind == internal::Cut::kOpening, cut.length, along, normal, middle};
      if (side.a > 0 && side.b > 0 && side.a != side.b) sides.push_back(side);
    }
    for (bool changed = true; changed;) {
      changed = false;
      for (const Sides& side : sides) {
        const int a = regions.Find(side.a), b = regions.Find(side.b);
        if (a == b) continue;
        bool merge = area[a] < min_cells || area[b] < min_cells;
        if (side.opening) {
          merge |= width_of(a) < door_min || width_of(b) < door_min;
          // Two corridors of about the same width meet at a junction.
          merge |= is_corridor(a) && is_corridor(b) &&
                   std::max(width_of(a), width_of(b)) <= 2 * std::min(width_of(a), width_of(b));
          // An alcove: a side open along (nearly) all its length, and not
          // long enough to be a corridor, belongs to the space it opens on.
          for (int x : {a, b}) {
            merge |= !is_corridor(x) && side.length >= 0.8 * box[x].Extent(side.along);
          }
          // A narrowing of one strip (a corridor pinched by cabinets): the
          // cut spans most of the space just behind it on both sides.
          merge = merge || (side.length >= 0.75 * chord_behind(side, a, 1) &&
                            side.length >= 0.75 * chord_behind(side, b, -1));
        }
        if (merge) {
          join(area[a] >= area[b] ? a : b, area[a] >= area[b] ? b : a);
          changed = true;
        }
      }
    }
  }

  // Regions still too small to be a place join the neighbour they share
  // the most boundary with.
  std::vector<int> small;
  for (int k = 1; k < components; ++k) {
    if (area[k] > 0 && area[k] < min_cells) small.push_back(k);
  }
  std::sort(small.begin(), small.end(), [&](int a, int b) {
    return area[a] != area[b] ? area[a] < area[b] : a < b;
  });
  for (int k : small) {
    const int root = regions.Find(k);
    if (area[root] >= min_cells) continue;
    int best = -1, best_length = 0;
    for (const auto& [key, length] : boundary) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      if (regions.Find(a) != root && regions.Find(b) != root) continue;
      const int other = regions.Find(regions.Find(a) == root ? b : a);
      if (other == root) continue;
      if (length > best_length || (length == best_length && other < best)) {
        best_length = length;
        best = other;
      }
    }
    if (best < 0) continue;  // an isolated scrap: no place
    join(best, root);
  }

  // Labels 1..K in scan order of the regions' first cell; with them, per
  // place: cells, centre, the largest circle, the mean clearance.
  report("labels", 0.55);
  Result result;
  result.frame = grid.frame;
  result.labels = cv::Mat(rows, cols, CV_16U, cv::Scalar(0));
  result.regions = cv::Mat(rows, cols, CV_16U, cv::Scalar(0));
  std::vector<int> label_of(components, -1);  // region root -> k, 0 none
  int places = 0;
  std::vector<double> sum_x, sum_y, sum_d;
  std::vector<int64_t> open_cells, free_cells;
  std::vector<cv::Point> circle;
  std::vector<float> radius;
  for (int r = 0; r < rows; ++r) {
    const uint8_t* free = filtered.free.ptr<uint8_t>(r);
    const uint8_t* unseen = filtered.unseen.ptr<uint8_t>(r);
    const float* d = distance.ptr<float>(r);
    uint16_t* out = result.labels.ptr<uint16_t>(r);
    uint16_t* out_region = result.regions.ptr<uint16_t>(r);
    int* region = region_map.ptr<int>(r);
    for (int c = 0; c < cols; ++c) {
      const int component = region[c];
      if (component <= 0) {
        region[c] = 0;
        continue;
      }
      if (label_of[component] < 0) {
        const int root = regions.Find(component);
        if (label_of[root] < 0) {
          if (area[root] < min_cells) {
            label_of[root] = 0;  // an isolated scrap of free space
          } else {
            if (places >= 65535) {
              return absl::ResourceExhaustedError("the map has more than 65535 places");
            }
            label_of[root] = ++places;
            sum_x.push_back(0);
            sum_y.push_back(0);
            sum_d.push_back(0);
            open_cells.push_back(0);
            free_cells.push_back(0);
            circle.emplace_back(c, r);
            radius.push_back(-1);
          }
        }
        label_of[component] = label_of[root];
      }
      const int k = label_of[component];
      region[c] = k;
      if (k == 0) continue;
      if (!unseen[c]) out_region[c] = static_cast<uint16_t>(k);
      const int i = k - 1;
      ++open_cells[i];
      sum_d[i] += d[c];
      if (d[c] > radius[i]) {
        radius[i] = d[c];
        circle[i] = {c, r};
      }
      if (free[c]) {
        out[c] = static_cast<uint16_t>(k);
        ++free_cells[i];
        sum_x[i] += c + 0.5;
        sum_y[i] += r + 0.5;
      }
    }
  }
  result.places.resize(places);
  for (int i = 0; i < places; ++i) result.places[i].cells = free_cells[i];
  const std::vector<int64_t> footprint_cells = FootprintCells(result.regions, places);

  // Doors: the cuts with different places on their two sides.
  std::vector<int> doors_of(places, 0);
  {
    auto place_at = [&](cv::Point2f p) {
      const int c = cvFloor(p.x), r = cvFloor(p.y);
      if (r < 0 || c < 0 || r >= rows || c >= cols) return 0;
      return region_map.at<int>(r, c);
    };
    std::unordered_map<uint64_t, std::vector<int>> by_pair;
    for (const internal::Cut& cut : cuts) {
      const cv::Point2f along = (cut.b - cut.a) / static_cast<float>(std::max(1e-6, cut.length));
      const cv::Point2f normal(-along.y, along.x);
      const cv::Point2f middle = (cut.a + cut.b) * 0.5f;
      const int side_a = place_at(middle + normal * 2.0f);
      const int side_b = place_at(middle - normal * 2.0f);
      if (side_a == 0 || side_b == 0 || side_a == side_b) continue;
      Door door;
      door.place_a = std::min(side_a, side_b);
      door.place_b = std::max(side_a, side_b);
      door.center = grid.frame.CellPoint(middle.x, middle.y);
      door.jamb_a = grid.frame.CellPoint(cut.a.x, cut.a.y);
      door.jamb_b = grid.frame.CellPoint(cut.b.x, cut.b.y);
      door.width = cut.length * res;
      door.real = cut.kind != internal::Cut::kOpening || cut.length <= door_max;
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
    place.area = footprint_cells[k] * res * res;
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
  result.timings = std::move(timings);
  result.cuts = std::move(result_cuts);
  return result;
}

}  // namespace hyselam::gr2to
