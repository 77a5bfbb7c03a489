#pragma once
// Retrieval by cosine distance and leave-one-out evaluation (docs/methods.md#retrieval-metrics).
#include <vector>

#include "core/types.h"

namespace pr {

// Rows are global codes; returns the symmetric n×n matrix 1 − cos(x_i, x_j) (zero rows → 1).
Mat cosine_distance_matrix(const Mat& codes);
// Cross distances 1 − cos(q_i, g_j), #queries×#gallery, clamped to [0, 2]; a zero code is at
// distance 1 from everything. With query i and gallery item i the same shape (e.g. perturbed vs
// clean), evaluate_retrieval's leave-one-out excludes exactly that pair.
Mat cosine_distance_matrix(const Mat& queries, const Mat& gallery);

struct RetrievalScores {
  double map = 0;                         // mean average precision over all queries
  double top1 = 0;                        // fraction of queries whose nearest other shape shares its label
  std::vector<double> average_precision;  // per query; NaN for a query with R = 0
};

// Leave-one-out: the query itself is excluded from its ranking. Ranking is by ascending
// distance, ties broken by the lower shape index (deterministic). AP = Σ_k rel_k·P@k / R with
// R = |class| − 1; a query with R = 0 is skipped (not counted in the mAP or top-1 mean).
RetrievalScores evaluate_retrieval(const Mat& distances, const std::vector<int>& labels);

// Late distance fusion: Σ_i w_i · D_i / median(off-diagonal D_i) (scale-free weights).
Mat fuse_distances(const std::vector<Mat>& distances, const std::vector<double>& weights);

}  // namespace pr
