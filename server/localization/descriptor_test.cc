// Descriptor properties: sizes, LBP codes, colour classes, normalisation,
// invariances and bad input.

#include "server/localization/descriptor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <set>

namespace hyselam::localization {
namespace {

// Textured colour blocks with values well inside [0, 255].
cv::Mat Patchwork(uint32_t seed, int width = 96, int height = 64) {
  std::mt19937 random(seed);
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int block = (y / 16) * 16 + x / 16;
      std::mt19937 colour(seed * 977 + block);
      const int texture = static_cast<int>(random() % 30);
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uint8_t>(40 + colour() % 150 + texture),
                                            static_cast<uint8_t>(40 + colour() % 150 + texture),
                                            static_cast<uint8_t>(40 + colour() % 150 + texture));
    }
  }
  return image;
}

DescriptorOptions Plain(DescriptorKind kind) {
  DescriptorOptions options;
  options.kind = kind;
  options.colour_constancy = ColourConstancy::kNone;
  options.smoothing = 0;
  options.lbp_threshold = 0;
  options.regions = 1;
  options.normalisation = Normalisation::kL1;
  options.soft_hues = false;
  return options;
}

double L1Distance(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d += std::abs(a[i] - b[i]);
  return d;
}

TEST(DescriptorTest, SizesFollowColoursRegionsAndHeading) {
  DescriptorOptions options;  // 8 hues + 3, three regions
  EXPECT_EQ(DescriptorSize(options), 11 * 59 * 3);
  options.heading_weight = 0.5;
  EXPECT_EQ(DescriptorSize(options), 11 * 59 * 3 + 2);
  options.heading_weight = 0;
  options.hues = 6;
  options.regions = 3;
  EXPECT_EQ(DescriptorSize(options), 9 * 59 * 3);
  options.kind = DescriptorKind::kGreyLbp;
  EXPECT_EQ(DescriptorSize(options), 59 * 3);
  options.kind = DescriptorKind::kHsvHistogram;
  EXPECT_EQ(DescriptorSize(options), 16 * 4 * 4 * 3);
  DescriptorExtractor extractor(options);
  auto features = extractor.Compute(Patchwork(1));
  ASSERT_TRUE(features.ok());
  EXPECT_EQ(static_cast<int>(features->size()), extractor.size());
}

TEST(DescriptorTest, UniformPatternsHaveFiftyEightBinsAndTheRestOne) {
  const std::array<uint8_t, 256>& bins = UniformLbpBins();
  std::set<int> uniform;
  int others = 0;
  for (int code = 0; code < 256; ++code) {
    if (bins[code] == kLbpBins - 1) ++others;
    else uniform.insert(bins[code]);
  }
  EXPECT_EQ(uniform.size(), 58u);
  EXPECT_EQ(others, 256 - 58);
  // 0, 255 and a single arc are uniform; alternating bits are not.
  EXPECT_NE(bins[0], kLbpBins - 1);
  EXPECT_NE(bins[255], kLbpBins - 1);
  EXPECT_NE(bins[0b00011100], kLbpBins - 1);
  EXPECT_EQ(bins[0b01010101], kLbpBins - 1);
}

TEST(DescriptorTest, FlatImageHasOneCodeAndTheThresholdChoosesWhich) {
  const cv::Mat flat(20, 20, CV_8UC3, cv::Scalar(90, 90, 90));
  DescriptorOptions options = Plain(DescriptorKind::kGreyLbp);
  // Every neighbour equals the centre: all bits set.
  auto plain = DescriptorExtractor(options).Compute(flat);
  ASSERT_TRUE(plain.ok());
  EXPECT_FLOAT_EQ((*plain)[UniformLbpBins()[255]], 1.0f);
  // With a threshold, no neighbour reaches centre + threshold: code 0.
  options.lbp_threshold = 3;
  auto thresholded = DescriptorExtractor(options).Compute(flat);
  ASSERT_TRUE(thresholded.ok());
  EXPECT_FLOAT_EQ((*thresholded)[UniformLbpBins()[0]], 1.0f);
}

TEST(DescriptorTest, L1BinsSumToOneAndSqrtBinsHaveUnitNorm) {
  for (DescriptorKind kind :
       {DescriptorKind::kLbpByHsv, DescriptorKind::kGreyLbp, DescriptorKind::kHsvHistogram}) {
    DescriptorOptions options;
    options.kind = kind;
    options.normalisation = Normalisation::kL1;
    auto l1 = DescriptorExtractor(options).Compute(Patchwork(2));
    ASSERT_TRUE(l1.ok());
    EXPECT_NEAR(std::accumulate(l1->begin(), l1->end(), 0.0), 1.0, 1e-5);
    options.normalisation = Normalisation::kSqrt;
    auto root = DescriptorExtractor(options).Compute(Patchwork(2));
    ASSERT_TRUE(root.ok());
    double norm = 0;
    for (float v : *root) norm += v * v;
    EXPECT_NEAR(norm, 1.0, 1e-5);
    for (size_t i = 0; i < root->size(); ++i) {
      EXPECT_NEAR((*root)[i], std::sqrt((*l1)[i]), 1e-5);
    }
  }
}

TEST(DescriptorTest, LbpIsInvariantToABrightnessShift) {
  const cv::Mat image = Patchwork(3);
  cv::Mat brighter;
  image.convertTo(brighter, -1, 1.0, 35.0);  // no value reaches 255
  for (int threshold : {0, 5}) {
    for (int smoothing : {0, 1}) {
      DescriptorOptions options = Plain(DescriptorKind::kGreyLbp);
      options.lbp_threshold = threshold;
      options.smoothing = smoothing;
      DescriptorExtractor extractor(options);
      auto a = extractor.Compute(image), b = extractor.Compute(brighter);
      ASSERT_TRUE(a.ok() && b.ok());
      EXPECT_EQ(*a, *b) << "threshold " << threshold << " smoothing " << smoothing;
    }
  }
}

TEST(DescriptorTest, BasicColoursOfPureColours) {
  DescriptorOptions options = Plain(DescriptorKind::kLbpByHsv);
  DescriptorExtractor extractor(options);
  cv::Mat image(1, 6, CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = {0, 0, 230};      // red
  image.at<cv::Vec3b>(0, 1) = {0, 230, 0};      // green
  image.at<cv::Vec3b>(0, 2) = {230, 0, 0};      // blue
  image.at<cv::Vec3b>(0, 3) = {10, 10, 10};     // black
  image.at<cv::Vec3b>(0, 4) = {120, 120, 120};  // grey
  image.at<cv::Vec3b>(0, 5) = {250, 250, 250};  // white
  const cv::Mat classes = extractor.ColourClassImage(image);
  // Sectors of 45 degrees, the first centred on red: green (120) in 3,
  // blue (240) in 5; then black 8, grey 9, white 10.
  EXPECT_EQ(classes.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(classes.at<uint8_t>(0, 1), 3);
  EXPECT_EQ(classes.at<uint8_t>(0, 2), 5);
  EXPECT_EQ(classes.at<uint8_t>(0, 3), 8);
  EXPECT_EQ(classes.at<uint8_t>(0, 4), 9);
  EXPECT_EQ(classes.at<uint8_t>(0, 5), 10);
}

TEST(DescriptorTest, LbpByHsvCountsEachRegionInItsOwnColours) {
  // Left half red, right half blue, both flat.
  cv::Mat image(10, 20, CV_8UC3, cv::Scalar(0, 0, 220));
  image(cv::Rect(10, 0, 10, 10)).setTo(cv::Scalar(220, 0, 0));
  DescriptorOptions options = Plain(DescriptorKind::kLbpByHsv);
  options.regions = 2;
  DescriptorExtractor extractor(options);
  auto features = extractor.Compute(image);
  ASSERT_TRUE(features.ok());
  const int per_region = BinsPerRegion(options);
  double left_red = 0, right_blue = 0;
  for (int b = 0; b < kLbpBins; ++b) {
    left_red += (*features)[0 * kLbpBins + b];
    right_blue += (*features)[per_region + 5 * kLbpBins + b];
  }
  EXPECT_NEAR(left_red + right_blue, 1.0, 1e-5);
  EXPECT_NEAR(left_red, 0.5, 0.06);
}

TEST(DescriptorTest, SoftHuesShareAVoteWithTheNearestSector) {
  // Left half red (hue 0, the centre of sector 0), right half blue (hue
  // 240: a third of a sector past the centre of sector 5, towards 6).
  cv::Mat image(10, 20, CV_8UC3, cv::Scalar(0, 0, 220));
  image(cv::Rect(10, 0, 10, 10)).setTo(cv::Scalar(220, 0, 0));
  DescriptorOptions options = Plain(DescriptorKind::kLbpByHsv);
  options.regions = 2;
  options.soft_hues = true;
  DescriptorExtractor extractor(options);
  auto features = extractor.Compute(image);
  ASSERT_TRUE(features.ok());
  const int per_region = BinsPerRegion(options);
  auto colour_share = [&](int region, int colour) {
    double share = 0;
    for (int b = 0; b < kLbpBins; ++b) {
      share += (*features)[region * per_region + colour * kLbpBins + b];
    }
    return share;
  };
  EXPECT_NEAR(colour_share(0, 0), 0.5, 1e-5);
  EXPECT_NEAR(colour_share(1, 5), 0.5 * 11 / 16, 1e-5);  // 2/3, in 16ths
  EXPECT_NEAR(colour_share(1, 6), 0.5 * 5 / 16, 1e-5);
  EXPECT_NEAR(colour_share(1, 4), 0.0, 1e-9);
}

TEST(DescriptorTest, GreyWorldCancelsAPerChannelGain) {
  const cv::Mat image = Patchwork(4);
  std::vector<cv::Mat> channels;
  cv::split(image, channels);
  channels[0].convertTo(channels[0], -1, 0.6);  // a warm light: less blue
  channels[2].convertTo(channels[2], -1, 1.2);
  cv::Mat warm;
  cv::merge(channels, warm);
  DescriptorOptions options;
  options.colour_constancy = ColourConstancy::kGreyWorld;
  DescriptorExtractor corrected(options);
  options.colour_constancy = ColourConstancy::kNone;
  DescriptorExtractor uncorrected(options);
  const double with = L1Distance(*corrected.Compute(image), *corrected.Compute(warm));
  const double without = L1Distance(*uncorrected.Compute(image), *uncorrected.Compute(warm));
  EXPECT_LT(with, 0.5 * without);
}

TEST(DescriptorTest, PlanckianGainsFollowTheLightAndKeepAGreenCast) {
  DescriptorExtractor extractor{DescriptorOptions()};
  // A warm light (more red, less blue) on a grey scene: the gains undo it.
  const cv::Mat warm(16, 16, CV_8UC3, cv::Scalar(75, 100, 112));
  const std::array<double, 3> gains = extractor.ChannelGains(warm);
  EXPECT_GT(gains[0], gains[1]);
  EXPECT_GT(gains[1], gains[2]);
  EXPECT_NEAR(75 * gains[0], 128, 15);
  EXPECT_NEAR(112 * gains[2], 128, 15);
  // A green scene under a neutral light stays green: no blackbody light is
  // green.
  const cv::Mat green(16, 16, CV_8UC3, cv::Scalar(90, 150, 90));
  const std::array<double, 3> g = extractor.ChannelGains(green);
  EXPECT_GT(150 * g[1], 1.3 * 90 * g[0]);
  EXPECT_GT(150 * g[1], 1.3 * 90 * g[2]);
}

TEST(DescriptorTest, HeadingFeaturesNeedAYaw) {
  DescriptorOptions options;
  options.heading_weight = 0.3;
  DescriptorExtractor extractor(options);
  EXPECT_TRUE(absl::IsInvalidArgument(extractor.Compute(Patchwork(5)).status()));
  auto features = extractor.Compute(Patchwork(5), 1.0);
  ASSERT_TRUE(features.ok());
  EXPECT_NEAR(features->at(features->size() - 2), 0.3 * std::cos(1.0), 1e-6);
  EXPECT_NEAR(features->back(), 0.3 * std::sin(1.0), 1e-6);
}

TEST(DescriptorTest, RefusesOtherImageTypesAndTinyImages) {
  DescriptorExtractor extractor{DescriptorOptions()};
  EXPECT_TRUE(absl::IsInvalidArgument(
      extractor.Compute(cv::Mat(10, 10, CV_8UC1, cv::Scalar(1))).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(
      extractor.Compute(cv::Mat(2, 10, CV_8UC3, cv::Scalar(1, 2, 3))).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(extractor.Compute(cv::Mat()).status()));
}

TEST(DescriptorTest, OptionsOutOfRangeAreRefused) {
  DescriptorOptions options;
  options.hues = 0;
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateDescriptorOptions(options)));
  options = DescriptorOptions();
  options.regions = 9;
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateDescriptorOptions(options)));
  options = DescriptorOptions();
  options.white_value = 1.5;
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateDescriptorOptions(options)));
  EXPECT_TRUE(ValidateDescriptorOptions(DescriptorOptions()).ok());
  EXPECT_NE(DescriptorName(DescriptorOptions()), DescriptorName(options));
}

}  // namespace
}  // namespace hyselam::localization
