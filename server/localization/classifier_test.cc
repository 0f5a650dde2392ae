// The SVM with Platt scaling on synthetic features whose truth is known.

#include "server/localization/classifier.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace hyselam::localization {
namespace {

using ::testing::HasSubstr;

// Features the classifier sees as a 2-dimensional "descriptor": the grey
// LBP size would be 59, so a matching descriptor is made up here.
DescriptorOptions FeatureSpace() {
  DescriptorOptions options;
  options.kind = DescriptorKind::kGreyLbp;
  options.regions = 1;
  return options;  // 59 features
}

// `per_class` samples of each class around its centre, with noise `spread`;
// class k's centre is at distance `separation` from the others.
std::vector<Sample> Blobs(int classes, int per_class, double separation, double spread,
                          uint32_t seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0, spread);
  std::vector<Sample> samples;
  const int dims = DescriptorSize(FeatureSpace());
  for (int k = 0; k < classes; ++k) {
    for (int i = 0; i < per_class; ++i) {
      Sample s;
      s.label = "place_" + std::to_string(k);
      s.features.resize(dims);
      for (int d = 0; d < dims; ++d) {
        s.features[d] = static_cast<float>((d % classes == k ? separation : 0) + noise(random));
      }
      s.key = random();
      samples.push_back(std::move(s));
    }
  }
  return samples;
}

int ArgMax(const std::vector<double>& p) {
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

TEST(ClassifierTest, SeparableClassesAreLearnedWithConfidentProbabilities) {
  for (Kernel kernel : {Kernel::kLinear, Kernel::kRbf}) {
    TrainOptions options;
    options.kernel = kernel;
    TrainReport report;
    std::vector<std::string> stages;
    auto classifier = PlaceClassifier::Train(
        Blobs(3, 30, 1.0, 0.1, 1), FeatureSpace(), options,
        [&](const std::string& stage, double) { stages.push_back(stage); }, &report);
    ASSERT_TRUE(classifier.ok()) << classifier.status();
    EXPECT_EQ(classifier->labels().size(), 3u);
    EXPECT_DOUBLE_EQ(report.holdout_accuracy, 1.0) << KernelName(kernel);
    EXPECT_LT(report.brier_score, 0.1);
    EXPECT_FALSE(stages.empty());
    for (const Sample& sample : Blobs(3, 10, 1.0, 0.1, 99)) {
      auto p = classifier->Probabilities(sample.features);
      ASSERT_TRUE(p.ok());
      EXPECT_NEAR(std::accumulate(p->begin(), p->end(), 0.0), 1.0, 1e-9);
      EXPECT_EQ(classifier->labels()[ArgMax(*p)], sample.label);
      EXPECT_GT((*p)[ArgMax(*p)], 0.6);
    }
  }
}

TEST(ClassifierTest, OverlappingClassesGetCalibratedProbabilities) {
  // Hard enough that a fifth or so of the samples are wrong: the
  // probabilities must say so.
  TrainOptions options;
  options.kernel = Kernel::kLinear;
  TrainReport report;
  auto classifier =
      PlaceClassifier::Train(Blobs(4, 120, 0.25, 0.35, 2), FeatureSpace(), options, nullptr,
                             &report);
  ASSERT_TRUE(classifier.ok()) << classifier.status();
  std::vector<std::vector<double>> probabilities;
  std::vector<int> truth;
  int correct = 0;
  for (const Sample& sample : Blobs(4, 150, 0.25, 0.35, 77)) {
    probabilities.push_back(*classifier->Probabilities(sample.features));
    truth.push_back(sample.label.back() - '0');
    correct += ArgMax(probabilities.back()) == truth.back();
  }
  const double accuracy = static_cast<double>(correct) / truth.size();
  EXPECT_GT(accuracy, 0.55);
  EXPECT_LT(accuracy, 0.98);
  // Mean confidence close to the accuracy; a small calibration error.
  double confidence = 0;
  for (const auto& p : probabilities) confidence += p[ArgMax(p)];
  confidence /= probabilities.size();
  EXPECT_NEAR(confidence, accuracy, 0.08);
  EXPECT_LT(ExpectedCalibrationError(probabilities, truth), 0.08);
  EXPECT_LT(report.expected_calibration_error, 0.15);
  EXPECT_GT(report.brier_score, 0.05);
}

TEST(ClassifierTest, SerialisedModelGivesTheSameProbabilities) {
  for (Kernel kernel : {Kernel::kLinear, Kernel::kRbf}) {
    TrainOptions options;
    options.kernel = kernel;
    auto classifier = PlaceClassifier::Train(Blobs(3, 20, 0.5, 0.3, 3), FeatureSpace(),
                                             options, nullptr, nullptr);
    ASSERT_TRUE(classifier.ok());
    const std::string model = classifier->Serialize();
    EXPECT_THAT(model, HasSubstr("hyselam-place-classifier"));
    auto loaded = PlaceClassifier::Deserialize(model);
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    EXPECT_EQ(loaded->labels(), classifier->labels());
    EXPECT_EQ(loaded->kernel(), kernel);
    EXPECT_EQ(DescriptorName(loaded->descriptor()), DescriptorName(FeatureSpace()));
    for (const Sample& sample : Blobs(3, 5, 0.5, 0.3, 33)) {
      auto a = *classifier->Probabilities(sample.features);
      auto b = *loaded->Probabilities(sample.features);
      for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-6);
    }
  }
}

TEST(ClassifierTest, PlacesWithTooFewSamplesAreSkippedAndReported) {
  std::vector<Sample> samples = Blobs(3, 12, 1.0, 0.1, 4);
  std::vector<Sample> few = Blobs(4, 3, 1.0, 0.1, 5);
  for (Sample& s : few) {
    if (s.label == "place_3") samples.push_back(s);
  }
  TrainReport report;
  auto classifier =
      PlaceClassifier::Train(samples, FeatureSpace(), TrainOptions(), nullptr, &report);
  ASSERT_TRUE(classifier.ok()) << classifier.status();
  EXPECT_EQ(classifier->labels().size(), 3u);
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_EQ(report.skipped[0].first, "place_3");
  EXPECT_EQ(report.skipped[0].second, 3);
}

TEST(ClassifierTest, FewerThanTwoTrainablePlacesIsAPrecondition) {
  std::vector<Sample> samples = Blobs(1, 12, 1.0, 0.1, 6);
  auto one = PlaceClassifier::Train(samples, FeatureSpace(), TrainOptions(), nullptr, nullptr);
  EXPECT_TRUE(absl::IsFailedPrecondition(one.status())) << one.status();
  auto none = PlaceClassifier::Train({}, FeatureSpace(), TrainOptions(), nullptr, nullptr);
  EXPECT_TRUE(absl::IsFailedPrecondition(none.status()));
}

TEST(ClassifierTest, BadFeaturesAreRefused) {
  std::vector<Sample> samples = Blobs(2, 10, 1.0, 0.1, 7);
  samples[3].features.pop_back();
  EXPECT_TRUE(absl::IsInvalidArgument(
      PlaceClassifier::Train(samples, FeatureSpace(), TrainOptions(), nullptr, nullptr)
          .status()));
  samples = Blobs(2, 10, 1.0, 0.1, 7);
  samples[2].features[0] = std::nanf("");
  EXPECT_TRUE(absl::IsInvalidArgument(
      PlaceClassifier::Train(samples, FeatureSpace(), TrainOptions(), nullptr, nullptr)
          .status()));
  auto classifier = PlaceClassifier::Train(Blobs(2, 10, 1.0, 0.1, 8), FeatureSpace(),
                                           TrainOptions(), nullptr, nullptr);
  ASSERT_TRUE(classifier.ok());
  EXPECT_TRUE(absl::IsInvalidArgument(
      classifier->Probabilities(std::vector<float>(3, 0.0f)).status()));
}

TEST(ClassifierTest, GarbageModelsAreRefused) {
  for (const std::string& model :
       {std::string(""), std::string("not yaml {{{"), std::string("%YAML:1.0\nformat: x\n"),
        std::string("%YAML:1.0\n---\nformat: hyselam-place-classifier\nversion: 99\n")}) {
    auto loaded = PlaceClassifier::Deserialize(model);
    EXPECT_TRUE(absl::IsInvalidArgument(loaded.status())) << model;
  }
}

TEST(ClassifierTest, PlattFitRecoversAKnownSigmoid) {
  // Labels drawn from P(y = 1 | f) = 1 / (1 + exp(-2 f + 0.5)).
  std::mt19937 random(9);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<double> f;
  std::vector<bool> y;
  for (int i = 0; i < 20000; ++i) {
    const double value = uniform(random) * 6 - 3;
    f.push_back(value);
    y.push_back(uniform(random) < 1 / (1 + std::exp(-2 * value + 0.5)));
  }
  const Sigmoid s = FitSigmoid(f, y);
  EXPECT_NEAR(s.a, -2.0, 0.1);
  EXPECT_NEAR(s.b, 0.5, 0.1);
  EXPECT_NEAR(s(0.25), 0.5, 0.03);
}

TEST(ClassifierTest, BrierAndCalibrationErrorOnHandExamples) {
  // Right and sure, wrong and sure.
  EXPECT_DOUBLE_EQ(BrierScore({{1, 0}}, {0}), 0.0);
  EXPECT_DOUBLE_EQ(BrierScore({{1, 0}}, {1}), 2.0);
  EXPECT_DOUBLE_EQ(BrierScore({{0.5, 0.5}}, {0}), 0.5);
  // Confidence 0.8 and 3 of 4 right: |0.75 - 0.8| = 0.05.
  const std::vector<std::vector<double>> p = {{0.8, 0.2}, {0.8, 0.2}, {0.8, 0.2}, {0.8, 0.2}};
  EXPECT_NEAR(ExpectedCalibrationError(p, {0, 0, 0, 1}), 0.05, 1e-12);
}

}  // namespace
}  // namespace hyselam::localization
