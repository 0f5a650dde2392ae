#include "server/localization/descriptor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "absl/strings/str_cat.h"

namespace hyselam::localization {
namespace {

// Bit k of an LBP code is set when neighbour k is at least the centre;
// neighbours go clockwise from the top-left, so a run of set bits is an arc
// of the circle.
int Transitions(int code) {
  int transitions = 0;
  for (int k = 0; k < 8; ++k) {
    const int bit = (code >> k) & 1;
    const int next = (code >> ((k + 1) % 8)) & 1;
    transitions += bit != next;
  }
  return transitions;
}

std::array<uint8_t, 256> MakeUniformBins() {
  std::array<uint8_t, 256> bins{};
  int next = 0;
  for (int code = 0; code < 256; ++code) {
    bins[code] = Transitions(code) <= 2 ? next++ : kLbpBins - 1;
  }
  return bins;  // next == 58 here: the uniform patterns of 8 bits
}

const char* KindName(DescriptorKind kind) {
  switch (kind) {
    case DescriptorKind::kLbpByHsv:
      return "lbp_hsv";
    case DescriptorKind::kGreyLbp:
      return "lbp_grey";
    case DescriptorKind::kHsvHistogram:
      return "hsv_hist";
  }
  return "unknown";
}

// The LBP(8,1) codes of row `mid` (pixels 1..cols-2), given the rows above
// and below.
// Bit k is set when neighbour k >= centre + threshold.
void LbpCodesRow(const uint8_t* __restrict up, const uint8_t* __restrict mid,
                 const uint8_t* __restrict down, int cols, int threshold,
                 uint8_t* __restrict code) {
  int x = 1;
#if defined(__SSE2__)
  // 16 pixels at a time; n >= c is max(n, c) == n for unsigned bytes, and
  // the saturated c + threshold at 255 only matches a neighbour of 255.
  const __m128i offset = _mm_set1_epi8(static_cast<char>(threshold));
  for (; x + 17 <= cols; x += 16) {
    const __m128i c = _mm_adds_epu8(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(mid + x)), offset);
    auto bit = [&c](const uint8_t* neighbour, int weight) {
      const __m128i n =
          _mm_loadu_si128(reinterpret_cast<const __m128i*>(neighbour));
      return _mm_and_si128(_mm_cmpeq_epi8(_mm_max_epu8(n, c), n),
                           _mm_set1_epi8(static_cast<char>(weight)));
    };
    __m128i sum = _mm_or_si128(bit(up + x - 1, 1), bit(up + x, 2));
    sum = _mm_or_si128(sum, _mm_or_si128(bit(up + x + 1, 4), bit(mid + x + 1, 8)));
    sum = _mm_or_si128(sum,
                       _mm_or_si128(bit(down + x + 1, 16), bit(down + x, 32)));
    sum = _mm_or_si128(sum,
                       _mm_or_si128(bit(down + x - 1, 64), bit(mid + x - 1, 128)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(code + x), sum);
  }
#endif
  for (; x + 1 < cols; ++x) {
    const int c = std::min(255, mid[x] + threshold);
    code[x] = static_cast<uint8_t>(
        (up[x - 1] >= c) | (up[x] >= c) << 1 | (up[x + 1] >= c) << 2 |
        (mid[x + 1] >= c) << 3 | (down[x + 1] >= c) << 4 | (down[x] >= c) << 5 |
        (down[x - 1] >= c) << 6 | (mid[x - 1] >= c) << 7);
  }
}

}  // namespace

const std::array<uint8_t, 256>& UniformLbpBins() {
  static const std::array<uint8_t, 256> bins = MakeUniformBins();
  return bins;
}

absl::Status ValidateDescriptorOptions(const DescriptorOptions& options) {
  if (options.hues < 1 || options.hues > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("colours (hue classes) must be 1 to 64, not ",
                     options.hues));
  }
  if (options.regions < 1 || options.regions > 8) {
    return absl::InvalidArgumentError(absl::StrCat(
        "regions must be 1 to 8, not ", options.regions));
  }
  if (options.bands < 1 || options.bands > 8) {
    return absl::InvalidArgumentError(absl::StrCat(
        "bands must be 1 to 8, not ", options.bands));
  }
  for (double threshold : {options.black_value, options.grey_saturation,
                           options.white_value}) {
    if (!(threshold >= 0 && threshold <= 1)) {
      return absl::InvalidArgumentError(
          "the colour thresholds must be in [0, 1]");
    }
  }
  if (options.lbp_threshold < 0 || options.lbp_threshold > 64) {
    return absl::InvalidArgumentError(absl::StrCat(
        "lbp_threshold must be 0 to 64, not ", options.lbp_threshold));
  }
  if (options.smoothing < 0 || options.smoothing > 5) {
    return absl::InvalidArgumentError(absl::StrCat(
        "smoothing must be 0 to 5, not ", options.smoothing));
  }
  if (!(options.heading_weight >= 0 && options.heading_weight < 1e6)) {
    return absl::InvalidArgumentError("heading_weight must be >= 0");
  }
  return absl::OkStatus();
}

std::string DescriptorName(const DescriptorOptions& options) {
  std::string name = KindName(options.kind);
  if (options.kind == DescriptorKind::kLbpByHsv) {
    absl::StrAppend(&name, "/h", options.hues, "/t",
                    std::lround(options.black_value * 100), "-",
                    std::lround(options.grey_saturation * 100), "-",
                    std::lround(options.white_value * 100));
  }
  if (options.smoothing > 0) absl::StrAppend(&name, "/s", options.smoothing);
  if (options.kind == DescriptorKind::kLbpByHsv && options.soft_hues) {
    absl::StrAppend(&name, "/soft");
  }
  absl::StrAppend(&name, "/r", options.regions);
  if (options.bands > 1) absl::StrAppend(&name, "x", options.bands);
  absl::StrAppend(&name, "/",
                  options.normalisation == Normalisation::kSqrt ? "sqrt"
                                                                : "l1");
  switch (options.colour_constancy) {
    case ColourConstancy::kNone:
      break;
    case ColourConstancy::kGreyWorld:
      absl::StrAppend(&name, "/gw");
      break;
    case ColourConstancy::kPlanckianGreyWorld:
      absl::StrAppend(&name, "/pgw");
      break;
  }
  if (options.kind != DescriptorKind::kHsvHistogram) {
    absl::StrAppend(&name, "/lbp", options.lbp_threshold);
  }
  if (options.heading_weight > 0) {
    absl::StrAppend(&name, "/yaw", options.heading_weight);
  }
  return name;
}

int ColourClasses(const DescriptorOptions& options) {
  return options.hues + kAchromaticClasses;
}

int BinsPerRegion(const DescriptorOptions& options) {
  switch (options.kind) {
    case DescriptorKind::kLbpByHsv:
      return ColourClasses(options) * kLbpBins;
    case DescriptorKind::kGreyLbp:
      return kLbpBins;
    case DescriptorKind::kHsvHistogram:
      return kHsvHueBins * kHsvSaturationBins * kHsvValueBins;
  }
  return 0;
}

int DescriptorSize(const DescriptorOptions& options) {
  return BinsPerRegion(options) * options.regions * options.bands +
         (options.heading_weight > 0 ? 2 : 0);
}

DescriptorExtractor::DescriptorExtractor(const DescriptorOptions& options)
    : options_(options),
      size_(DescriptorSize(options)),
      bins_per_region_(BinsPerRegion(options)) {
  if (options.kind == DescriptorKind::kGreyLbp) return;
  // HSV of the centre of every 5-bit colour cell, by OpenCV's conversion
  // (8 bits: H in [0, 180), S and V in [0, 255]).
  cv::Mat cells(1, kColourTableSize, CV_8UC3);
  for (int index = 0; index < kColourTableSize; ++index) {
    const int half = 1 << (7 - kColourBits);  // the centre of a cell
    auto value = [&](int shift) {
      return static_cast<uint8_t>(
          (((index >> shift) & ((1 << kColourBits) - 1)) << (8 - kColourBits)) +
          half);
    };
    cells.at<cv::Vec3b>(0, index) =
        cv::Vec3b(value(2 * kColourBits), value(kColourBits), value(0));
  }
  cv::Mat hsv;
  cv::cvtColor(cells, hsv, cv::COLOR_BGR2HSV);
  colour_bin_.resize(kColourTableSize);
  colour_votes_.resize(kColourTableSize);
  const int hues = options.hues;
  for (int index = 0; index < kColourTableSize; ++index) {
    const cv::Vec3b pixel = hsv.at<cv::Vec3b>(0, index);
    const double hue_degrees = pixel[0] * 2.0;
    const double saturation = pixel[1] / 255.0, value = pixel[2] / 255.0;
    if (options.kind == DescriptorKind::kHsvHistogram) {
      const int h = std::min(kHsvHueBins - 1,
                             static_cast<int>(hue_degrees / 360 * kHsvHueBins));
      const int s = std::min(kHsvSaturationBins - 1,
                             static_cast<int>(saturation * kHsvSaturationBins));
      const int v = std::min(kHsvValueBins - 1,
                             static_cast<int>(value * kHsvValueBins));
      colour_bin_[index] = static_cast<uint16_t>(
          (h * kHsvSaturationBins + s) * kHsvValueBins + v);
      continue;
    }
    int colour, second = -1;
    double second_share = 0;
    if (value < options.black_value) {
      colour = hues;  // black
    } else if (saturation < options.grey_saturation) {
      colour = value > options.white_value ? hues + 2 : hues + 1;
    } else {
      // Sectors of 360/hues degrees, the first centred on red.
      const double shifted = std::fmod(hue_degrees + 180.0 / hues, 360.0);
      const double position = shifted / 360 * hues;
      colour = std::min(hues - 1, static_cast<int>(position));
      if (options.soft_hues) {
        // Linear in the distance from the sector's centre: none of the
        // vote at the centre, half of it at the border.
        const double from_centre = position - colour - 0.5;
        second = (colour + (from_centre < 0 ? hues - 1 : 1)) % hues;
        second_share = std::abs(from_centre);
      }
    }
    colour_bin_[index] = static_cast<uint16_t>(colour * kLbpBins);
    const int second_weight = static_cast<int>(std::lround(second_share * kVoteWeight));
    if (second >= 0 && second_weight > 0) {
      colour_votes_[index] = {static_cast<uint16_t>(second * kLbpBins),
                              static_cast<uint16_t>(kVoteWeight - second_weight),
                              static_cast<uint16_t>(second_weight)};
    } else {
      colour_votes_[index] = {static_cast<uint16_t>(colour * kLbpBins), kVoteWeight, 0};
    }
  }
}

std::array<double, 3> DescriptorExtractor::ChannelGains(
    const cv::Mat& bgr) const {
  std::array<double, 3> gains = {1, 1, 1};
  if (options_.colour_constancy == ColourConstancy::kNone) return gains;
  const cv::Scalar mean = cv::mean(bgr);
  if (options_.colour_constancy == ColourConstancy::kGreyWorld) {
    for (int c = 0; c < 3; ++c) gains[c] = 128.0 / std::max(mean[c], 1.0);
  } else {
    // The blackbody light whose colour best explains the channel means, up
    // to a brightness: least squares in log space. In Wien's approximation
    // a light of T kelvin multiplies channel c by exp(-x_c (1/T - 1/6500))
    // before the camera's gamma, so the lights form a line in log RGB
    // parametrised by 1/T. The line goes on past infinite T (bluer than
    // any blackbody), so that a blue scene is not pinned at the end of
    // the locus under one light and free under another.
    constexpr double kC2 = 1.4388e-2;  // second radiation constant, m K
    // Dominant wavelengths of the sRGB primaries: blue, green, red.
    constexpr double kWavelengths[3] = {464e-9, 549e-9, 612e-9};
    constexpr double kGamma = 2.2;
    // The range of 1/T - 1/6500, in 1/K: from 1500 K to 250 "negative
    // mired" past infinity.
    constexpr double kWarmest = 1 / 1500.0 - 1 / 6500.0;
    constexpr double kColdest = -250e-6 - 1 / 6500.0;
    double direction[3], log_mean[3], direction_mean = 0, log_mean_mean = 0;
    for (int c = 0; c < 3; ++c) {
      direction[c] = -kC2 / kWavelengths[c] / kGamma;
      log_mean[c] = std::log(std::max(mean[c], 1.0));
      direction_mean += direction[c] / 3;
      log_mean_mean += log_mean[c] / 3;
    }
    double along = 0, norm = 0;
    for (int c = 0; c < 3; ++c) {
      along += (log_mean[c] - log_mean_mean) * (direction[c] - direction_mean);
      norm += (direction[c] - direction_mean) * (direction[c] - direction_mean);
    }
    const double inverse_kelvin = std::clamp(along / norm, kColdest, kWarmest);
    const double level = log_mean_mean - inverse_kelvin * direction_mean;
    for (int c = 0; c < 3; ++c) {
      gains[c] = 128.0 / std::exp(level + inverse_kelvin * direction[c]);
    }
  }
  for (double& g : gains) g = std::clamp(g, 0.125, 8.0);
  return gains;
}

void DescriptorExtractor::ChannelTables(const std::array<double, 3>& gains,
                                        std::array<uint16_t, 256>* blue,
                                        std::array<uint16_t, 256>* green,
                                        std::array<uint16_t, 256>* red) const {
  std::array<uint16_t, 256>* tables[3] = {blue, green, red};
  const int shifts[3] = {2 * kColourBits, kColourBits, 0};
  for (int c = 0; c < 3; ++c) {
    for (int v = 0; v < 256; ++v) {
      const int corrected =
          std::min(255, static_cast<int>(v * gains[c] + 0.5));
      (*tables[c])[v] =
          static_cast<uint16_t>((corrected >> (8 - kColourBits)) << shifts[c]);
    }
  }
}

std::vector<std::vector<uint32_t>> DescriptorExtractor::CellOffsets(int cols) const {
  std::vector<std::vector<uint32_t>> offsets(options_.bands, std::vector<uint32_t>(cols));
  for (int band = 0; band < options_.bands; ++band) {
    for (int x = 0; x < cols; ++x) {
      const int64_t region = static_cast<int64_t>(x) * options_.regions / cols;
      offsets[band][x] = static_cast<uint32_t>(
          (band * options_.regions + region) * bins_per_region_);
    }
  }
  return offsets;
}

void DescriptorExtractor::CountLbpByColour(
    const cv::Mat& bgr, bool by_colour, const std::array<double, 3>& gains,
    std::vector<uint32_t>* histogram) const {
  // The luma of the colour-corrected image, so that the LBP threshold means
  // the same under any light; brought to a mean of 100 rather than 128 so
  // that fewer bright pixels saturate.
  cv::Mat grey;
  if (options_.colour_constancy == ColourConstancy::kNone) {
    // Exact: adding a constant to every channel adds it to the luma.
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  } else {
    const float level = 100.0f / 128.0f;
    const cv::Matx13f luma(static_cast<float>(0.114 * gains[0] * level),
                           static_cast<float>(0.587 * gains[1] * level),
                           static_cast<float>(0.299 * gains[2] * level));
    cv::transform(bgr, grey, luma);
  }
  std::array<uint16_t, 256> blue{}, green{}, red{};
  if (by_colour) ChannelTables(gains, &blue, &green, &red);
  const int rows = bgr.rows, cols = bgr.cols;
  const std::vector<std::vector<uint32_t>> offsets = CellOffsets(cols);
  const std::array<uint8_t, 256>& uniform = UniformLbpBins();
  std::vector<uint8_t> codes(cols);
  std::vector<uint16_t> colours(cols, 0);
  // The part of each pixel's vote that goes to the neighbouring hue, out
  // of kVoteWeight (soft_hues), and that hue's first bin.
  std::vector<ColourVote> votes(cols, ColourVote{0, kVoteWeight, 0});
  // Two interleaved histograms: neighbouring pixels often fall in the same
  // bin, and alternating between copies keeps increments independent.
  const size_t size = histogram->size();
  std::vector<uint32_t> counts(2 * size, 0);
  uint32_t* const even = counts.data();
  uint32_t* const odd = counts.data() + size;
  for (int y = 1; y + 1 < rows; ++y) {
    const uint32_t* column_offset =
        offsets[static_cast<int64_t>(y) * options_.bands / rows].data();
    LbpCodesRow(grey.ptr<uint8_t>(y - 1), grey.ptr<uint8_t>(y),
                grey.ptr<uint8_t>(y + 1), cols, options_.lbp_threshold,
                codes.data());
    if (by_colour) {
      const uint8_t* pixel = bgr.ptr<uint8_t>(y);
      for (int x = 1; x + 1 < cols; ++x) {
        const uint8_t* p = pixel + 3 * x;
        const int cell = blue[p[0]] | green[p[1]] | red[p[2]];
        colours[x] = colour_bin_[cell];
        votes[x] = colour_votes_[cell];
      }
    }
    auto count = [&](uint32_t* counts, int x) {
      const uint32_t base = column_offset[x] + uniform[codes[x]];
      counts[base + colours[x]] += votes[x].weight;
      counts[base + votes[x].second_bin] += votes[x].second_weight;
    };
    int x = 1;
    for (; x + 2 < cols; x += 2) {
      count(even, x);
      count(odd, x + 1);
    }
    for (; x + 1 < cols; ++x) count(even, x);
  }
  for (size_t i = 0; i < size; ++i) (*histogram)[i] = even[i] + odd[i];
}

void DescriptorExtractor::CountHsv(const cv::Mat& bgr,
                                   const std::array<double, 3>& gains,
                                   std::vector<uint32_t>* histogram) const {
  std::array<uint16_t, 256> blue{}, green{}, red{};
  ChannelTables(gains, &blue, &green, &red);
  const int cols = bgr.cols;
  const std::vector<std::vector<uint32_t>> offsets = CellOffsets(cols);
  uint32_t* const counts = histogram->data();
  for (int y = 0; y < bgr.rows; ++y) {
    const uint32_t* column_offset =
        offsets[static_cast<int64_t>(y) * options_.bands / bgr.rows].data();
    const uint8_t* pixel = bgr.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      const uint8_t* p = pixel + 3 * x;
      ++counts[column_offset[x] +
               colour_bin_[blue[p[0]] | green[p[1]] | red[p[2]]]];
    }
  }
}

absl::StatusOr<std::vector<float>> DescriptorExtractor::Compute(
    const cv::Mat& bgr, std::optional<double> yaw) const {
  if (bgr.type() != CV_8UC3) {
    return absl::InvalidArgumentError("the descriptor needs a BGR image");
  }
  if (bgr.rows < 3 || bgr.cols < 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the image is ", bgr.cols, "x", bgr.rows,
        " pixels: at least 3x3 are needed"));
  }
  const bool heading = options_.heading_weight > 0;
  if (heading && (!yaw.has_value() || !std::isfinite(*yaw))) {
    return absl::InvalidArgumentError(
        "this descriptor uses the heading: a finite yaw is needed");
  }
  const int histogram_size = bins_per_region_ * options_.regions * options_.bands;
  std::vector<uint32_t> histogram(histogram_size, 0);
  cv::Mat image = bgr;
  if (options_.smoothing > 0) {
    const int size = 2 * options_.smoothing + 1;
    cv::blur(bgr, image, cv::Size(size, size));
  }
  const std::array<double, 3> gains = ChannelGains(image);
  switch (options_.kind) {
    case DescriptorKind::kLbpByHsv:
      CountLbpByColour(image, /*by_colour=*/true, gains, &histogram);
      break;
    case DescriptorKind::kGreyLbp:
      CountLbpByColour(image, /*by_colour=*/false, gains, &histogram);
      break;
    case DescriptorKind::kHsvHistogram:
      CountHsv(image, gains, &histogram);
      break;
  }
  uint64_t total = 0;
  for (uint32_t count : histogram) total += count;
  const double scale = total > 0 ? 1.0 / static_cast<double>(total) : 0.0;
  std::vector<float> features(size_);
  const bool root = options_.normalisation == Normalisation::kSqrt;
  for (int i = 0; i < histogram_size; ++i) {
    const double share = histogram[i] * scale;
    features[i] = static_cast<float>(root ? std::sqrt(share) : share);
  }
  if (heading) {
    features[histogram_size] =
        static_cast<float>(options_.heading_weight * std::cos(*yaw));
    features[histogram_size + 1] =
        static_cast<float>(options_.heading_weight * std::sin(*yaw));
  }
  return features;
}

cv::Mat DescriptorExtractor::ColourClassImage(const cv::Mat& input) const {
  cv::Mat classes(input.size(), CV_8U, cv::Scalar(0));
  if (options_.kind != DescriptorKind::kLbpByHsv || input.type() != CV_8UC3) {
    return classes;
  }
  cv::Mat bgr = input;
  if (options_.smoothing > 0) {
    const int size = 2 * options_.smoothing + 1;
    cv::blur(input, bgr, cv::Size(size, size));
  }
  std::array<uint16_t, 256> blue{}, green{}, red{};
  ChannelTables(ChannelGains(bgr), &blue, &green, &red);
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* pixel = bgr.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const uint8_t* p = pixel + 3 * x;
      classes.at<uint8_t>(y, x) = static_cast<uint8_t>(
          colour_bin_[blue[p[0]] | green[p[1]] | red[p[2]]] / kLbpBins);
    }
  }
  return classes;
}

}  // namespace hyselam::localization
