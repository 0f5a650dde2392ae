// Global image descriptors of SeLoViS (DESIGN.md section 3): LBPbyHSV and
// the two baselines it is compared with, a grey LBP histogram and an HSV
// colour histogram, all computed the same way (same colour correction,
// regions, normalisation and heading features).
//
// LBPbyHSV: the uniform LBP(8,1) code of every pixel (58 uniform patterns
// and one bin for all the others: 59 bins), counted in the histogram of the
// basic colour class of the pixel in HSV: `hues` chromatic classes (hue
// sectors, red centred on the first) plus black, grey and white. Each image
// region (vertical strips, left to right) has its own histograms.
//
// Thread-safety: a DescriptorExtractor is immutable after construction;
// Compute may be called from any number of threads.
#ifndef HYSELAM_SERVER_LOCALIZATION_DESCRIPTOR_H_
#define HYSELAM_SERVER_LOCALIZATION_DESCRIPTOR_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace hyselam::localization {

enum class DescriptorKind {
  kLbpByHsv,      // uniform LBP per basic colour of the centre pixel
  kGreyLbp,       // baseline: uniform LBP of the grey image
  kHsvHistogram,  // baseline: hue x saturation x value histogram
};

// How the light's colour and brightness are taken out before colours are
// classed. The gains are per channel, on the encoded pixel values.
enum class ColourConstancy {
  kNone,
  // Each channel scaled so its mean is mid-grey. Cancels any light, and
  // also the colour of a view that shows one surface only.
  kGreyWorld,
  // The grey-world estimate of the light restricted to daylight and lamp
  // colours: blackbody lights (Wien's approximation, 1500 K up to past
  // infinite temperature) seen through a gamma-2.2 camera with sRGB
  // primaries. A view's own green or magenta cast is kept; only its
  // blue-yellow cast is taken for the light's.
  kPlanckianGreyWorld,
};

enum class Normalisation {
  kL1,    // the bins sum to 1
  kSqrt,  // square roots of the L1 bins: unit L2 norm (Hellinger)
};

// Uniform LBP(8,1): 58 uniform codes and one bin for the rest.
inline constexpr int kLbpBins = 59;
// Achromatic colour classes added to the hue sectors: black, grey, white.
inline constexpr int kAchromaticClasses = 3;
// HSV baseline quantisation: hue x saturation x value.
inline constexpr int kHsvHueBins = 16;
inline constexpr int kHsvSaturationBins = 4;
inline constexpr int kHsvValueBins = 4;

struct DescriptorOptions {
  DescriptorKind kind = DescriptorKind::kLbpByHsv;
  // Chromatic classes (hue sectors) of LBPbyHSV; 1 to 64.
  int hues = 8;
  // Basic colour thresholds on HSV in [0, 1]: value below `black_value` is
  // black; saturation below `grey_saturation` is grey, or white when its
  // value is above `white_value`.
  double black_value = 0.2;
  double grey_saturation = 0.2;
  double white_value = 0.75;
  // The image is cut into regions x bands cells, each with histograms of
  // its own: `regions` vertical strips (2: left and right halves; 3: with
  // the middle, around a corridor's vanishing point) and `bands`
  // horizontal ones (2: above and below the middle row); 1 to 8 each.
  int regions = 3;
  int bands = 1;
  // A pixel whose hue is off its sector's centre gives part of its vote to
  // the neighbouring sector (half at the border), so that a small error in
  // the estimate of the light does not move whole surfaces between
  // classes.
  bool soft_hues = true;
  Normalisation normalisation = Normalisation::kSqrt;
  ColourConstancy colour_constancy = ColourConstancy::kPlanckianGreyWorld;
  // An LBP bit is set when the neighbour is at least the centre plus this
  // many grey levels (of the colour-corrected image): flat areas then give
  // one code instead of codes drawn by the sensor noise. 0 is plain LBP.
  int lbp_threshold = 5;
  // Box filter of (2 smoothing + 1)^2 pixels before anything else: sensor
  // noise flips the colour class of pixels near a class boundary and the
  // LBP codes of flat areas; 0 for none.
  int smoothing = 2;
  // > 0: the features end with heading_weight * (cos yaw, sin yaw).
  double heading_weight = 0;
};

// INVALID_ARGUMENT naming the field that is out of range.
absl::Status ValidateDescriptorOptions(const DescriptorOptions& options);

// A name that identifies the features exactly: two descriptors with the
// same name are comparable ("lbp_hsv/h8/r2/sqrt/gw", "lbp_grey/r2/l1").
std::string DescriptorName(const DescriptorOptions& options);

// Colour classes of LBPbyHSV (hues + 3), bins per image cell, and the
// length of the feature vector.
int ColourClasses(const DescriptorOptions& options);
int BinsPerRegion(const DescriptorOptions& options);
int DescriptorSize(const DescriptorOptions& options);

// The uniform-pattern bin (0..58) of each 8-bit LBP code.
const std::array<uint8_t, 256>& UniformLbpBins();

class DescriptorExtractor {
 public:
  // REQUIRES: ValidateDescriptorOptions(options).ok().
  explicit DescriptorExtractor(const DescriptorOptions& options);

  const DescriptorOptions& options() const { return options_; }
  int size() const { return size_; }

  // The per-channel gains (blue, green, red) the colour constancy gives
  // this image; all 1 for kNone.
  std::array<double, 3> ChannelGains(const cv::Mat& bgr) const;

  // The descriptor of a BGR image (CV_8UC3, at least 3x3 pixels).
  // INVALID_ARGUMENT for another image type or size, or when the heading is
  // used and `yaw` is missing or not finite.
  absl::StatusOr<std::vector<float>> Compute(
      const cv::Mat& bgr, std::optional<double> yaw = std::nullopt) const;

  // The basic colour class of every pixel (after the colour correction), as
  // LBPbyHSV counts it: 0..hues-1 hue sectors, then black, grey, white.
  // For tests and pictures.
  cv::Mat ColourClassImage(const cv::Mat& bgr) const;

 private:
  // Colour tables indexed by 5-bit-per-channel BGR: b << 10 | g << 5 | r.
  static constexpr int kColourBits = 5;
  static constexpr int kColourTableSize = 1 << (3 * kColourBits);

  void ChannelTables(const std::array<double, 3>& gains,
                     std::array<uint16_t, 256>* blue,
                     std::array<uint16_t, 256>* green,
                     std::array<uint16_t, 256>* red) const;
  // Per band (row strip), the first bin of each column's cell.
  std::vector<std::vector<uint32_t>> CellOffsets(int cols) const;
  void CountLbpByColour(const cv::Mat& bgr, bool by_colour,
                        const std::array<double, 3>& gains,
                        std::vector<uint32_t>* histogram) const;
  void CountHsv(const cv::Mat& bgr, const std::array<double, 3>& gains,
                std::vector<uint32_t>* histogram) const;

  DescriptorOptions options_;
  int size_ = 0;
  int bins_per_region_ = 0;
  // LBPbyHSV: colour class times kLbpBins; HSV baseline: the HSV bin.
  std::vector<uint16_t> colour_bin_;
  // LBPbyHSV: how each colour cell's vote is shared with a second hue.
  struct ColourVote {
    uint16_t second_bin;  // colour class times kLbpBins
    uint16_t weight;      // of colour_bin_, out of kVoteWeight
    uint16_t second_weight;
  };
  static constexpr uint16_t kVoteWeight = 16;
  std::vector<ColourVote> colour_votes_;
};

}  // namespace hyselam::localization

#endif  // HYSELAM_SERVER_LOCALIZATION_DESCRIPTOR_H_
