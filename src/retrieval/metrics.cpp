#include "retrieval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"

namespace pr {

namespace {
Mat unit_rows(const Mat& codes) {
  Mat unit = codes;
  for (Eigen::Index i = 0; i < unit.rows(); ++i) {
    const double norm = unit.row(i).norm();
    if (norm > 0) unit.row(i) /= norm;
  }
  return unit;
}
}  // namespace

Mat cosine_distance_matrix(const Mat& queries, const Mat& gallery) {
  if (!queries.allFinite() || !gallery.allFinite())
    throw InvalidInputError("cosine_distance_matrix: codes contain NaN or Inf");
  if (queries.cols() != gallery.cols())
    throw InvalidInputError("cosine_distance_matrix: query and gallery codes differ in dimension");
  Mat distances =
      Mat::Ones(queries.rows(), gallery.rows()) - unit_rows(queries) * unit_rows(gallery).transpose();
  return distances.cwiseMax(0.0).cwiseMin(2.0);
}

Mat cosine_distance_matrix(const Mat& codes) {
  if (!codes.allFinite()) throw InvalidInputError("cosine_distance_matrix: codes contain NaN or Inf");
  const Eigen::Index n = codes.rows();
  Mat unit = codes;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = unit.row(i).norm();
    // A zero code has no direction: its similarity to everything is 0, so its distance is 1.
    if (norm > 0) unit.row(i) /= norm;
  }
  Mat distances = Mat::Ones(n, n) - unit * unit.transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      // Symmetrise exactly and clamp the rounding excursions outside [0, 2].
      const double d = std::clamp(0.5 * (distances(i, j) + distances(j, i)), 0.0, 2.0);
      distances(i, j) = d;
      distances(j, i) = d;
    }
    distances(i, i) = 0.0;  // self-distance; excluded from every ranking anyway
  }
  return distances;
}

RetrievalScores evaluate_retrieval(const Mat& distances, const std::vector<int>& labels) {
  const Eigen::Index n = distances.rows();
  if (distances.cols() != n)
    throw InvalidInputError("evaluate_retrieval: distance matrix is " + std::to_string(n) + "x" +
                            std::to_string(distances.cols()) + ", expected square");
  if (static_cast<Eigen::Index>(labels.size()) != n)
    throw InvalidInputError("evaluate_retrieval: " + std::to_string(labels.size()) + " labels for " +
                            std::to_string(n) + " shapes");
  // NaN would break the strict weak ordering of the sort below.
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j && std::isnan(distances(i, j)))
        throw InvalidInputError("evaluate_retrieval: distance (" + std::to_string(i) + ", " +
                                std::to_string(j) + ") is NaN");

  RetrievalScores scores;
  scores.average_precision.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  std::vector<int> hit_at_1(static_cast<std::size_t>(n), 0);
  parallel_for(static_cast<std::size_t>(n), [&](std::size_t qi) {
    const Eigen::Index q = static_cast<Eigen::Index>(qi);
    const int label = labels[qi];
    const long relevant_total = std::count(labels.begin(), labels.end(), label) - 1;  // R = |class| − 1
    if (relevant_total == 0) return;
    std::vector<Eigen::Index> ranking;
    ranking.reserve(static_cast<std::size_t>(n - 1));
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != q) ranking.push_back(j);  // leave-one-out: the query is not in its own ranking
    std::sort(ranking.begin(), ranking.end(), [&](Eigen::Index a, Eigen::Index b) {
      const double da = distances(q, a), db = distances(q, b);
      return da < db || (da == db && a < b);  // ties: lower shape index first
    });
    double precision_sum = 0;
    long hits = 0;
    for (std::size_t k = 0; k < ranking.size() && hits < relevant_total; ++k) {
      if (labels[static_cast<std::size_t>(ranking[k])] != label) continue;
      ++hits;
      precision_sum += static_cast<double>(hits) / static_cast<double>(k + 1);  // rel_k · P@k
    }
    scores.average_precision[qi] = precision_sum / static_cast<double>(relevant_total);
    hit_at_1[qi] = labels[static_cast<std::size_t>(ranking.front())] == label ? 1 : 0;
  });

  // Means in index order over the queries that have at least one relevant shape.
  double ap_sum = 0;
  long counted = 0, top1_hits = 0;
  for (std::size_t q = 0; q < scores.average_precision.size(); ++q) {
    if (std::isnan(scores.average_precision[q])) continue;
    ap_sum += scores.average_precision[q];
    top1_hits += hit_at_1[q];
    ++counted;
  }
  if (counted > 0) {
    scores.map = ap_sum / static_cast<double>(counted);
    scores.top1 = static_cast<double>(top1_hits) / static_cast<double>(counted);
  }
  return scores;
}

namespace {

double off_diagonal_median(const Mat& distances) {
  const Eigen::Index n = distances.rows();
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(n * (n - 1)));
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != j) values.push_back(distances(i, j));
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

Mat fuse_distances(const std::vector<Mat>& distances, const std::vector<double>& weights) {
  if (distances.empty()) throw InvalidInputError("fuse_distances: no distance matrices");
  if (weights.size() != distances.size())
    throw InvalidInputError("fuse_distances: " + std::to_string(weights.size()) + " weights for " +
                            std::to_string(distances.size()) + " distance matrices");
  const Eigen::Index n = distances.front().rows();
  if (n < 2) throw InvalidInputError("fuse_distances: need at least 2 shapes");
  Mat fused = Mat::Zero(n, n);
  for (std::size_t i = 0; i < distances.size(); ++i) {
    const Mat& d = distances[i];
    if (d.rows() != n || d.cols() != n)
      throw InvalidInputError("fuse_distances: matrix " + std::to_string(i) + " is " +
                              std::to_string(d.rows()) + "x" + std::to_string(d.cols()) + ", expected " +
                              std::to_string(n) + "x" + std::to_string(n));
    if (!d.allFinite())
      throw InvalidInputError("fuse_distances: matrix " + std::to_string(i) + " has NaN or Inf");
    const double median = off_diagonal_median(d);
    // A zero median means most shapes coincide: the matrix has no scale to normalise by.
    if (!(median > 0))
      throw NumericalError("fuse_distances: matrix " + std::to_string(i) + " has off-diagonal median " +
                           std::to_string(median) + ", cannot normalise");
    fused += (weights[i] / median) * d;
  }
  return fused;
}

}  // namespace pr
