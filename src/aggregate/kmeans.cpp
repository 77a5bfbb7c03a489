#include "aggregate/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/rng.h"

namespace pr {

namespace {

// Rows per assignment block: fixed, so the arithmetic of every point does not depend on the
// thread count (blocks are the unit of parallel work).
constexpr Eigen::Index kBlockRows = 1024;

struct Assignment {
  Eigen::VectorXi labels;
  Vec squared_distances;  // exact ‖x_i − μ_{a(i)}‖²
  double inertia = 0;
};

// Nearest centroid of every point (lowest index on ties). Distances come from one small GEMM per
// block, ‖x−c‖² = ‖x‖² − 2x·c + ‖c‖² after centring both on the centroid mean (less cancellation);
// the reported distance to the chosen centroid is then recomputed exactly.
Assignment assign_points(const Mat& centroids, const Mat& points) {
  const Eigen::Index n = points.rows(), k = centroids.rows();
  const Eigen::RowVectorXd shift = centroids.colwise().mean();
  const Mat centred_centroids = centroids.rowwise() - shift;
  const Vec centroid_norms = centred_centroids.rowwise().squaredNorm();
  Assignment result;
  result.labels.resize(n);
  result.squared_distances.resize(n);
  const Eigen::Index blocks = (n + kBlockRows - 1) / kBlockRows;
  parallel_for(static_cast<std::size_t>(blocks), [&](std::size_t b) {
    const Eigen::Index start = static_cast<Eigen::Index>(b) * kBlockRows;
    const Eigen::Index rows = std::min(kBlockRows, n - start);
    const Mat block = points.middleRows(start, rows).rowwise() - shift;
    Mat scores = -2.0 * (block * centred_centroids.transpose());  // rows×k
    scores.rowwise() += centroid_norms.transpose();               // ‖x‖² is common to a row: omitted
    for (Eigen::Index r = 0; r < rows; ++r) {
      int best = 0;
      for (Eigen::Index c = 1; c < k; ++c)
        if (scores(r, c) < scores(r, best)) best = static_cast<int>(c);
      result.labels(start + r) = best;
      result.squared_distances(start + r) = (points.row(start + r) - centroids.row(best)).squaredNorm();
    }
  });
  result.inertia = result.squared_distances.sum();  // serial sum: index order
  return result;
}

// k-means++ (Arthur & Vassilvitskii 2007): each next centre is drawn with probability ∝ D(x)².
Mat kmeans_plus_plus(const Mat& points, int clusters, Rng& rng) {
  const Eigen::Index n = points.rows();
  Mat centroids(clusters, points.cols());
  centroids.row(0) = points.row(static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n))));
  Vec nearest = (points.rowwise() - centroids.row(0)).rowwise().squaredNorm();
  for (int c = 1; c < clusters; ++c) {
    const double total = nearest.sum();
    Eigen::Index chosen = 0;
    if (total > 0) {
      const double target = rng.uniform() * total;
      double cumulative = 0;
      chosen = -1;
      for (Eigen::Index i = 0; i < n; ++i) {
        cumulative += nearest(i);
        if (cumulative > target) {
          chosen = i;
          break;
        }
      }
      if (chosen < 0) {  // rounding left target ≥ the running sum: last point with positive weight
        chosen = n - 1;
        while (chosen > 0 && nearest(chosen) == 0) --chosen;
      }
    } else {
      // Every point coincides with a centre already (fewer distinct points than clusters).
      chosen = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n)));
    }
    centroids.row(c) = points.row(chosen);
    nearest = nearest.cwiseMin((points.rowwise() - centroids.row(c)).rowwise().squaredNorm());
  }
  return centroids;
}

// Means of the assigned points, summed in index order. An empty cluster takes the point farthest
// from its current centroid (lowest index on ties), each such point used once.
Mat update_centroids(const Mat& points, const Assignment& assignment, int clusters) {
  const Eigen::Index d = points.cols();
  Mat sums = Mat::Zero(clusters, d);
  std::vector<long> counts(static_cast<std::size_t>(clusters), 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    sums.row(assignment.labels(i)) += points.row(i);
    ++counts[static_cast<std::size_t>(assignment.labels(i))];
  }
  Vec available = assignment.squared_distances;
  for (int c = 0; c < clusters; ++c) {
    if (counts[static_cast<std::size_t>(c)] > 0) {
      sums.row(c) /= static_cast<double>(counts[static_cast<std::size_t>(c)]);
      continue;
    }
    Eigen::Index farthest = 0;
    for (Eigen::Index i = 1; i < available.size(); ++i)
      if (available(i) > available(farthest)) farthest = i;
    sums.row(c) = points.row(farthest);
    available(farthest) = -1;  // not reused for another empty cluster
  }
  return sums;
}

KMeansModel lloyd(const Mat& points, Mat centroids, const KMeansOptions& options) {
  Assignment current = assign_points(centroids, points);
  KMeansModel model;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    centroids = update_centroids(points, current, options.clusters);
    Assignment next = assign_points(centroids, points);
    model.iterations = iteration + 1;
    const bool unchanged = next.labels == current.labels;
    const double change = std::abs(current.inertia - next.inertia) /
                          std::max(current.inertia, std::numeric_limits<double>::min());
    current = std::move(next);
    if (unchanged || change < options.tolerance) break;
  }
  // The returned inertia is that of the returned centroids with their nearest-centroid assignment.
  model.centroids = std::move(centroids);
  model.inertia = current.inertia;
  return model;
}

}  // namespace

KMeansModel kmeans_fit(const Mat& points, const KMeansOptions& options) {
  if (options.clusters < 1)
    throw InvalidInputError("kmeans_fit: clusters must be ≥ 1, got " + std::to_string(options.clusters));
  if (options.restarts < 1)
    throw InvalidInputError("kmeans_fit: restarts must be ≥ 1, got " + std::to_string(options.restarts));
  if (options.max_iterations < 0)
    throw InvalidInputError("kmeans_fit: max_iterations must be ≥ 0, got " +
                            std::to_string(options.max_iterations));
  if (points.cols() == 0) throw InvalidInputError("kmeans_fit: points have 0 columns");
  if (points.rows() < options.clusters)
    throw InvalidInputError("kmeans_fit: " + std::to_string(points.rows()) + " points for " +
                            std::to_string(options.clusters) + " clusters");
  if (!points.allFinite()) throw InvalidInputError("kmeans_fit: points contain NaN or Inf");

  const Rng root(options.seed);
  KMeansModel best;
  for (int restart = 0; restart < options.restarts; ++restart) {
    Rng rng = root.split(static_cast<std::uint64_t>(restart));  // one stream per restart
    KMeansModel model = lloyd(points, kmeans_plus_plus(points, options.clusters, rng), options);
    if (restart == 0 || model.inertia < best.inertia) best = std::move(model);  // ties: earlier restart
  }
  return best;
}

Eigen::VectorXi kmeans_assign(const KMeansModel& model, const Mat& points) {
  if (model.centroids.rows() == 0) throw InvalidInputError("kmeans_assign: empty codebook");
  if (points.cols() != model.centroids.cols())
    throw InvalidInputError("kmeans_assign: points have " + std::to_string(points.cols()) +
                            " columns, codebook has " + std::to_string(model.centroids.cols()));
  return assign_points(model.centroids, points).labels;
}

}  // namespace pr
