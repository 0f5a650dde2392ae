#include "server/imaging/image_decode.h"

#include <opencv2/imgcodecs.hpp>

#include "absl/strings/str_cat.h"

namespace hyselam::imaging {
namespace {

uint32_t BigEndian(absl::string_view bytes, size_t at, int length) {
  uint32_t value = 0;
  for (int i = 0; i < length; ++i) {
    value = (value << 8) | static_cast<uint8_t>(bytes[at + i]);
  }
  return value;
}

absl::Status ZeroSized(int width, int height) {
  return absl::InvalidArgumentError(absl::StrCat(
      "the image is zero-sized (", width, "x", height, " pixels)"));
}

absl::StatusOr<ImageHeader> PngHeader(absl::string_view bytes) {
  // Signature, then the IHDR chunk: length, type, width, height.
  if (bytes.size() < 24 || bytes.substr(12, 4) != "IHDR") {
    return absl::InvalidArgumentError("the PNG image is truncated or corrupt");
  }
  ImageHeader header;
  header.format = ImageHeader::Format::kPng;
  const uint32_t width = BigEndian(bytes, 16, 4), height = BigEndian(bytes, 20, 4);
  if (width == 0 || height == 0) return ZeroSized(width, height);
  if (width > (1u << 30) || height > (1u << 30)) {
    return absl::InvalidArgumentError("the PNG image has an impossible size");
  }
  header.width = static_cast<int>(width);
  header.height = static_cast<int>(height);
  return header;
}

absl::StatusOr<ImageHeader> JpegHeader(absl::string_view bytes) {
  // Markers after SOI until a start of frame, which holds the size.
  size_t at = 2;
  while (at + 4 <= bytes.size()) {
    if (static_cast<uint8_t>(bytes[at]) != 0xFF) break;
    const uint8_t marker = static_cast<uint8_t>(bytes[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) break;  // end, or scan before frame
    const uint32_t length = BigEndian(bytes, at + 2, 2);
    if (length < 2) break;
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 &&
                       marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (at + 9 > bytes.size()) break;
      ImageHeader header;
      header.format = ImageHeader::Format::kJpeg;
      header.height = static_cast<int>(BigEndian(bytes, at + 5, 2));
      header.width = static_cast<int>(BigEndian(bytes, at + 7, 2));
      if (header.width == 0 || header.height == 0) {
        return ZeroSized(header.width, header.height);
      }
      return header;
    }
    at += 2 + length;
  }
  return absl::InvalidArgumentError("the JPEG image is truncated or corrupt");
}

}  // namespace

absl::StatusOr<ImageHeader> ReadImageHeader(absl::string_view bytes) {
  if (bytes.empty()) return absl::InvalidArgumentError("the image is empty (0 bytes)");
  static constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() >= 8 && bytes.substr(0, 8) == absl::string_view(kPngSignature, 8)) {
    return PngHeader(bytes);
  }
  if (bytes.size() >= 3 && static_cast<uint8_t>(bytes[0]) == 0xFF &&
      static_cast<uint8_t>(bytes[1]) == 0xD8 && static_cast<uint8_t>(bytes[2]) == 0xFF) {
    return JpegHeader(bytes);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("not a PNG or JPEG image (", bytes.size(), " bytes)"));
}

absl::StatusOr<ImageHeader> CheckImageHeader(absl::string_view bytes, int64_t max_pixels) {
  absl::StatusOr<ImageHeader> header = ReadImageHeader(bytes);
  if (!header.ok()) return header.status();
  const int64_t pixels = static_cast<int64_t>(header->width) * header->height;
  if (pixels > max_pixels) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the image is ", header->width, "x", header->height, " pixels, over the limit of ",
        max_pixels, " pixels"));
  }
  return header;
}

absl::StatusOr<cv::Mat> DecodeColourImage(absl::string_view bytes, int64_t max_pixels) {
  absl::StatusOr<ImageHeader> header = CheckImageHeader(bytes, max_pixels);
  if (!header.ok()) return header.status();
  cv::Mat image;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U,
                      const_cast<char*>(bytes.data()));
    image = cv::imdecode(raw, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("the image is corrupt: ", e.what()));
  }
  if (image.empty() || image.type() != CV_8UC3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the ", header->format == ImageHeader::Format::kPng ? "PNG" : "JPEG",
        " image is corrupt"));
  }
  if (image.cols != header->width || image.rows != header->height) {
    return absl::InvalidArgumentError("the image's size does not match its header");
  }
  return image;
}

}  // namespace hyselam::imaging
