#include "fields/geodesic_fields.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "fields/heat_response.h"
#include "fields/seeds.h"

namespace pr {

Mat graph_geodesic_distances(const EdgeGraph& graph, const std::vector<int>& seeds) {
  const int n = graph.num_vertices();
  for (const int s : seeds) {
    if (s < 0 || s >= n) {
      throw InvalidInputError("graph_geodesic_distances: seed " + std::to_string(s) + " outside [0, " +
                              std::to_string(n) + ")");
    }
  }
  Mat distances(n, static_cast<Eigen::Index>(seeds.size()));
  // One single-source Dijkstra per seed; each writes only its own column.
  parallel_for(seeds.size(), [&](std::size_t i) {
    distances.col(static_cast<Eigen::Index>(i)) = dijkstra_distances(graph, {seeds[i]});
  });
  return distances;
}

Mat log_distance_field(const Mat& distances, double t) {
  if (!(t > 0.0) || !std::isfinite(t)) {
    throw InvalidInputError("log_distance_field: scale t = " + std::to_string(t) + " must be positive");
  }
  Mat fields(distances.rows(), distances.cols());
  for (Eigen::Index c = 0; c < distances.cols(); ++c) {
    double largest_finite = -std::numeric_limits<double>::infinity();
    for (Eigen::Index r = 0; r < distances.rows(); ++r) {
      if (std::isfinite(distances(r, c))) largest_finite = std::max(largest_finite, distances(r, c));
    }
    if (!std::isfinite(largest_finite)) {
      throw InvalidInputError("log_distance_field: column " + std::to_string(c) + " has no finite distance");
    }
    Vec psi(distances.rows());
    for (Eigen::Index r = 0; r < distances.rows(); ++r) {
      const double d = std::isfinite(distances(r, c)) ? distances(r, c) : largest_finite;
      psi(r) = std::log1p(d / t);
    }
    psi.array() -= psi.minCoeff();
    const double q95 = quantile_linear(psi, 0.95);
    fields.col(c) = psi / (q95 + 1e-12);
  }
  return fields;
}

}  // namespace pr
