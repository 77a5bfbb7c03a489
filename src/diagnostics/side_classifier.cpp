#include "diagnostics/side_classifier.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "core/errors.h"
#include "core/library_log.h"
#include "core/parallel.h"
#include "diagnostics/ridge.h"

namespace pr {

namespace {

std::string format_g(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

double softplus(double t) { return std::max(t, 0.0) + std::log1p(std::exp(-std::abs(t))); }
double sigmoid(double t) {
  if (t >= 0.0) return 1.0 / (1.0 + std::exp(-t));
  const double e = std::exp(t);
  return e / (1.0 + e);
}

void count_classes(const std::vector<int>& labels01, const char* where, long& n0, long& n1) {
  n0 = n1 = 0;
  for (std::size_t i = 0; i < labels01.size(); ++i) {
    if (labels01[i] == 0)
      ++n0;
    else if (labels01[i] == 1)
      ++n1;
    else
      throw InvalidInputError(std::string(where) + ": label[" + std::to_string(i) +
                              "] = " + std::to_string(labels01[i]) + ", expected 0 or 1");
  }
  if (n0 == 0 || n1 == 0)
    throw InvalidInputError(std::string(where) + ": both classes must be present (" + std::to_string(n0) +
                            " of class 0, " + std::to_string(n1) + " of class 1)");
}

// Parameters [w (d), b]; weights ω_i already divided by Σω.
class LogisticObjective final : public ceres::FirstOrderFunction {
 public:
  LogisticObjective(const Mat& X, Vec signs, Vec weights, double lambda)
      : X_(X), signs_(std::move(signs)), weights_(std::move(weights)), lambda_(lambda) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::Index d = X_.cols();
    const Eigen::Map<const Vec> w(parameters, d);
    const double b = parameters[d];
    const Vec z = (X_ * w).array() + b;
    double loss = 0.0;
    Vec residual(z.size());  // ∂loss_i/∂z_i, already weighted
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double margin = signs_(i) * z(i);
      loss += weights_(i) * softplus(-margin);
      residual(i) = -weights_(i) * signs_(i) * sigmoid(-margin);
    }
    *cost = loss + lambda_ * w.squaredNorm();
    if (gradient != nullptr) {
      Eigen::Map<Vec> g(gradient, d + 1);
      g.head(d) = X_.transpose() * residual + 2.0 * lambda_ * w;
      g(d) = residual.sum();
    }
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return static_cast<int>(X_.cols() + 1); }

  double gradient_norm(const Vec& parameters) const {
    double cost = 0.0;
    Vec g(parameters.size());
    Evaluate(parameters.data(), &cost, g.data());
    return g.norm();
  }

 private:
  const Mat& X_;
  Vec signs_, weights_;
  double lambda_;
};

}  // namespace

LogisticModel fit_logistic(const Mat& X, const std::vector<int>& labels01, const LogisticOptions& options) {
  if (static_cast<Eigen::Index>(labels01.size()) != X.rows())
    throw InvalidInputError("fit_logistic: " + std::to_string(labels01.size()) + " labels for " +
                            std::to_string(X.rows()) + " rows");
  if (!(options.lambda > 0.0)) throw InvalidInputError("fit_logistic: lambda must be > 0");
  if (!X.allFinite()) throw InvalidInputError("fit_logistic: X contains NaN/Inf");
  long n0 = 0, n1 = 0;
  count_classes(labels01, "fit_logistic", n0, n1);
  const Eigen::Index n = X.rows(), d = X.cols();
  Vec signs(n), weights(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool positive = labels01[static_cast<std::size_t>(i)] == 1;
    signs(i) = positive ? 1.0 : -1.0;
    weights(i) = options.balance_classes ? 0.5 / static_cast<double>(positive ? n1 : n0)
                                         : 1.0 / static_cast<double>(n);
  }
  auto* objective = new LogisticObjective(X, std::move(signs), std::move(weights), options.lambda);
  const ceres::GradientProblem problem(objective);  // takes ownership

  init_library_logging();  // Ceres logs through glog: counted, not printed
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = 1e-16;
  solver_options.parameter_tolerance = 1e-16;
  solver_options.gradient_tolerance =
      0.1 * options.gradient_tolerance / std::sqrt(static_cast<double>(d + 1));

  Vec parameters = Vec::Zero(d + 1);
  LogisticModel model;
  int remaining = options.max_iterations;
  for (int attempt = 0; attempt < 4 && remaining > 0; ++attempt) {  // restart after a stalled line search
    solver_options.max_num_iterations = remaining;
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(solver_options, problem, parameters.data(), &summary);
    const int used = static_cast<int>(summary.iterations.size()) - 1;
    model.iterations += std::max(used, 0);
    remaining -= std::max(used, 1);
    model.gradient_norm = objective->gradient_norm(parameters);
    if (model.gradient_norm <= options.gradient_tolerance) break;
  }
  if (!(model.gradient_norm <= options.gradient_tolerance))
    throw NumericalError("fit_logistic: L-BFGS stopped at gradient norm " + format_g(model.gradient_norm) +
                         " > tolerance " + format_g(options.gradient_tolerance) + " after " +
                         std::to_string(model.iterations) + " iterations");
  model.weights = parameters.head(d);
  model.bias = parameters(d);
  return model;
}

Vec decision_scores(const LogisticModel& model, const Mat& X) {
  if (X.cols() != model.weights.size())
    throw InvalidInputError("decision_scores: X has " + std::to_string(X.cols()) + " columns, the model " +
                            std::to_string(model.weights.size()));
  return (X * model.weights).array() + model.bias;
}

double roc_auc(const Vec& scores, const std::vector<int>& labels01) {
  if (static_cast<Eigen::Index>(labels01.size()) != scores.size())
    throw InvalidInputError("roc_auc: " + std::to_string(labels01.size()) + " labels for " +
                            std::to_string(scores.size()) + " scores");
  long n0 = 0, n1 = 0;
  count_classes(labels01, "roc_auc", n0, n1);
  std::vector<int> order(static_cast<std::size_t>(scores.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return scores(a) < scores(b); });
  double positive_rank_sum = 0.0;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (end < order.size() && scores(order[end]) == scores(order[begin])) ++end;
    const double average_rank = 0.5 * static_cast<double>(begin + 1 + end);  // ranks begin+1 … end
    for (std::size_t r = begin; r < end; ++r)
      if (labels01[static_cast<std::size_t>(order[r])] == 1) positive_rank_sum += average_rank;
    begin = end;
  }
  const double p = static_cast<double>(n1), q = static_cast<double>(n0);
  return (positive_rank_sum - p * (p + 1.0) / 2.0) / (p * q);
}

double balanced_accuracy(const std::vector<int>& predicted01, const std::vector<int>& labels01) {
  if (predicted01.size() != labels01.size())
    throw InvalidInputError("balanced_accuracy: " + std::to_string(predicted01.size()) + " predictions for " +
                            std::to_string(labels01.size()) + " labels");
  long n0 = 0, n1 = 0;
  count_classes(labels01, "balanced_accuracy", n0, n1);
  long true_positive = 0, true_negative = 0;
  for (std::size_t i = 0; i < labels01.size(); ++i) {
    if (labels01[i] == 1 && predicted01[i] == 1) ++true_positive;
    if (labels01[i] == 0 && predicted01[i] == 0) ++true_negative;
  }
  return 0.5 * (static_cast<double>(true_positive) / static_cast<double>(n1) +
                static_cast<double>(true_negative) / static_cast<double>(n0));
}

std::vector<int> side_labels_from_coordinate(const Vec& signed_coordinate, double margin) {
  if (!(margin >= 0.0)) throw InvalidInputError("side_labels_from_coordinate: margin must be ≥ 0");
  std::vector<int> labels(static_cast<std::size_t>(signed_coordinate.size()), 0);
  for (Eigen::Index i = 0; i < signed_coordinate.size(); ++i) {
    const double c = signed_coordinate(i);
    labels[static_cast<std::size_t>(i)] = c > margin ? 1 : (c < -margin ? -1 : 0);
  }
  return labels;
}

SideResult side_classifier(const std::vector<Mat>& descriptors_per_shape,
                           const std::vector<std::vector<int>>& side_labels, const SideOptions& options) {
  const std::size_t shapes = descriptors_per_shape.size();
  if (shapes < 2)
    throw InvalidInputError("side_classifier: need at least 2 shapes, got " + std::to_string(shapes));
  if (side_labels.size() != shapes)
    throw InvalidInputError("side_classifier: " + std::to_string(side_labels.size()) + " label sets for " +
                            std::to_string(shapes) + " shapes");
  const Eigen::Index d = descriptors_per_shape[0].cols();
  // Labelled rows and 0/1 labels of every shape; the training sample of every shape.
  std::vector<std::vector<int>> rows(shapes), labels01(shapes), train_rows(shapes);
  for (std::size_t s = 0; s < shapes; ++s) {
    const Mat& D = descriptors_per_shape[s];
    if (D.cols() != d)
      throw InvalidInputError("side_classifier: shape " + std::to_string(s) + " has " +
                              std::to_string(D.cols()) + " descriptor channels, shape 0 has " +
                              std::to_string(d));
    if (static_cast<Eigen::Index>(side_labels[s].size()) != D.rows())
      throw InvalidInputError("side_classifier: shape " + std::to_string(s) + " has " +
                              std::to_string(side_labels[s].size()) + " side labels for " +
                              std::to_string(D.rows()) + " vertices");
    if (!D.allFinite())
      throw InvalidInputError("side_classifier: shape " + std::to_string(s) + " descriptors contain NaN/Inf");
    for (std::size_t v = 0; v < side_labels[s].size(); ++v) {
      const int label = side_labels[s][v];
      if (label == 0) continue;
      if (label != 1 && label != -1)
        throw InvalidInputError("side_classifier: shape " + std::to_string(s) + " vertex " +
                                std::to_string(v) + " has side label " + std::to_string(label) +
                                ", expected -1, 0 or +1");
      rows[s].push_back(static_cast<int>(v));
      labels01[s].push_back(label > 0 ? 1 : 0);
    }
    const bool both = std::count(labels01[s].begin(), labels01[s].end(), 1) > 0 &&
                      std::count(labels01[s].begin(), labels01[s].end(), 0) > 0;
    if (!both)
      throw InvalidInputError("side_classifier: shape " + std::to_string(s) +
                              " needs vertices labelled on both sides");
    std::vector<int> sample(rows[s].size());
    std::iota(sample.begin(), sample.end(), 0);
    const int cap = options.max_train_rows_per_shape;
    if (cap > 0 && static_cast<std::size_t>(cap) < sample.size()) {
      Rng rng = Rng(options.seed).split(static_cast<std::uint64_t>(s));
      const std::vector<int> perm = random_permutation(static_cast<int>(sample.size()), rng);
      sample.assign(perm.begin(), perm.begin() + cap);
      std::sort(sample.begin(), sample.end());
    }
    train_rows[s] = std::move(sample);  // positions into rows[s] / labels01[s]
  }

  SideResult result;
  result.fold_of_shape.resize(shapes);
  const bool leave_one_out = options.folds <= 0 || static_cast<std::size_t>(options.folds) >= shapes;
  const std::size_t folds = leave_one_out ? shapes : static_cast<std::size_t>(options.folds);
  if (leave_one_out) {
    std::iota(result.fold_of_shape.begin(), result.fold_of_shape.end(), 0);
  } else {
    if (options.folds < 2)
      throw InvalidInputError("side_classifier: folds must be 0 (leave-one-shape-out) or ≥ 2");
    Rng rng(options.seed);
    const std::vector<int> perm = random_permutation(static_cast<int>(shapes), rng);
    for (std::size_t r = 0; r < shapes; ++r)
      result.fold_of_shape[static_cast<std::size_t>(perm[r])] = static_cast<int>(r % folds);
  }

  result.balanced_accuracy = Vec::Zero(static_cast<Eigen::Index>(shapes));
  result.auc = Vec::Zero(static_cast<Eigen::Index>(shapes));
  result.test_vertices.assign(shapes, 0);
  parallel_for(folds, [&](std::size_t fold) {
    std::size_t n_train = 0;
    for (std::size_t s = 0; s < shapes; ++s)
      if (static_cast<std::size_t>(result.fold_of_shape[s]) != fold) n_train += train_rows[s].size();
    Mat X(static_cast<Eigen::Index>(n_train), d);
    std::vector<int> y;
    y.reserve(n_train);
    Eigen::Index r = 0;
    for (std::size_t s = 0; s < shapes; ++s) {
      if (static_cast<std::size_t>(result.fold_of_shape[s]) == fold) continue;
      for (int position : train_rows[s]) {
        X.row(r++) = descriptors_per_shape[s].row(rows[s][static_cast<std::size_t>(position)]);
        y.push_back(labels01[s][static_cast<std::size_t>(position)]);
      }
    }
    const Standardizer z = fit_standardizer(X);
    const LogisticModel model = fit_logistic(standardize(z, X), y, options.logistic);
    for (std::size_t s = 0; s < shapes; ++s) {
      if (static_cast<std::size_t>(result.fold_of_shape[s]) != fold) continue;
      Mat T(static_cast<Eigen::Index>(rows[s].size()), d);
      for (std::size_t i = 0; i < rows[s].size(); ++i)
        T.row(static_cast<Eigen::Index>(i)) = descriptors_per_shape[s].row(rows[s][i]);
      const Vec scores = decision_scores(model, standardize(z, T));
      std::vector<int> predicted(rows[s].size());
      for (std::size_t i = 0; i < predicted.size(); ++i)
        predicted[i] = scores(static_cast<Eigen::Index>(i)) > 0.0 ? 1 : 0;
      result.balanced_accuracy(static_cast<Eigen::Index>(s)) = balanced_accuracy(predicted, labels01[s]);
      result.auc(static_cast<Eigen::Index>(s)) = roc_auc(scores, labels01[s]);
      result.test_vertices[s] = static_cast<int>(rows[s].size());
    }
  });

  auto mean_std = [](const Vec& v, double& mean, double& std_dev) {
    mean = v.mean();
    std_dev = std::sqrt((v.array() - mean).square().mean());
  };
  mean_std(result.balanced_accuracy, result.balanced_accuracy_mean, result.balanced_accuracy_std);
  mean_std(result.auc, result.auc_mean, result.auc_std);
  return result;
}

}  // namespace pr
