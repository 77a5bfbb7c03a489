#pragma once
// k-means with k-means++ seeding (Arthur & Vassilvitskii 2007) and Lloyd iterations: a small,
// readable implementation so that the codebook is a fitted model with its own seed. Assignment
// runs in parallel, the centroid update sums points in index order: the result is bitwise
// identical for a given seed whatever the thread count.
#include <cstdint>

#include "core/types.h"

namespace pr {

struct KMeansOptions {
  int clusters = 16;        // paper: 16 VLAD clusters
  std::uint64_t seed = 13;  // paper: runtime seed 13
  int max_iterations = 100;
  double tolerance = 1e-6;  // stop when the relative inertia change falls below this
  int restarts = 1;         // best inertia of this many k-means++ initialisations
};

struct KMeansModel {
  Mat centroids;       // clusters×d
  double inertia = 0;  // Σ squared distance to the assigned centroid
  int iterations = 0;
};

// points: n×d, one row per sample. An empty cluster is re-seeded with the point farthest from its
// centroid (deterministic).
KMeansModel kmeans_fit(const Mat& points, const KMeansOptions& options = {});
Eigen::VectorXi kmeans_assign(const KMeansModel& model, const Mat& points);  // nearest, lowest index on ties

}  // namespace pr
