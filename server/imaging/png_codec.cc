#include "server/imaging/png_codec.h"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <vector>

#include "absl/strings/str_cat.h"

namespace hyselam::imaging {
namespace {

struct Reader {
  absl::string_view bytes;
  size_t at = 0;
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* reader = static_cast<Reader*>(png_get_io_ptr(png));
  if (reader->at + length > reader->bytes.size()) {
    png_error(png, "truncated");
  }
  std::memcpy(out, reader->bytes.data() + reader->at, length);
  reader->at += length;
}

void Error(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  *text = message;
  std::longjmp(png_jmpbuf(png), 1);
}

void Warning(png_structp, png_const_charp) {}

// Decodes into one channel: 8-bit grey, or 16-bit grey as it is stored.
absl::StatusOr<cv::Mat> Decode(absl::string_view bytes, int64_t max_pixels, bool sixteen) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8)) {
    return absl::InvalidArgumentError("not a PNG image");
  }
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, Error, Warning);
  if (png == nullptr) return absl::ResourceExhaustedError("cannot allocate the PNG reader");
  png_infop info = png_create_info_struct(png);
  Reader reader{bytes, 0};
  cv::Mat image;
  std::vector<png_bytep> rows;
  // Everything libpng touches after setjmp must be volatile or outlive it.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return absl::InvalidArgumentError(absl::StrCat("the PNG image is corrupt: ", error));
  }
  png_set_read_fn(png, &reader, ReadFromMemory);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int colour = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (width == 0 || height == 0 || static_cast<int64_t>(width) * height > max_pixels ||
      width > 1'000'000 || height > 1'000'000) {
    png_destroy_read_struct(&png, &info, nullptr);
    return absl::ResourceExhaustedError(absl::StrCat(
        "the PNG image is ", width, "x", height, ", over the limit of ", max_pixels, " pixels"));
  }
  if (sixteen) {
    if (colour != PNG_COLOR_TYPE_GRAY || depth != 16) {
      png_destroy_read_struct(&png, &info, nullptr);
      return absl::InvalidArgumentError("expected a 16-bit grey PNG");
    }
    png_set_swap(png);  // PNG is big-endian
  } else {
    if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (depth == 16) png_set_strip_16(png);
    if (colour & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
    if (colour == PNG_COLOR_TYPE_RGB || colour == PNG_COLOR_TYPE_RGB_ALPHA ||
        colour == PNG_COLOR_TYPE_PALETTE) {
      png_set_rgb_to_gray_fixed(png, 1, 29900, 58700);
    }
  }
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  if (channels != 1) {
    png_destroy_read_struct(&png, &info, nullptr);
    return absl::InvalidArgumentError("unsupported PNG layout");
  }
  image.create(static_cast<int>(height), static_cast<int>(width), sixteen ? CV_16U : CV_8U);
  rows.resize(height);
  for (png_uint_32 r = 0; r < height; ++r) rows[r] = image.ptr<png_byte>(static_cast<int>(r));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

void WriteToString(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<char*>(data), length);
}
void Flush(png_structp) {}

}  // namespace

absl::StatusOr<std::pair<int, int>> PngSize(absl::string_view bytes) {
  if (bytes.size() < 24 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) ||
      bytes.substr(12, 4) != "IHDR") {
    return absl::InvalidArgumentError("the PNG image is truncated or corrupt");
  }
  auto be32 = [&](size_t at) {
    return (uint32_t(uint8_t(bytes[at])) << 24) | (uint32_t(uint8_t(bytes[at + 1])) << 16) |
           (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint32_t(uint8_t(bytes[at + 3]));
  };
  const uint32_t width = be32(16), height = be32(20);
  if (width == 0 || height == 0 || width > 1'000'000 || height > 1'000'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("the PNG image has a bad size ", width, "x", height));
  }
  return std::make_pair(static_cast<int>(width), static_cast<int>(height));
}

absl::StatusOr<cv::Mat> DecodePngGrey8(absl::string_view bytes, int64_t max_pixels) {
  return Decode(bytes, max_pixels, false);
}

absl::StatusOr<cv::Mat> DecodePngGrey16(absl::string_view bytes, int64_t max_pixels) {
  return Decode(bytes, max_pixels, true);
}

std::string EncodePng(const cv::Mat& image, int level) {
  std::string out;
  const int type = image.type();
  if (image.empty() || (type != CV_8UC1 && type != CV_8UC3 && type != CV_16UC1)) return out;
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, Error, Warning);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return std::string();
  }
  png_set_write_fn(png, &out, WriteToString, Flush);
  png_set_compression_level(png, level);
  // Filters cost more time than they save at fast levels.
  if (level <= 3) png_set_filter(png, 0, PNG_FILTER_NONE);
  const int colour = type == CV_8UC3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
  png_set_IHDR(png, info, image.cols, image.rows, type == CV_16UC1 ? 16 : 8, colour,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (type == CV_8UC3) png_set_bgr(png);
  if (type == CV_16UC1) png_set_swap(png);
  for (int r = 0; r < image.rows; ++r) {
    png_write_row(png, const_cast<png_bytep>(image.ptr<png_byte>(r)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace hyselam::imaging
