// Camera images for SeLoViS: PNG or JPEG bytes to a BGR image, with OpenCV's
// imgcodecs. Kept apart from png_codec so that only the code that needs
// colour images pays for loading imgcodecs and its libraries.
#ifndef HYSELAM_SERVER_IMAGING_IMAGE_DECODE_H_
#define HYSELAM_SERVER_IMAGING_IMAGE_DECODE_H_

#include <cstdint>

#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace hyselam::imaging {

struct ImageHeader {
  enum class Format { kPng, kJpeg };
  Format format = Format::kPng;
  int width = 0;
  int height = 0;
};

// The format and size from the first bytes, without decoding.
// INVALID_ARGUMENT for empty bytes, bytes that are neither PNG nor JPEG, a
// truncated header or a zero-sized image.
absl::StatusOr<ImageHeader> ReadImageHeader(absl::string_view bytes);

// ReadImageHeader, and INVALID_ARGUMENT for an image of more than
// `max_pixels` pixels: what can be refused without decoding.
absl::StatusOr<ImageHeader> CheckImageHeader(absl::string_view bytes,
                                             int64_t max_pixels);

// A PNG or JPEG as 8-bit BGR (CV_8UC3; grey images are expanded, alpha is
// dropped). INVALID_ARGUMENT for what ReadImageHeader refuses, for an image
// of more than `max_pixels` pixels (checked before decoding) and for
// corrupt data.
absl::StatusOr<cv::Mat> DecodeColourImage(absl::string_view bytes,
                                          int64_t max_pixels);

}  // namespace hyselam::imaging

#endif  // HYSELAM_SERVER_IMAGING_IMAGE_DECODE_H_
