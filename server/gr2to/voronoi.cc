// Stage 3: the Voronoi graph of free space, as the skeleton of the free
// cells (Zhang-Suen thinning) turned into nodes and edges.

#include <cmath>
#include <map>

#include "server/gr2to/internal.h"

namespace hyselam::gr2to::internal {
namespace {

constexpr int kDr[8] = {-1, -1, 0, 1, 1, 1, 0, -1};  // N, NE, E, SE, S, SW, W, NW
constexpr int kDc[8] = {0, 1, 1, 1, 0, -1, -1, -1};

cv::Mat Thin(const cv::Mat& open) {
  cv::Mat skeleton;
  cv::copyMakeBorder(open / 255, skeleton, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  const int rows = skeleton.rows, cols = skeleton.cols;
  uint8_t* s = skeleton.ptr<uint8_t>();
  std::vector<int> candidates;
  for (int r = 1; r < rows - 1; ++r) {
    for (int c = 1; c < cols - 1; ++c) {
      const int i = r * cols + c;
      if (!s[i]) continue;
      for (int k = 0; k < 8; k += 2) {
        if (!s[i + kDr[k] * cols + kDc[k]]) {
          candidates.push_back(i);
          break;
        }
      }
    }
  }
  std::vector<uint8_t> queued(static_cast<size_t>(rows) * cols, 0);
  for (int i : candidates) queued[i] = 1;
  std::vector<int> removed;
  while (!candidates.empty()) {
    bool any = false;
    for (int pass = 0; pass < 2; ++pass) {
      removed.clear();
      for (int i : candidates) {
        if (!s[i]) continue;
        int p[8];
        int count = 0;
        for (int k = 0; k < 8; ++k) count += p[k] = s[i + kDr[k] * cols + kDc[k]];
        if (count < 2 || count > 6) continue;
        int transitions = 0;
        for (int k = 0; k < 8; ++k) transitions += !p[k] && p[(k + 1) % 8];
        if (transitions != 1) continue;
        if (pass == 0 ? (p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6])
                      : (p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6])) {
          continue;
        }
        removed.push_back(i);
      }
      for (int i : removed) s[i] = 0;
      any |= !removed.empty();
      // Neighbours of removed cells may go next.
      std::vector<int> next;
      for (int i : candidates) {
        if (s[i]) next.push_back(i);
        else queued[i] = 0;
      }
      for (int i : removed) {
        for (int k = 0; k < 8; ++k) {
          const int j = i + kDr[k] * cols + kDc[k];
          if (s[j] && !queued[j]) {
            queued[j] = 1;
            next.push_back(j);
          }
        }
      }
      candidates.swap(next);
    }
    if (!any) break;
  }
  return skeleton(cv::Rect(1, 1, cols - 2, rows - 2)).clone();
}

}  // namespace

VoronoiGraph VoronoiOf(const cv::Mat& open, const cv::Mat& distance, const GridFrame& frame) {
  const cv::Mat skeleton = Thin(open);
  const int rows = skeleton.rows, cols = skeleton.cols;
  auto on = [&](int r, int c) {
    return r >= 0 && c >= 0 && r < rows && c < cols && skeleton.at<uint8_t>(r, c);
  };
  auto degree = [&](int r, int c) {
    int n = 0;
    for (int k = 0; k < 8; ++k) n += on(r + kDr[k], c + kDc[k]);
    return n;
  };
  // Nodes: skeleton cells that are not on a plain path (ends and
  // junctions); neighbouring junction cells are one node.
  cv::Mat node_id(rows, cols, CV_32S, cv::Scalar(-1));
  VoronoiGraph graph;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!on(r, c) || degree(r, c) == 2 || node_id.at<int>(r, c) >= 0) continue;
      const int id = static_cast<int>(graph.nodes.size());
      std::vector<cv::Point> stack{{c, r}};
      node_id.at<int>(r, c) = id;
      double best = -1;
      cv::Point best_cell(c, r);
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        const float d = distance.at<float>(p);
        if (d > best) {
          best = d;
          best_cell = p;
        }
        for (int k = 0; k < 8; ++k) {
          const int rr = p.y + kDr[k], cc = p.x + kDc[k];
          if (on(rr, cc) && degree(rr, cc) != 2 && node_id.at<int>(rr, cc) < 0) {
            node_id.at<int>(rr, cc) = id;
            stack.push_back({cc, rr});
          }
        }
      }
      VoronoiNode node;
      node.position = frame.CellPoint(best_cell.x + 0.5, best_cell.y + 0.5);
      node.clearance = best * frame.resolution;
      graph.nodes.push_back(node);
    }
  }
  // Edges: walk the plain paths from every node.
  cv::Mat visited(rows, cols, CV_8U, cv::Scalar(0));
  std::map<std::pair<int, int>, double> seen;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int from = on(r, c) ? node_id.at<int>(r, c) : -1;
      if (from < 0) continue;
      for (int k = 0; k < 8; ++k) {
        int pr = r + kDr[k], pc = c + kDc[k];
        if (!on(pr, pc) || node_id.at<int>(pr, pc) == from || visited.at<uint8_t>(pr, pc)) {
          continue;
        }
        double length = (k % 2) ? M_SQRT2 : 1.0;
        int prev_r = r, prev_c = c, to = node_id.at<int>(pr, pc);
        while (to < 0) {
          visited.at<uint8_t>(pr, pc) = 1;
          int next_r = -1, next_c = -1;
          for (int j = 0; j < 8; ++j) {
            const int rr = pr + kDr[j], cc = pc + kDc[j];
            if (!on(rr, cc) || (rr == prev_r && cc == prev_c)) continue;
            if (node_id.at<int>(rr, cc) >= 0 && node_id.at<int>(rr, cc) != from) {
              next_r = rr;
              next_c = cc;
              break;
            }
            if (node_id.at<int>(rr, cc) < 0 && !visited.at<uint8_t>(rr, cc)) {
              next_r = rr;
              next_c = cc;
            }
          }
          if (next_r < 0) break;  // the path ends back at its own node
          length += (next_r != pr && next_c != pc) ? M_SQRT2 : 1.0;
          prev_r = pr;
          prev_c = pc;
          pr = next_r;
          pc = next_c;
          to = node_id.at<int>(pr, pc);
        }
        if (to < 0 || to == from) continue;
        const auto key = std::minmax(from, to);
        auto it = seen.find(key);
        if (it != seen.end() && it->second <= length) continue;
        seen[key] = length;
      }
    }
  }
  for (const auto& [key, length] : seen) {
    VoronoiEdge edge;
    edge.node_a = key.first;
    edge.node_b = key.second;
    edge.length = length * frame.resolution;
    graph.edges.push_back(edge);
    ++graph.nodes[key.first].degree;
    ++graph.nodes[key.second].degree;
  }
  return graph;
}

}  // namespace hyselam::gr2to::internal
