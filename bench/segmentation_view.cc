// A picture for studying segmentation errors: our places coloured, the
// ground truth's cut lines (drawn where the map is free) in red.
//
//   segmentation_view MAP.png GT.png LABELS.png OUT.png

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: segmentation_view MAP.png GT.png LABELS.png OUT.png\n");
    return 2;
  }
  const cv::Mat map = cv::imread(argv[1], cv::IMREAD_GRAYSCALE);
  const cv::Mat truth = cv::imread(argv[2], cv::IMREAD_GRAYSCALE);
  const cv::Mat labels = cv::imread(argv[3], cv::IMREAD_UNCHANGED);
  if (map.empty() || truth.empty() || labels.empty() || labels.type() != CV_16U) return 1;
  cv::Mat out(map.size(), CV_8UC3);
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const int k = labels.at<uint16_t>(r, c);
      cv::Vec3b colour;
      if (k > 0) {
        const double hue = std::fmod(k * 137.508, 360.0);
        cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2, 120, 230)), bgr;
        cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
        colour = bgr.at<cv::Vec3b>(0, 0);
      } else {
        colour = map.at<uint8_t>(r, c) >= 250 ? cv::Vec3b(255, 255, 255) : cv::Vec3b(60, 60, 60);
      }
      if (map.at<uint8_t>(r, c) >= 250 && truth.at<uint8_t>(r, c) <= 250) colour = {0, 0, 255};
      out.at<cv::Vec3b>(r, c) = colour;
    }
  }
  return cv::imwrite(argv[4], out) ? 0 : 1;
}
