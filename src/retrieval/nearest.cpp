#include "retrieval/nearest.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"

namespace pr {
namespace {

constexpr Eigen::Index kQueryBlock = 64;            // fixed: results independent of thread count
constexpr Eigen::Index kMinClusteredPoints = 1024;  // below this the scan is cheaper than the tree

void check_inputs(const Mat& queries, const Mat& points) {
  if (points.rows() == 0) throw InvalidInputError("nearest_rows: no reference points");
  if (queries.cols() != points.cols())
    throw InvalidInputError("nearest_rows: queries have " + std::to_string(queries.cols()) +
                            " columns, points " + std::to_string(points.cols()));
  if (!queries.allFinite() || !points.allFinite())
    throw InvalidInputError("nearest_rows: non-finite coordinates");
}

// Points grouped by cluster: columns [start[c], start[c+1]) of `sorted_t` are cluster c's members
// (ascending original index), `original` maps a sorted column back to the point's row.
struct Clusters {
  Mat centers;  // n_c × k (rows of `points`)
  Vec center_sqnorms;
  Vec radius;    // max member distance to its centre, computed from explicit differences
  Mat sorted_t;  // k × n_p
  Vec sorted_sqnorms;
  std::vector<int> original;
  std::vector<Eigen::Index> start;
};

// Farthest-point centres in the embedding (start: row 0; ties: lowest index) and nearest-centre
// assignment tracked along the way, so every radius is a true maximum over explicit distances.
Clusters build_clusters(const Mat& points, int num_clusters) {
  const Eigen::Index n = points.rows();
  std::vector<double> min_sq(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> owner(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::Index> center_rows;
  Eigen::Index next = 0;
  for (int c = 0; c < num_clusters; ++c) {
    center_rows.push_back(next);
    const Eigen::RowVectorXd center = points.row(next);
    const Vec sq = (points.rowwise() - center).rowwise().squaredNorm();
    double farthest = -1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto s = static_cast<std::size_t>(i);
      if (sq(i) < min_sq[s]) {
        min_sq[s] = sq(i);
        owner[s] = c;
      }
      if (min_sq[s] > farthest) {
        farthest = min_sq[s];
        next = i;
      }
    }
    if (farthest <= 0.0) break;  // every point coincides with a centre: more clusters add nothing
  }
  const int nc = static_cast<int>(center_rows.size());
  Clusters clusters;
  clusters.centers.resize(nc, points.cols());
  for (int c = 0; c < nc; ++c) clusters.centers.row(c) = points.row(center_rows[static_cast<std::size_t>(c)]);
  clusters.center_sqnorms = clusters.centers.rowwise().squaredNorm();
  clusters.radius = Vec::Zero(nc);
  std::vector<Eigen::Index> count(static_cast<std::size_t>(nc) + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(i);
    ++count[static_cast<std::size_t>(owner[s]) + 1];
    clusters.radius(owner[s]) = std::max(clusters.radius(owner[s]), std::sqrt(min_sq[s]));
  }
  std::partial_sum(count.begin(), count.end(), count.begin());
  clusters.start = count;
  clusters.original.assign(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::Index> fill(count.begin(), count.end() - 1);
  for (Eigen::Index i = 0; i < n; ++i)  // ascending i: members stay in original order
    clusters.original[static_cast<std::size_t>(
        fill[static_cast<std::size_t>(owner[static_cast<std::size_t>(i)])]++)] = static_cast<int>(i);
  clusters.sorted_t.resize(points.cols(), n);
  for (Eigen::Index j = 0; j < n; ++j)
    clusters.sorted_t.col(j) = points.row(clusters.original[static_cast<std::size_t>(j)]).transpose();
  clusters.sorted_sqnorms = clusters.sorted_t.colwise().squaredNorm().transpose();
  return clusters;
}

}  // namespace

std::vector<int> brute_force_nearest_rows(const Mat& queries, const Mat& points) {
  check_inputs(queries, points);
  const Eigen::Index nq = queries.rows();
  std::vector<int> nearest(static_cast<std::size_t>(nq), 0);
  const Vec point_sqnorms = points.rowwise().squaredNorm();
  constexpr Eigen::Index kBlock = 256;
  const auto blocks = static_cast<std::size_t>((nq + kBlock - 1) / kBlock);
  parallel_for(blocks, [&](std::size_t b) {
    const Eigen::Index begin = static_cast<Eigen::Index>(b) * kBlock;
    const Eigen::Index rows = std::min(kBlock, nq - begin);
    // ‖q − p‖² − ‖q‖² = ‖p‖² − 2 p·q; ‖q‖² does not change the argmin. One column per query.
    const Mat scores =
        (-2.0 * (points * queries.middleRows(begin, rows).transpose())).colwise() + point_sqnorms;
    for (Eigen::Index q = 0; q < rows; ++q) {
      Eigen::Index best = 0;
      scores.col(q).minCoeff(&best);  // Eigen keeps the first minimum: lowest index wins ties
      nearest[static_cast<std::size_t>(begin + q)] = static_cast<int>(best);
    }
  });
  return nearest;
}

std::vector<int> exact_nearest_rows(const Mat& queries, const Mat& points, NearestRowsStats* stats) {
  check_inputs(queries, points);
  const Eigen::Index nq = queries.rows(), np = points.rows(), dim = points.cols();
  if (stats != nullptr) *stats = NearestRowsStats{0, static_cast<std::int64_t>(nq) * np, 0};
  if (nq == 0) return {};
  if (np < kMinClusteredPoints || nq < kQueryBlock) {
    if (stats != nullptr) stats->evaluated_pairs = stats->brute_force_pairs;
    return brute_force_nearest_rows(queries, points);
  }

  // ~√n_p clusters balance the centre scan (n_q·n_c) against the member scans (n_q·n_p/n_c each).
  const int requested =
      static_cast<int>(std::clamp<double>(std::round(std::sqrt(static_cast<double>(np))), 8, 512));
  const Clusters clusters = build_clusters(points, requested);
  const auto nc = static_cast<Eigen::Index>(clusters.radius.size());

  // Rounding bounds: |fl(‖a‖² + ‖b‖² − 2a·b) − ‖a − b‖²| ≤ 4(k+2)ε(‖a‖² + ‖b‖²) with ample margin.
  const double eps_factor = 4.0 * static_cast<double>(dim + 2) * std::numeric_limits<double>::epsilon();
  const double max_point_sqnorm = clusters.sorted_sqnorms.maxCoeff();
  const Vec query_sqnorms = queries.rowwise().squaredNorm();
  const Vec radius = clusters.radius * (1.0 + 1e-12);  // the radius itself is rounded once more

  // Distance lower bounds from each query to each cluster: ‖q − c‖ − r_c ≤ ‖q − p‖ for members p.
  Mat bound = (-2.0 * (queries * clusters.centers.transpose()));
  for (Eigen::Index c = 0; c < nc; ++c)
    for (Eigen::Index q = 0; q < nq; ++q) {
      const double sq = bound(q, c) + query_sqnorms(q) + clusters.center_sqnorms(c);
      const double tolerance = eps_factor * (query_sqnorms(q) + clusters.center_sqnorms(c));
      bound(q, c) = std::sqrt(std::max(0.0, sq - tolerance)) - radius(c);
    }

  // Queries ordered by their best-bounded cluster, so a block shares its candidate clusters.
  std::vector<Eigen::Index> first_cluster(static_cast<std::size_t>(nq));
  for (Eigen::Index q = 0; q < nq; ++q) bound.row(q).minCoeff(&first_cluster[static_cast<std::size_t>(q)]);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(nq));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return first_cluster[static_cast<std::size_t>(a)] < first_cluster[static_cast<std::size_t>(b)];
  });

  std::vector<int> nearest(static_cast<std::size_t>(nq), 0);
  std::atomic<std::int64_t> evaluated{0};
  const auto blocks = static_cast<std::size_t>((nq + kQueryBlock - 1) / kQueryBlock);
  parallel_for(blocks, [&](std::size_t b) {
    const Eigen::Index begin = static_cast<Eigen::Index>(b) * kQueryBlock;
    const Eigen::Index rows = std::min(kQueryBlock, nq - begin);
    Mat block(rows, dim);
    Vec block_bound_min = Vec::Constant(nc, std::numeric_limits<double>::infinity());
    for (Eigen::Index r = 0; r < rows; ++r) {
      const Eigen::Index q = order[static_cast<std::size_t>(begin + r)];
      block.row(r) = queries.row(q);
      block_bound_min = block_bound_min.cwiseMin(bound.row(q).transpose());
    }
    std::vector<Eigen::Index> cluster_order(static_cast<std::size_t>(nc));
    std::iota(cluster_order.begin(), cluster_order.end(), Eigen::Index{0});
    std::stable_sort(cluster_order.begin(), cluster_order.end(),
                     [&](Eigen::Index a, Eigen::Index c) { return block_bound_min(a) < block_bound_min(c); });

    Vec best_score = Vec::Constant(rows, std::numeric_limits<double>::infinity());  // ‖p‖² − 2q·p
    std::vector<int> best_index(static_cast<std::size_t>(rows), std::numeric_limits<int>::max());
    Vec best_upper = Vec::Constant(rows, std::numeric_limits<double>::infinity());  // ≥ true best distance
    std::int64_t local_evaluated = 0;
    for (const Eigen::Index c : cluster_order) {
      if (block_bound_min(c) > best_upper.maxCoeff()) break;  // sorted: no later cluster is needed either
      bool needed = false;
      for (Eigen::Index r = 0; r < rows && !needed; ++r)
        needed = bound(order[static_cast<std::size_t>(begin + r)], c) <= best_upper(r);
      if (!needed) continue;
      const Eigen::Index first = clusters.start[static_cast<std::size_t>(c)];
      const Eigen::Index members = clusters.start[static_cast<std::size_t>(c) + 1] - first;
      const Mat dots = block * clusters.sorted_t.middleCols(first, members);  // rows × members
      local_evaluated += rows * members;
      for (Eigen::Index r = 0; r < rows; ++r) {
        bool improved = false;
        for (Eigen::Index m = 0; m < members; ++m) {
          const double score = clusters.sorted_sqnorms(first + m) - 2.0 * dots(r, m);
          const int index = clusters.original[static_cast<std::size_t>(first + m)];
          if (score < best_score(r) ||
              (score == best_score(r) && index < best_index[static_cast<std::size_t>(r)])) {
            best_score(r) = score;
            best_index[static_cast<std::size_t>(r)] = index;
            improved = true;
          }
        }
        if (improved) {
          const Eigen::Index q = order[static_cast<std::size_t>(begin + r)];
          const double tolerance = eps_factor * (query_sqnorms(q) + max_point_sqnorm);
          best_upper(r) = std::sqrt(std::max(0.0, query_sqnorms(q) + best_score(r)) + tolerance);
        }
      }
    }
    for (Eigen::Index r = 0; r < rows; ++r)
      nearest[static_cast<std::size_t>(order[static_cast<std::size_t>(begin + r)])] =
          best_index[static_cast<std::size_t>(r)];
    evaluated += local_evaluated;
  });
  if (stats != nullptr) {
    stats->evaluated_pairs = evaluated.load();
    stats->clusters = static_cast<int>(nc);
  }
  return nearest;
}

}  // namespace pr
