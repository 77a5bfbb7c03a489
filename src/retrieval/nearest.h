#pragma once
// Exact Euclidean nearest neighbours between row sets, the inner loop of every point-map step
// (pyFM FM_to_p2p, ZoomOut, the descriptor NN baseline). A one-level ball tree on the points
// prunes whole clusters with the triangle inequality and scores the surviving clusters with small
// matrix products, so the result is the brute-force argmin at a fraction of its cost whenever the
// points have structure (spectral embeddings of a surface are a 2-manifold in R^k).
#include <cstdint>
#include <vector>

#include "core/types.h"

namespace pr {

// What the search did (for timing notes and tests): candidate distances computed vs the brute-force
// count #queries × #points.
struct NearestRowsStats {
  std::int64_t evaluated_pairs = 0;
  std::int64_t brute_force_pairs = 0;
  int clusters = 0;  // 0: the brute-force path was taken (small inputs)
};

// For each row of `queries` the index of its Euclidean-nearest row of `points`; ties go to the lowest
// index. Exact: a cluster is skipped only if a rounding-safe lower bound of its distance exceeds an
// upper bound of the best distance found. Parallel over fixed query blocks, so the result does not
// depend on the thread count. Throws InvalidInputError on a column mismatch or empty `points`.
std::vector<int> exact_nearest_rows(const Mat& queries, const Mat& points, NearestRowsStats* stats = nullptr);

// The plain blocked-GEMM scan (‖p‖² − 2 q·p, row-wise argmin): the reference the pruned search must
// agree with, and the path taken for small inputs.
std::vector<int> brute_force_nearest_rows(const Mat& queries, const Mat& points);

}  // namespace pr
