#pragma once
// Distance-based seed fields (paper, "Seed-Conditioned Fields": "graph-geodesic and heat-method
// geodesic field modes where seed distances are transformed by log(1 + d/t) and normalized").
// The heat-method distances themselves live in fields/heat_method.h (CGAL stays in its .cpp).
#include <vector>

#include "core/types.h"
#include "operators/laplacian.h"

namespace pr {

// #V×k: column i holds the Dijkstra distances along mesh edges from seeds[i] (+inf where the seed's
// component does not reach).
Mat graph_geodesic_distances(const EdgeGraph& graph, const std::vector<int>& seeds);

// The distance counterpart of Eq. 2, column by column on a #V×k distance matrix:
//   ψ = log(1 + d/t),  φ = (ψ − min ψ)/(q95(ψ − min ψ) + 1e-12),
// with q95 = quantile_linear(·, 0.95) (numpy's default percentile), so every column has min 0 and
// 95th percentile ≈ 1. d is used in the mesh's own units (the pipeline normalises shapes to unit
// area, the same units as the scales t). Non-finite distances (vertices a seed cannot reach) are
// first replaced by that column's largest finite distance, i.e. treated as the farthest vertices.
// Throws InvalidInputError if t ≤ 0 or a column has no finite entry.
Mat log_distance_field(const Mat& distances, double t);

}  // namespace pr
