#include <string>

#include "server/imaging/image_decode.h"
#include "server/localization/descriptor.h"
#include "server/localization/options.h"
#include "tests/fuzz/fuzz_targets.h"

namespace hyselam::fuzz {

void FuzzImages(const uint8_t* data, size_t size) {
  static const localization::DescriptorExtractor* extractor = [] {
    auto options = localization::DescriptorOptionsFrom(
        localization::WithDefaults(config::LocalizationOptions()));
    if (!options.ok()) std::abort();
    return new localization::DescriptorExtractor(*options);
  }();
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  (void)imaging::ReadImageHeader(bytes);
  // A small pixel limit keeps each run fast; the limit is what guards the
  // server, so it is fuzzed too.
  (void)imaging::CheckImageHeader(bytes, 1 << 16);
  absl::StatusOr<cv::Mat> image = imaging::DecodeColourImage(bytes, 1 << 18);
  if (!image.ok()) return;
  (void)extractor->Compute(*image);
  (void)extractor->Compute(*image, 0.5);
}

}  // namespace hyselam::fuzz
