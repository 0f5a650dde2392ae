// PNG reading and writing on libpng, without OpenCV's imgcodecs: that module
// drags in over a hundred libraries (GDAL among them) whose start-up alone
// costs a command-line call more than a whole segmentation.
#ifndef HYSELAM_SERVER_IMAGING_PNG_CODEC_H_
#define HYSELAM_SERVER_IMAGING_PNG_CODEC_H_

#include <string>

#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace hyselam::imaging {

// Any PNG (grey, grey+alpha, RGB, RGBA, palette; 1 to 16 bits) as 8-bit
// grey: colour by luma (0.299 R + 0.587 G + 0.114 B), alpha dropped,
// 16-bit samples scaled down. Refuses images over `max_pixels` before
// decoding them. INVALID_ARGUMENT for a corrupt or truncated file.
absl::StatusOr<cv::Mat> DecodePngGrey8(absl::string_view bytes, int64_t max_pixels);

// A 16-bit grey PNG (a label image) as CV_16U. INVALID_ARGUMENT for any
// other kind of PNG.
absl::StatusOr<cv::Mat> DecodePngGrey16(absl::string_view bytes, int64_t max_pixels);

// Width and height from the header.
absl::StatusOr<std::pair<int, int>> PngSize(absl::string_view bytes);

// Encodes CV_8UC1, CV_8UC3 (BGR) or CV_16UC1. `level` is zlib's, 0-9; the
// default favours speed.
std::string EncodePng(const cv::Mat& image, int level = 1);

}  // namespace hyselam::imaging

#endif  // HYSELAM_SERVER_IMAGING_PNG_CODEC_H_
