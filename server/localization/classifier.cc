#include "server/localization/classifier.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <unordered_map>

#include <opencv2/ml.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace hyselam::localization {
namespace {

constexpr char kModelFormat[] = "hyselam-place-classifier";
constexpr int kModelVersion = 1;

// The rows of `features` listed in `rows`, as one matrix.
cv::Mat Rows(const cv::Mat& features, const std::vector<int>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), features.cols, CV_32F);
  for (size_t i = 0; i < rows.size(); ++i) {
    features.row(rows[i]).copyTo(out.row(static_cast<int>(i)));
  }
  return out;
}

// One binary SVM of `positive` against the other classes, on all rows of
// `features` (classes[i] is row i's class). The two sides are weighted so
// each weighs as much in total: one class against many would otherwise be
// drowned.
absl::StatusOr<cv::Ptr<cv::ml::SVM>> TrainBinary(const cv::Mat& features,
                                                 const std::vector<int>& classes,
                                                 int positive, Kernel kernel,
                                                 double c, double gamma) {
  cv::Mat labels(features.rows, 1, CV_32S);
  int positives = 0;
  for (int i = 0; i < features.rows; ++i) {
    const bool is_positive = classes[i] == positive;
    labels.at<int>(i) = is_positive ? 1 : -1;
    positives += is_positive;
  }
  const int negatives = features.rows - positives;
  if (positives == 0 || negatives == 0) {
    return absl::InternalError("a one-vs-rest problem without both sides");
  }
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(kernel == Kernel::kLinear ? cv::ml::SVM::LINEAR
                                           : cv::ml::SVM::RBF);
  svm->setC(c);
  if (kernel == Kernel::kRbf) svm->setGamma(gamma);
  svm->setTermCriteria(cv::TermCriteria(
      cv::TermCriteria::MAX_ITER | cv::TermCriteria::EPS, 100000, 1e-3));
  // In the order of the sorted labels: -1, then +1.
  cv::Mat weights = (cv::Mat_<double>(2, 1) << features.rows / (2.0 * negatives),
                     features.rows / (2.0 * positives));
  svm->setClassWeights(weights);
  try {
    if (!svm->train(features, cv::ml::ROW_SAMPLE, labels)) {
      return absl::InternalError("the SVM did not train");
    }
  } catch (const cv::Exception& e) {
    return absl::InternalError(absl::StrCat("the SVM did not train: ", e.what()));
  }
  return svm;
}

// Decision values of a binary SVM for every row, positive for the +1
// class. OpenCV's raw output is positive for the first of the sorted labels
// (-1), hence the sign.
std::vector<double> BinaryDecisions(const cv::ml::SVM& svm, const cv::Mat& rows) {
  cv::Mat raw;
  svm.predict(rows, raw, cv::ml::StatModel::RAW_OUTPUT);
  std::vector<double> decisions(rows.rows);
  for (int i = 0; i < rows.rows; ++i) decisions[i] = -raw.at<float>(i);
  return decisions;
}

struct OneVsRestSet {
  std::vector<cv::Ptr<cv::ml::SVM>> svms;
};

absl::StatusOr<OneVsRestSet> TrainOneVsRest(const cv::Mat& features,
                                            const std::vector<int>& classes,
                                            int class_count, Kernel kernel,
                                            double c, double gamma) {
  OneVsRestSet set;
  for (int k = 0; k < class_count; ++k) {
    auto svm = TrainBinary(features, classes, k, kernel, c, gamma);
    if (!svm.ok()) return svm.status();
    set.svms.push_back(*std::move(svm));
  }
  return set;
}

// decisions[i][k] for every row and class.
std::vector<std::vector<double>> Decide(const OneVsRestSet& set, const cv::Mat& rows) {
  std::vector<std::vector<double>> out(rows.rows,
                                       std::vector<double>(set.svms.size()));
  for (size_t k = 0; k < set.svms.size(); ++k) {
    const std::vector<double> column = BinaryDecisions(*set.svms[k], rows);
    for (int i = 0; i < rows.rows; ++i) out[i][k] = column[i];
  }
  return out;
}

int ArgMax(const std::vector<double>& values) {
  return static_cast<int>(std::max_element(values.begin(), values.end()) -
                          values.begin());
}

std::vector<double> Calibrated(const std::vector<double>& decisions,
                               const std::vector<Sigmoid>& sigmoids) {
  std::vector<double> p(decisions.size());
  double total = 0;
  for (size_t k = 0; k < decisions.size(); ++k) {
    p[k] = sigmoids[k](decisions[k]);
    total += p[k];
  }
  for (double& v : p) v = total > 0 ? v / total : 1.0 / decisions.size();
  return p;
}

double MeanSquaredDistance(const cv::Mat& features) {
  const int n = features.rows;
  if (n < 2) return 1;
  double total = 0;
  int pairs = 0;
  uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int k = 0; k < 4000; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const int i = static_cast<int>((state >> 33) % n);
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const int j = static_cast<int>((state >> 33) % n);
    if (i == j) continue;
    total += cv::norm(features.row(i), features.row(j), cv::NORM_L2SQR);
    ++pairs;
  }
  return pairs > 0 && total > 0 ? total / pairs : 1;
}

}  // namespace

const char* KernelName(Kernel kernel) {
  return kernel == Kernel::kLinear ? "linear" : "rbf";
}

double Sigmoid::operator()(double f) const {
  const double z = a * f + b;
  // Stable on both sides.
  return z >= 0 ? std::exp(-z) / (1 + std::exp(-z)) : 1 / (1 + std::exp(z));
}

Sigmoid FitSigmoid(const std::vector<double>& decisions,
                   const std::vector<bool>& positive) {
  // Lin, Lin and Weng (2007), "A note on Platt's probabilistic outputs for
  // support vector machines": Newton's method with a backtracking line
  // search, on targets smoothed away from 0 and 1.
  const size_t n = decisions.size();
  double prior1 = 0, prior0 = 0;
  for (bool p : positive) (p ? prior1 : prior0) += 1;
  const double hi = (prior1 + 1) / (prior1 + 2), lo = 1 / (prior0 + 2);
  std::vector<double> target(n);
  for (size_t i = 0; i < n; ++i) target[i] = positive[i] ? hi : lo;
  Sigmoid s{0, std::log((prior0 + 1) / (prior1 + 1))};
  auto objective = [&](double a, double b) {
    double f = 0;
    for (size_t i = 0; i < n; ++i) {
      const double z = decisions[i] * a + b;
      f += z >= 0 ? target[i] * z + std::log1p(std::exp(-z))
                  : (target[i] - 1) * z + std::log1p(std::exp(z));
    }
    return f;
  };
  double value = objective(s.a, s.b);
  constexpr double kSigma = 1e-12, kMinStep = 1e-10;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double h11 = kSigma, h22 = kSigma, h21 = 0, g1 = 0, g2 = 0;
    for (size_t i = 0; i < n; ++i) {
      const double z = decisions[i] * s.a + s.b;
      double p, q;
      if (z >= 0) {
        p = std::exp(-z) / (1 + std::exp(-z));
        q = 1 / (1 + std::exp(-z));
      } else {
        p = 1 / (1 + std::exp(z));
        q = std::exp(z) / (1 + std::exp(z));
      }
      const double d2 = p * q;
      h11 += decisions[i] * decisions[i] * d2;
      h22 += d2;
      h21 += decisions[i] * d2;
      const double d1 = target[i] - p;
      g1 += decisions[i] * d1;
      g2 += d1;
    }
    if (std::abs(g1) < 1e-5 && std::abs(g2) < 1e-5) break;
    const double det = h11 * h22 - h21 * h21;
    const double da = -(h22 * g1 - h21 * g2) / det;
    const double db = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * da + g2 * db;
    double step = 1;
    while (step >= kMinStep) {
      const double a = s.a + step * da, b = s.b + step * db;
      const double candidate = objective(a, b);
      if (candidate < value + 1e-4 * step * gd) {
        s = {a, b};
        value = candidate;
        break;
      }
      step /= 2;
    }
    if (step < kMinStep) break;
  }
  return s;
}

double BrierScore(const std::vector<std::vector<double>>& probabilities,
                  const std::vector<int>& truth) {
  if (probabilities.empty()) return 0;
  double total = 0;
  for (size_t i = 0; i < probabilities.size(); ++i) {
    for (size_t k = 0; k < probabilities[i].size(); ++k) {
      const double y = static_cast<int>(k) == truth[i] ? 1 : 0;
      total += (probabilities[i][k] - y) * (probabilities[i][k] - y);
    }
  }
  return total / probabilities.size();
}

double ExpectedCalibrationError(
    const std::vector<std::vector<double>>& probabilities,
    const std::vector<int>& truth, int bins) {
  if (probabilities.empty() || bins < 1) return 0;
  std::vector<double> confidence(bins, 0), correct(bins, 0), count(bins, 0);
  for (size_t i = 0; i < probabilities.size(); ++i) {
    const int top = ArgMax(probabilities[i]);
    const double p = probabilities[i][top];
    const int bin = std::min(bins - 1, static_cast<int>(p * bins));
    confidence[bin] += p;
    correct[bin] += top == truth[i] ? 1 : 0;
    count[bin] += 1;
  }
  double ece = 0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    ece += std::abs(correct[b] - confidence[b]) / probabilities.size();
  }
  return ece;
}

// Turns trained cv::ml::SVMs into the stored form.
class ClassifierBuilder {
 public:
  static absl::Status Extract(const OneVsRestSet& set, const cv::Mat& features,
                              PlaceClassifier* out) {
    out->models_.assign(set.svms.size(), {});
    if (out->kernel_ == Kernel::kRbf) {
      // Support vectors are copies of training rows: find them by content so
      // that a row shared by several classes is stored once.
      std::unordered_multimap<size_t, int> by_hash;
      const size_t row_bytes = features.cols * sizeof(float);
      auto hash_row = [&](const float* data) {
        return std::hash<std::string_view>()(
            std::string_view(reinterpret_cast<const char*>(data), row_bytes));
      };
      for (int i = 0; i < features.rows; ++i) {
        by_hash.emplace(hash_row(features.ptr<float>(i)), i);
      }
      std::map<int, int> stored_row;  // training row -> support vector row
      std::vector<int> training_rows;
      for (size_t k = 0; k < set.svms.size(); ++k) {
        const cv::Mat vectors = set.svms[k]->getSupportVectors();
        cv::Mat alpha, indices;
        const double rho = set.svms[k]->getDecisionFunction(0, alpha, indices);
        PlaceClassifier::OneVsRest& model = out->models_[k];
        // Oriented so that the class is positive (see BinaryDecisions).
        model.rho = -rho;
        for (int j = 0; j < indices.rows * indices.cols; ++j) {
          const float* sv = vectors.ptr<float>(indices.at<int>(j));
          int found = -1;
          auto range = by_hash.equal_range(hash_row(sv));
          for (auto it = range.first; it != range.second; ++it) {
            if (std::memcmp(features.ptr<float>(it->second), sv, row_bytes) == 0) {
              found = it->second;
              break;
            }
          }
          if (found < 0) {
            return absl::InternalError("a support vector is not a training sample");
          }
          auto [it, inserted] =
              stored_row.emplace(found, static_cast<int>(training_rows.size()));
          if (inserted) training_rows.push_back(found);
          model.rows.push_back(it->second);
          model.coefficients.push_back(-alpha.at<double>(j));
        }
      }
      out->support_vectors_ = Rows(features, training_rows);
    } else {
      for (size_t k = 0; k < set.svms.size(); ++k) {
        // A linear SVM keeps one compressed vector: w = sum alpha_j sv_j.
        const cv::Mat vectors = set.svms[k]->getSupportVectors();
        cv::Mat alpha, indices;
        const double rho = set.svms[k]->getDecisionFunction(0, alpha, indices);
        std::vector<double> w(features.cols, 0.0);
        for (int j = 0; j < indices.rows * indices.cols; ++j) {
          const float* sv = vectors.ptr<float>(indices.at<int>(j));
          for (int d = 0; d < features.cols; ++d) w[d] += alpha.at<double>(j) * sv[d];
        }
        PlaceClassifier::OneVsRest& model = out->models_[k];
        model.rho = -rho;
        model.weights.resize(features.cols);
        for (int d = 0; d < features.cols; ++d) {
          model.weights[d] = static_cast<float>(-w[d]);
        }
      }
    }
    // The stored form must decide as OpenCV does.
    for (int i = 0; i < std::min(features.rows, 5); ++i) {
      auto mine = out->Decisions(absl::MakeConstSpan(features.ptr<float>(i),
                                                     features.cols));
      if (!mine.ok()) return mine.status();
      for (size_t k = 0; k < set.svms.size(); ++k) {
        const double theirs = BinaryDecisions(*set.svms[k], features.row(i))[0];
        if (std::abs((*mine)[k] - theirs) > 1e-3 * (1 + std::abs(theirs))) {
          return absl::InternalError(absl::StrCat(
              "the stored SVM decides ", (*mine)[k], " where OpenCV decides ", theirs));
        }
      }
    }
    return absl::OkStatus();
  }
};

absl::StatusOr<PlaceClassifier> PlaceClassifier::Train(
    const std::vector<Sample>& samples, const DescriptorOptions& descriptor,
    const TrainOptions& options, const ProgressFn& progress, TrainReport* report) {
  auto say = [&](const std::string& stage, double fraction) {
    if (progress) progress(stage, fraction);
  };
  if (options.min_samples_per_class < 3) {
    return absl::InvalidArgumentError("min_samples_per_class must be at least 3");
  }
  if (!(options.holdout_fraction > 0 && options.holdout_fraction < 0.9)) {
    return absl::InvalidArgumentError("holdout_fraction must be in (0, 0.9)");
  }
  if (options.folds < 2 || options.folds > 10) {
    return absl::InvalidArgumentError("folds must be 2 to 10");
  }
  if (!(options.c >= 0) || !(options.gamma >= 0)) {
    return absl::InvalidArgumentError("c and gamma must be >= 0");
  }
  auto too_few = [&](size_t trainable) {
    return absl::FailedPreconditionError(absl::StrCat(
        "training needs at least two places with ", options.min_samples_per_class,
        " signatures each; ", trainable, " have enough"));
  };
  if (samples.empty()) return too_few(0);
  const size_t dimensions = samples.front().features.size();
  if (dimensions == 0) return absl::InvalidArgumentError("empty feature vectors");
  for (const Sample& sample : samples) {
    if (sample.features.size() != dimensions) {
      return absl::InvalidArgumentError(absl::StrCat(
          "feature vectors of ", dimensions, " and ", sample.features.size(),
          " values cannot be mixed"));
    }
    for (float v : sample.features) {
      if (!std::isfinite(v)) return absl::InvalidArgumentError("a feature is not finite");
    }
  }

  // Classes with enough samples, each sample's order by key.
  std::map<std::string, std::vector<int>> by_label;
  for (size_t i = 0; i < samples.size(); ++i) {
    by_label[samples[i].label].push_back(static_cast<int>(i));
  }
  TrainReport local_report;
  TrainReport& r = report != nullptr ? *report : local_report;
  r = TrainReport();
  std::vector<std::string> labels;
  std::vector<std::vector<int>> members;
  for (auto& [label, indices] : by_label) {
    if (static_cast<int>(indices.size()) < options.min_samples_per_class) {
      r.skipped.emplace_back(label, static_cast<int>(indices.size()));
      continue;
    }
    std::sort(indices.begin(), indices.end(), [&](int a, int b) {
      return samples[a].key != samples[b].key ? samples[a].key < samples[b].key
                                              : a < b;
    });
    labels.push_back(label);
    members.push_back(indices);
  }
  if (labels.size() < 2) return too_few(labels.size());
  const int class_count = static_cast<int>(labels.size());

  // All usable samples as one matrix; the hold-out and fold of each row.
  std::vector<int> rows_class, rows_fold;
  std::vector<bool> rows_holdout;
  std::vector<int> source;
  int smallest_train = std::numeric_limits<int>::max();
  for (int k = 0; k < class_count; ++k) {
    const int n = static_cast<int>(members[k].size());
    const int holdout = std::max(
        1, static_cast<int>(std::lround(options.holdout_fraction * n)));
    smallest_train = std::min(smallest_train, n - holdout);
    for (int j = 0; j < n; ++j) {
      source.push_back(members[k][j]);
      rows_class.push_back(k);
      rows_holdout.push_back(j < holdout);
      rows_fold.push_back(j < holdout ? -1 : (j - holdout) % options.folds);
    }
    r.classes.push_back({labels[k], n, holdout, 0});
  }
  const int folds = std::max(2, std::min(options.folds, smallest_train));
  for (size_t i = 0; i < rows_fold.size(); ++i) {
    if (rows_fold[i] >= 0) rows_fold[i] %= folds;
  }
  cv::Mat all(static_cast<int>(source.size()), static_cast<int>(dimensions), CV_32F);
  for (size_t i = 0; i < source.size(); ++i) {
    std::memcpy(all.ptr<float>(static_cast<int>(i)), samples[source[i]].features.data(),
                dimensions * sizeof(float));
  }
  std::vector<int> train_rows, holdout_rows;
  for (size_t i = 0; i < source.size(); ++i) {
    (rows_holdout[i] ? holdout_rows : train_rows).push_back(static_cast<int>(i));
  }
  r.samples = static_cast<int>(source.size());
  r.holdout_samples = static_cast<int>(holdout_rows.size());
  auto classes_of = [&](const std::vector<int>& rows) {
    std::vector<int> out;
    for (int row : rows) out.push_back(rows_class[row]);
    return out;
  };
  const cv::Mat train = Rows(all, train_rows);
  const std::vector<int> train_classes = classes_of(train_rows);

  const double gamma = options.kernel == Kernel::kRbf
                           ? (options.gamma > 0 ? options.gamma
                                                : 1.0 / MeanSquaredDistance(train))
                           : 0.0;
  std::vector<double> c_values;
  if (options.c > 0) c_values = {options.c};
  else if (options.kernel == Kernel::kLinear) c_values = {0.1, 1, 10, 100};
  else c_values = {1, 10, 100};

  // Cross-validation: out-of-fold decision values for each C.
  const double fits = static_cast<double>(c_values.size() * folds + 2);
  double done = 0;
  double best_accuracy = -1;
  double best_c = c_values.front();
  std::vector<std::vector<double>> best_decisions;
  for (double c : c_values) {
    std::vector<std::vector<double>> decisions(train_rows.size());
    for (int fold = 0; fold < folds; ++fold) {
      say(absl::StrCat("cross-validating C=", c), 0.05 + 0.8 * done / fits);
      std::vector<int> fit_rows, check_rows, check_positions;
      for (size_t i = 0; i < train_rows.size(); ++i) {
        if (rows_fold[train_rows[i]] == fold) {
          check_rows.push_back(train_rows[i]);
          check_positions.push_back(static_cast<int>(i));
        } else {
          fit_rows.push_back(train_rows[i]);
        }
      }
      auto set = TrainOneVsRest(Rows(all, fit_rows), classes_of(fit_rows),
                                class_count, options.kernel, c, gamma);
      if (!set.ok()) return set.status();
      const auto fold_decisions = Decide(*set, Rows(all, check_rows));
      for (size_t i = 0; i < check_positions.size(); ++i) {
        decisions[check_positions[i]] = fold_decisions[i];
      }
      done += 1;
    }
    int correct = 0;
    for (size_t i = 0; i < train_rows.size(); ++i) {
      correct += ArgMax(decisions[i]) == train_classes[i];
    }
    const double accuracy = static_cast<double>(correct) / train_rows.size();
    if (accuracy > best_accuracy) {
      best_accuracy = accuracy;
      best_c = c;
      best_decisions = std::move(decisions);
    }
  }
  r.cross_validation_accuracy = best_accuracy;
  r.c = best_c;
  r.gamma = gamma;

  // Platt: one sigmoid per class on its out-of-fold decision values.
  std::vector<Sigmoid> sigmoids(class_count);
  for (int k = 0; k < class_count; ++k) {
    std::vector<double> f(train_rows.size());
    std::vector<bool> positive(train_rows.size());
    for (size_t i = 0; i < train_rows.size(); ++i) {
      f[i] = best_decisions[i][k];
      positive[i] = train_classes[i] == k;
    }
    sigmoids[k] = FitSigmoid(f, positive);
  }

  // Hold-out check of a model that never saw those samples.
  say("checking on held-out signatures", 0.05 + 0.8 * done / fits);
  auto checked = TrainOneVsRest(train, train_classes, class_count, options.kernel,
                                best_c, gamma);
  if (!checked.ok()) return checked.status();
  done += 1;
  const std::vector<int> holdout_classes = classes_of(holdout_rows);
  const auto holdout_decisions = Decide(*checked, Rows(all, holdout_rows));
  std::vector<std::vector<double>> holdout_probabilities;
  std::vector<int> per_class_correct(class_count, 0);
  int correct = 0;
  for (size_t i = 0; i < holdout_rows.size(); ++i) {
    holdout_probabilities.push_back(Calibrated(holdout_decisions[i], sigmoids));
    const bool right = ArgMax(holdout_probabilities.back()) == holdout_classes[i];
    correct += right;
    per_class_correct[holdout_classes[i]] += right;
  }
  r.holdout_accuracy = static_cast<double>(correct) / holdout_rows.size();
  r.brier_score = BrierScore(holdout_probabilities, holdout_classes);
  r.expected_calibration_error =
      ExpectedCalibrationError(holdout_probabilities, holdout_classes);
  for (int k = 0; k < class_count; ++k) {
    r.classes[k].holdout_accuracy =
        static_cast<double>(per_class_correct[k]) / r.classes[k].holdout;
  }

  // The stored model learns from everything.
  say("training on all signatures", 0.05 + 0.8 * done / fits);
  auto final_set = TrainOneVsRest(all, rows_class, class_count, options.kernel,
                                  best_c, gamma);
  if (!final_set.ok()) return final_set.status();
  PlaceClassifier classifier;
  classifier.labels_ = labels;
  classifier.descriptor_ = descriptor;
  classifier.kernel_ = options.kernel;
  classifier.c_ = best_c;
  classifier.gamma_ = gamma;
  classifier.dimensions_ = static_cast<int>(dimensions);
  if (absl::Status s = ClassifierBuilder::Extract(*final_set, all, &classifier); !s.ok()) {
    return s;
  }
  for (int k = 0; k < class_count; ++k) classifier.models_[k].sigmoid = sigmoids[k];
  say("trained", 1.0);
  return classifier;
}

absl::StatusOr<std::vector<double>> PlaceClassifier::Decisions(
    absl::Span<const float> features) const {
  if (static_cast<int>(features.size()) != dimensions_) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the classifier takes ", dimensions_, " features, not ", features.size()));
  }
  std::vector<double> decisions(models_.size());
  if (kernel_ == Kernel::kLinear) {
    for (size_t k = 0; k < models_.size(); ++k) {
      double sum = 0;
      const std::vector<float>& w = models_[k].weights;
      for (int d = 0; d < dimensions_; ++d) sum += w[d] * features[d];
      decisions[k] = sum - models_[k].rho;
    }
    return decisions;
  }
  // One kernel value per stored support vector, shared by the classes.
  std::vector<double> kernel(support_vectors_.rows);
  for (int j = 0; j < support_vectors_.rows; ++j) {
    const float* sv = support_vectors_.ptr<float>(j);
    float distance = 0;
    for (int d = 0; d < dimensions_; ++d) {
      const float delta = sv[d] - features[d];
      distance += delta * delta;
    }
    kernel[j] = std::exp(-gamma_ * distance);
  }
  for (size_t k = 0; k < models_.size(); ++k) {
    double sum = 0;
    for (size_t j = 0; j < models_[k].rows.size(); ++j) {
      sum += models_[k].coefficients[j] * kernel[models_[k].rows[j]];
    }
    decisions[k] = sum - models_[k].rho;
  }
  return decisions;
}

absl::StatusOr<std::vector<double>> PlaceClassifier::Probabilities(
    absl::Span<const float> features) const {
  absl::StatusOr<std::vector<double>> decisions = Decisions(features);
  if (!decisions.ok()) return decisions.status();
  std::vector<Sigmoid> sigmoids;
  for (const OneVsRest& model : models_) sigmoids.push_back(model.sigmoid);
  return Calibrated(*decisions, sigmoids);
}

std::string PlaceClassifier::Serialize() const {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY |
                                 cv::FileStorage::BASE64);
  fs << "format" << kModelFormat;
  fs << "version" << kModelVersion;
  const DescriptorOptions& d = descriptor_;
  fs << "descriptor" << "{";
  fs << "kind" << static_cast<int>(d.kind) << "hues" << d.hues;
  fs << "black_value" << d.black_value << "grey_saturation" << d.grey_saturation;
  fs << "white_value" << d.white_value << "regions" << d.regions << "bands" << d.bands;
  fs << "soft_hues" << static_cast<int>(d.soft_hues);
  fs << "normalisation" << static_cast<int>(d.normalisation);
  fs << "colour_constancy" << static_cast<int>(d.colour_constancy);
  fs << "lbp_threshold" << d.lbp_threshold << "smoothing" << d.smoothing;
  fs << "heading_weight" << d.heading_weight;
  fs << "}";
  fs << "kernel" << KernelName(kernel_) << "c" << c_ << "gamma" << gamma_;
  fs << "dimensions" << dimensions_;
  if (!support_vectors_.empty()) fs << "support_vectors" << support_vectors_;
  fs << "classes" << "[";
  for (size_t k = 0; k < models_.size(); ++k) {
    const OneVsRest& m = models_[k];
    fs << "{";
    fs << "label" << labels_[k] << "rho" << m.rho;
    fs << "platt_a" << m.sigmoid.a << "platt_b" << m.sigmoid.b;
    if (!m.rows.empty()) {
      fs << "rows" << cv::Mat(m.rows, true);
      fs << "coefficients" << cv::Mat(m.coefficients, true);
    }
    if (!m.weights.empty()) fs << "weights" << cv::Mat(m.weights, true);
    fs << "}";
  }
  fs << "]";
  return fs.releaseAndGetString();
}

absl::StatusOr<PlaceClassifier> PlaceClassifier::Deserialize(absl::string_view model) {
  auto bad = [](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat("unreadable classifier model: ", why));
  };
  PlaceClassifier c;
  try {
    cv::FileStorage fs(std::string(model), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) return bad("not a FileStorage document");
    if (static_cast<std::string>(fs["format"]) != kModelFormat) return bad("wrong format");
    const int version = static_cast<int>(fs["version"]);
    if (version != kModelVersion) {
      return bad(absl::StrCat("version ", version, "; this build reads version ",
                              kModelVersion));
    }
    const cv::FileNode d = fs["descriptor"];
    DescriptorOptions& o = c.descriptor_;
    const int kind = static_cast<int>(d["kind"]);
    if (kind < 0 || kind > 2) return bad("unknown descriptor kind");
    o.kind = static_cast<DescriptorKind>(kind);
    o.hues = static_cast<int>(d["hues"]);
    o.black_value = static_cast<double>(d["black_value"]);
    o.grey_saturation = static_cast<double>(d["grey_saturation"]);
    o.white_value = static_cast<double>(d["white_value"]);
    o.regions = static_cast<int>(d["regions"]);
    o.bands = d["bands"].empty() ? 1 : static_cast<int>(d["bands"]);
    o.soft_hues = !d["soft_hues"].empty() && static_cast<int>(d["soft_hues"]) != 0;
    o.normalisation = static_cast<int>(d["normalisation"]) == 0 ? Normalisation::kL1
                                                                : Normalisation::kSqrt;
    const int constancy = static_cast<int>(d["colour_constancy"]);
    if (constancy < 0 || constancy > 2) return bad("unknown colour constancy");
    o.colour_constancy = static_cast<ColourConstancy>(constancy);
    o.lbp_threshold = static_cast<int>(d["lbp_threshold"]);
    o.smoothing = static_cast<int>(d["smoothing"]);
    o.heading_weight = static_cast<double>(d["heading_weight"]);
    if (!ValidateDescriptorOptions(o).ok()) return bad("bad descriptor options");
    const std::string kernel = static_cast<std::string>(fs["kernel"]);
    if (kernel != "linear" && kernel != "rbf") return bad("unknown kernel");
    c.kernel_ = kernel == "linear" ? Kernel::kLinear : Kernel::kRbf;
    c.c_ = static_cast<double>(fs["c"]);
    c.gamma_ = static_cast<double>(fs["gamma"]);
    c.dimensions_ = static_cast<int>(fs["dimensions"]);
    if (c.dimensions_ != DescriptorSize(o)) return bad("dimensions do not match the descriptor");
    if (!fs["support_vectors"].empty()) fs["support_vectors"] >> c.support_vectors_;
    if (c.kernel_ == Kernel::kRbf &&
        (c.support_vectors_.type() != CV_32F || c.support_vectors_.cols != c.dimensions_)) {
      return bad("support vectors missing or of the wrong size");
    }
    const cv::FileNode classes = fs["classes"];
    if (!classes.isSeq() || classes.size() < 2) return bad("fewer than two classes");
    for (cv::FileNodeIterator it = classes.begin(); it != classes.end(); ++it) {
      const cv::FileNode node = *it;
      OneVsRest m;
      c.labels_.push_back(static_cast<std::string>(node["label"]));
      m.rho = static_cast<double>(node["rho"]);
      m.sigmoid = {static_cast<double>(node["platt_a"]), static_cast<double>(node["platt_b"])};
      if (c.kernel_ == Kernel::kRbf) {
        cv::Mat rows, coefficients;
        node["rows"] >> rows;
        node["coefficients"] >> coefficients;
        if (rows.total() != coefficients.total() || rows.type() != CV_32S ||
            coefficients.type() != CV_64F) {
          return bad("class without matching support vectors and coefficients");
        }
        m.rows.assign(rows.begin<int>(), rows.end<int>());
        m.coefficients.assign(coefficients.begin<double>(), coefficients.end<double>());
        for (int row : m.rows) {
          if (row < 0 || row >= c.support_vectors_.rows) return bad("support vector index");
        }
      } else {
        cv::Mat weights;
        node["weights"] >> weights;
        if (weights.type() != CV_32F || static_cast<int>(weights.total()) != c.dimensions_) {
          return bad("linear weights of the wrong size");
        }
        m.weights.assign(weights.begin<float>(), weights.end<float>());
      }
      c.models_.push_back(std::move(m));
    }
  } catch (const cv::Exception& e) {
    return bad(e.what());
  }
  return c;
}

}  // namespace hyselam::localization
