// The room-segmentation metric of Bormann et al., ICRA 2016, as the README of
// the benchmark data defines it.
//
// Ground-truth rooms G_j: 8-connected components of pixels with grey value
// > 250, components of 100 pixels or fewer dropped. Segments S_i: the sets of
// pixels sharing one non-zero label, those with more than 100 pixels.
// O_ij = |S_i ∩ G_j|.
//   recall    R = mean_j ( max_i O_ij / |G_j| )
//   precision P = mean_i ( max_j O_ij / |S_i| )
#ifndef HYSELAM_BENCH_SEGMENTATION_METRIC_H_
#define HYSELAM_BENCH_SEGMENTATION_METRIC_H_

#include <opencv2/core.hpp>

namespace hyselam::bench {

struct SegmentationScore {
  double recall = 0;
  double precision = 0;
  int segments = 0;  // with more than 100 pixels
  int rooms = 0;     // ground-truth rooms kept
};

// REQUIRES: `ground_truth` CV_8U grey, `labels` CV_16U, the same size.
SegmentationScore ScoreSegmentation(const cv::Mat& ground_truth, const cv::Mat& labels);

// The same metric against rooms already labelled.
// REQUIRES: `rooms` CV_32S with values 0 (no room) and 1..room_count,
// `labels` CV_16U, the same size.
SegmentationScore ScoreAgainstRooms(const cv::Mat& rooms, int room_count, const cv::Mat& labels);

// The ground-truth rooms as a CV_32S label image (0 none, 1..n rooms).
cv::Mat GroundTruthRooms(const cv::Mat& ground_truth, int* rooms);

// Rooms from a colour-coded ground truth (the real set's gt_colored/): one
// colour per room, label B + 256 G + 65536 R, black and colours of
// `min_pixels` or fewer dropped. REQUIRES: `coloured` CV_8UC3 (BGR).
cv::Mat ColouredGroundTruthRooms(const cv::Mat& coloured, int min_pixels, int* rooms);

}  // namespace hyselam::bench

#endif  // HYSELAM_BENCH_SEGMENTATION_METRIC_H_
