// The place classifier of a map: one-vs-rest SVMs (OpenCV's cv::ml::SVM,
// linear or RBF kernel) over visual signatures, with class probabilities
// calibrated by Platt scaling.
//
// Training, on the signatures of the places that have enough of them:
//   1. a stratified hold-out split (by each sample's key, so the same
//      signatures always land on the same side);
//   2. k-fold cross-validation on the rest gives out-of-fold decision values
//      for every class; C (when not given) is the value with the best
//      cross-validated accuracy, and each class's sigmoid
//      P(class | f) = 1 / (1 + exp(A f + B)) is fitted on its out-of-fold
//      values (Platt 1999, with the Newton method of Lin, Lin and Weng 2007);
//   3. SVMs trained on the rest are scored on the hold-out signatures:
//      accuracy, Brier score and expected calibration error of the
//      normalised sigmoid outputs;
//   4. the stored SVMs are trained on all the signatures.
//
// The stored model keeps the support vectors once for all classes (an RBF
// support vector is usually one for several classes), so classifying costs
// one kernel evaluation per distinct support vector.
//
// Thread-safety: a PlaceClassifier is immutable after Train or Deserialize;
// Probabilities may be called from any number of threads.
#ifndef HYSELAM_SERVER_LOCALIZATION_CLASSIFIER_H_
#define HYSELAM_SERVER_LOCALIZATION_CLASSIFIER_H_

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "server/localization/descriptor.h"

namespace hyselam::localization {

enum class Kernel { kLinear, kRbf };

const char* KernelName(Kernel kernel);

struct TrainOptions {
  Kernel kernel = Kernel::kRbf;
  // SVM cost; 0: chosen by cross-validation among a few values.
  double c = 0;
  // RBF width in exp(-gamma |x - y|^2); 0: one over the mean squared
  // distance between training samples.
  double gamma = 0;
  // Classes with fewer samples are left out (and reported); at least 3.
  int min_samples_per_class = 5;
  // Share of each class held out to check accuracy and calibration.
  double holdout_fraction = 0.2;
  // Cross-validation folds for C and the sigmoids (2 to 10).
  int folds = 3;
};

struct Sample {
  std::string label;
  std::vector<float> features;
  // Decides the hold-out split and the folds: stable per sample (a hash of
  // its id), so retraining on the same data gives the same split.
  uint64_t key = 0;
};

struct ClassReport {
  std::string label;
  int samples = 0;
  int holdout = 0;
  double holdout_accuracy = 0;
};

struct TrainReport {
  std::vector<ClassReport> classes;
  // Labels left out for having too few samples, with their counts.
  std::vector<std::pair<std::string, int>> skipped;
  int samples = 0;
  int holdout_samples = 0;
  double cross_validation_accuracy = 0;
  double holdout_accuracy = 0;
  // Multi-class Brier score: mean over samples of sum_k (p_k - y_k)^2.
  double brier_score = 0;
  // Over 10 equal-width bins of the top probability.
  double expected_calibration_error = 0;
  double c = 0;
  double gamma = 0;
};

// `stage` names the step; `fraction` in [0, 1] is the progress of the
// whole training.
using ProgressFn = std::function<void(const std::string& stage, double fraction)>;

// probabilities[i] is a distribution over classes and truth[i] the true
// class of sample i.
double BrierScore(const std::vector<std::vector<double>>& probabilities,
                  const std::vector<int>& truth);
double ExpectedCalibrationError(
    const std::vector<std::vector<double>>& probabilities,
    const std::vector<int>& truth, int bins = 10);

// A fitted sigmoid P(y = 1 | f) = 1 / (1 + exp(a f + b)).
struct Sigmoid {
  double a = 0;
  double b = 0;
  double operator()(double f) const;
};
// Platt's fit on decision values and labels (true = positive).
Sigmoid FitSigmoid(const std::vector<double>& decisions,
                   const std::vector<bool>& positive);

class PlaceClassifier {
 public:
  // INVALID_ARGUMENT for bad options or features that are empty, not
  // finite or of different lengths; FAILED_PRECONDITION when fewer than two
  // labels have min_samples_per_class samples. `progress` may be empty.
  static absl::StatusOr<PlaceClassifier> Train(
      const std::vector<Sample>& samples, const DescriptorOptions& descriptor,
      const TrainOptions& options, const ProgressFn& progress,
      TrainReport* report);

  // The model as cv::FileStorage text (YAML, arrays in base64), with a
  // versioned header.
  std::string Serialize() const;
  // INVALID_ARGUMENT for a model this build cannot read.
  static absl::StatusOr<PlaceClassifier> Deserialize(absl::string_view model);

  // A distribution over labels(). INVALID_ARGUMENT when the features have
  // the wrong length.
  absl::StatusOr<std::vector<double>> Probabilities(
      absl::Span<const float> features) const;
  // Decision values, positive for the class (before calibration).
  absl::StatusOr<std::vector<double>> Decisions(
      absl::Span<const float> features) const;

  const std::vector<std::string>& labels() const { return labels_; }
  const DescriptorOptions& descriptor() const { return descriptor_; }
  Kernel kernel() const { return kernel_; }
  double c() const { return c_; }
  double gamma() const { return gamma_; }
  int dimensions() const { return dimensions_; }
  int support_vectors() const { return support_vectors_.rows; }

 private:
  // One class against the rest: f(x) = sum_j coefficient_j K(sv_j, x) - rho
  // over its support vectors (rows of support_vectors_), or w.x - rho for a
  // linear kernel.
  struct OneVsRest {
    std::vector<int> rows;
    std::vector<double> coefficients;
    std::vector<float> weights;  // linear kernel only
    double rho = 0;
    Sigmoid sigmoid;
  };

  PlaceClassifier() = default;

  std::vector<std::string> labels_;
  std::vector<OneVsRest> models_;
  cv::Mat support_vectors_;  // CV_32F, RBF only
  DescriptorOptions descriptor_;
  Kernel kernel_ = Kernel::kRbf;
  double c_ = 1;
  double gamma_ = 1;
  int dimensions_ = 0;

  friend class ClassifierBuilder;
};

}  // namespace hyselam::localization

#endif  // HYSELAM_SERVER_LOCALIZATION_CLASSIFIER_H_
