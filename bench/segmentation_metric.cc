#include "bench/segmentation_metric.h"

#include <map>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace hyselam::bench {

cv::Mat GroundTruthRooms(const cv::Mat& ground_truth, int* rooms) {
  const cv::Mat free = ground_truth > 250;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(free, components, stats,
                                                 centroids, 8, CV_32S);
  std::vector<int> renumber(n, 0);
  int kept = 0;
  for (int k = 1; k < n; ++k) {
    if (stats.at<int>(k, cv::CC_STAT_AREA) > 100) renumber[k] = ++kept;
  }
  for (int r = 0; r < components.rows; ++r) {
    int* row = components.ptr<int>(r);
    for (int c = 0; c < components.cols; ++c) row[c] = renumber[row[c]];
  }
  *rooms = kept;
  return components;
}

cv::Mat ColouredGroundTruthRooms(const cv::Mat& coloured, int min_pixels,
                                 int* rooms) {
  std::map<int, int64_t> count;
  cv::Mat packed(coloured.size(), CV_32S);
  for (int r = 0; r < coloured.rows; ++r) {
    const cv::Vec3b* pixel = coloured.ptr<cv::Vec3b>(r);
    int* out = packed.ptr<int>(r);
    for (int c = 0; c < coloured.cols; ++c) {
      out[c] = pixel[c][0] + 256 * pixel[c][1] + 65536 * pixel[c][2];
      ++count[out[c]];
    }
  }
  std::map<int, int> renumber;
  int kept = 0;
  for (const auto& [colour, pixels] : count) {
    if (colour != 0 && pixels > min_pixels) renumber[colour] = ++kept;
  }
  for (int r = 0; r < packed.rows; ++r) {
    int* row = packed.ptr<int>(r);
    for (int c = 0; c < packed.cols; ++c) {
      const auto it = renumber.find(row[c]);
      row[c] = it == renumber.end() ? 0 : it->second;
    }
  }
  *rooms = kept;
  return packed;
}

SegmentationScore ScoreSegmentation(const cv::Mat& ground_truth,
                                    const cv::Mat& labels) {
  int rooms = 0;
  const cv::Mat truth = GroundTruthRooms(ground_truth, &rooms);
  return ScoreAgainstRooms(truth, rooms, labels);
}

SegmentationScore ScoreAgainstRooms(const cv::Mat& truth, int rooms,
                                    const cv::Mat& labels) {
  SegmentationScore score;
  std::map<int, int64_t> segment_size;
  std::vector<int64_t> room_size(rooms + 1, 0);
  std::map<std::pair<int, int>, int64_t> overlap;  // (segment, room)
  for (int r = 0; r < labels.rows; ++r) {
    const uint16_t* label = labels.ptr<uint16_t>(r);
    const int* room = truth.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (room[c] > 0) ++room_size[room[c]];
      if (label[c] == 0) continue;
      ++segment_size[label[c]];
      if (room[c] > 0) ++overlap[{label[c], room[c]}];
    }
  }
  std::map<int, int64_t> best_for_segment;
  std::vector<int64_t> best_for_room(rooms + 1, 0);
  for (const auto& [key, count] : overlap) {
    if (segment_size[key.first] <= 100) continue;
    best_for_segment[key.first] = std::max(best_for_segment[key.first], count);
    best_for_room[key.second] = std::max(best_for_room[key.second], count);
  }
  double precision_sum = 0;
  for (const auto& [segment, size] : segment_size) {
    if (size <= 100) continue;
    ++score.segments;
    precision_sum += static_cast<double>(best_for_segment[segment]) / size;
  }
  double recall_sum = 0;
  for (int j = 1; j <= rooms; ++j) {
    recall_sum += static_cast<double>(best_for_room[j]) / room_size[j];
  }
  score.rooms = rooms;
  score.recall = rooms > 0 ? recall_sum / rooms : 0;
  score.precision = score.segments > 0 ? precision_sum / score.segments : 0;
  return score;
}

}  // namespace hyselam::bench
