#pragma once
// Soft Voronoi assignment of vertices to seeds (paper, "Moments and Local Descriptors"):
//   p_{s,t,τ}(x) = exp(−φ_{s,t}(x)/τ) / Σ_{s'} exp(−φ_{s',t}(x)/τ)
// over the normalised seed fields φ of one scale (descriptors/dgm.h compute_dgm_fields).
#include "core/types.h"

namespace pr {

struct SoftVoronoiStats {
  double mean_entropy = 0;  // mean over vertices of −Σ_s p log p (nats), divided by log k if normalised
  double mean_margin = 0;   // mean over vertices of p_(1) − p_(2), the top-two assignment gap
};

// fields: #V×k (k ≥ 2). Computed with the log-sum-exp shift, so small τ does not underflow.
// normalized_entropy: divide by log k so a uniform assignment is 1 and a hard one 0.
// Throws InvalidInputError for k < 2, τ ≤ 0 or non-finite fields.
SoftVoronoiStats soft_voronoi_stats(const Mat& fields, double temperature, bool normalized_entropy);

}  // namespace pr
