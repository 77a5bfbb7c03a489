#include "diagnostics/csas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "retrieval/nearest.h"

namespace pr {

namespace {

Mat gather_rows(const Mat& M, const std::vector<int>& rows) {
  Mat out(static_cast<Eigen::Index>(rows.size()), M.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = M.row(rows[r]);
  return out;
}

}  // namespace

CsasResult csas(const Mat& source_desc, const Mat& target_desc, const std::vector<int>& correspondence,
                const CsasOptions& options) {
  if (static_cast<Eigen::Index>(correspondence.size()) != source_desc.rows())
    throw InvalidInputError("csas: correspondence has " + std::to_string(correspondence.size()) +
                            " entries for " + std::to_string(source_desc.rows()) + " source vertices");
  if (!(options.train_fraction > 0.0 && options.train_fraction < 1.0))
    throw InvalidInputError("csas: train_fraction must lie in (0, 1), got " +
                            std::to_string(options.train_fraction));
  if (!source_desc.allFinite() || !target_desc.allFinite())
    throw InvalidInputError("csas: descriptors contain NaN/Inf");
  std::vector<int> pair_source, pair_target;
  for (std::size_t i = 0; i < correspondence.size(); ++i) {
    const int t = correspondence[i];
    if (t < 0) continue;
    if (t >= target_desc.rows())
      throw InvalidInputError("csas: correspondence[" + std::to_string(i) + "] = " + std::to_string(t) +
                              " is out of range for " + std::to_string(target_desc.rows()) +
                              " target vertices");
    pair_source.push_back(static_cast<int>(i));
    pair_target.push_back(t);
  }
  const int n_pairs = static_cast<int>(pair_source.size());
  if (n_pairs < 2)
    throw InvalidInputError("csas: need at least 2 corresponding vertices, got " + std::to_string(n_pairs));

  Rng rng(options.seed);
  const std::vector<int> order = random_permutation(n_pairs, rng);
  const int n_train =
      std::clamp(static_cast<int>(std::lround(options.train_fraction * n_pairs)), 1, n_pairs - 1);
  std::vector<int> train_s, train_t, test_s, test_t;
  for (int r = 0; r < n_pairs; ++r) {
    const auto p = static_cast<std::size_t>(order[static_cast<std::size_t>(r)]);
    (r < n_train ? train_s : test_s).push_back(pair_source[p]);
    (r < n_train ? train_t : test_t).push_back(pair_target[p]);
  }

  const Mat Xs_train_raw = gather_rows(source_desc, train_s);
  const Mat Yt_train_raw = gather_rows(target_desc, train_t);
  const Standardizer source_z = fit_standardizer(Xs_train_raw);
  const Standardizer target_z = fit_standardizer(Yt_train_raw);
  const Mat X_train = standardize(source_z, Xs_train_raw);
  const Mat Y_train = standardize(target_z, Yt_train_raw);
  const Mat X_test = standardize(source_z, gather_rows(source_desc, test_s));
  const Mat Y_test = standardize(target_z, gather_rows(target_desc, test_t));

  CsasResult result;
  result.train_pairs = n_train;
  result.test_pairs = n_pairs - n_train;

  if (source_desc.cols() == target_desc.cols()) {
    double cosine_sum = 0.0;
    for (Eigen::Index r = 0; r < X_test.rows(); ++r) {
      const double denom = X_test.row(r).norm() * Y_test.row(r).norm();
      cosine_sum += denom > 0.0 ? X_test.row(r).dot(Y_test.row(r)) / denom : 0.0;
    }
    result.direct_cosine = cosine_sum / static_cast<double>(X_test.rows());
  } else {
    result.direct_cosine = std::numeric_limits<double>::quiet_NaN();
  }

  const RidgeModel map = fit_ridge(X_train, Y_train, options.lambda, options.ridge);
  result.ridge_iterations = map.iterations;
  const Mat Y_pred = predict(map, X_test);
  result.csas_r2 = r_squared(Y_test, Y_pred);
  result.train_r2 = r_squared(Y_train, predict(map, X_train));
  const double y_norm = Y_test.norm();
  result.relative_residual =
      y_norm > 0.0 ? (Y_pred - Y_test).norm() / y_norm : std::numeric_limits<double>::quiet_NaN();

  const std::vector<int> nearest = exact_nearest_rows(Y_pred, standardize(target_z, target_desc));
  int hits = 0;
  for (std::size_t r = 0; r < nearest.size(); ++r) hits += nearest[r] == test_t[r] ? 1 : 0;
  result.nn_accuracy = static_cast<double>(hits) / static_cast<double>(nearest.size());
  return result;
}

}  // namespace pr
