#pragma once
// GMSD-style six-term moment descriptor over a spectral signature's scale axis (paper, "Moment
// descriptors" and "Moment and heat-approximation baselines"; docs/methods.md#gmsd). Independent
// implementation from the published six-term description, not the authors' code.
#include "core/types.h"
#include "operators/laplacian.h"

namespace pr {

enum class GmsdRingWeighting {
  uniform,  // every vertex of N(x) counts once
  area,     // vertex y weighted by its lumped mass m_y
};

struct GmsdOptions {
  // log(s) instead of s: HKS decays exponentially in t (WKS bins differ by orders of magnitude
  // too), so raw-value moments would be dominated by the few small-t samples; in log space every
  // scale counts comparably, and a global factor s → c·s (mesh scale, heat-trace scaling) only
  // shifts μ and leaves σ², skewness and the ring variance unchanged. Default: true.
  bool log_signature = true;
  // Values ≤ log_floor are clamped before the log (signatures are positive in exact arithmetic;
  // the floor only guards against round-off zeros, which would give −inf).
  double log_floor = 1e-300;
  // Uniform weights over the samples, i.e. uniform in log t: the HKS/WKS grids are log-spaced
  // (geomspace), and GMSD's aim is removing sensitivity to the time parameterisation; uniform
  // sample weights treat each octave of t alike. When false, trapezoidal weights in the given
  // `scales` (the linear t measure) are used; `scales` must then hold the T scale values.
  bool uniform_in_log_scale = true;
  Vec scales;
  // Uniform one-ring weights by default: the signature is already an intrinsic, area-aware
  // quantity, and uniform weights make the ring terms plain "neighbourhood" statistics; `area`
  // is the quadrature-consistent alternative on irregular triangulations.
  GmsdRingWeighting ring_weighting = GmsdRingWeighting::uniform;
  // x ∈ N(x): the closed star, so the ring mean is defined on isolated vertices and a vertex's
  // own value is part of its neighbourhood average (as in a one-step smoothing). Default: true.
  bool include_center = true;
};

// signature: #V×T (e.g. HKS or WKS over its scale axis); graph: the mesh edge graph (one-rings);
// mass: #V lumped masses (used by area ring weighting; always size-checked). Returns #V×6:
//   0  μ(x)  = Σ_j w_j g(s(x,t_j))          temporal mean (g = log or identity, Σ_j w_j = 1)
//   1  σ²(x) = Σ_j w_j (g − μ)²             temporal variance (population)
//   2  Σ_j w_j (g − μ)³ / σ³                temporal skewness (0 where σ² < 1e-24)
//   3  E_N(x)[μ]   = Σ_y ρ_y μ(y)           one-ring conditional expectation (Σ_y ρ_y = 1)
//   4  Var_N(x)[μ] = Σ_y ρ_y (μ(y) − E_N[μ])²   one-ring conditional variance of the mean field
//   5  E_N(x)[σ²]  = Σ_y ρ_y σ²(y)          within-scale part of the ring variance
// Why the ring terms are taken of μ: terms 3–4 then describe purely *spatial* variation around x,
// separate from the temporal terms 0–2. The other reading (variance of the raw values s(y,t_j)
// pooled over the ring) is covered too: by the law of total variance it equals column 4 +
// column 5, and its expectation equals column 3; so the sixth column makes both readings
// recoverable instead of silently picking one.
Mat gmsd(const Mat& signature, const EdgeGraph& graph, const Vec& mass, const GmsdOptions& options = {});

}  // namespace pr
