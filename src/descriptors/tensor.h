#pragma once
// DGM tensor branch (paper, "Global Descriptors": "coordinate-weighted covariance invariants from
// the seed fields"; extrinsic, optional). The text gives no formula; this is the definition used:
//   w_s(x) = softmax_s(−φ_s(x)/τ)                       (the paper's soft Voronoi assignment)
//   p̄(x)  = Σ_s w_s(x) p_s,   C(x) = Σ_s w_s(x) (p_s − p̄(x))(p_s − p̄(x))ᵀ   (3×3, PSD)
// with p_s the embedded coordinates of seed s. The invariants are the eigenvalues of C(x),
// sorted descending (λ1 ≥ λ2 ≥ λ3 ≥ 0): invariant to rotations and translations of the mesh,
// scaling as length². C(x) is the seed spread seen from x: near a single seed it collapses to 0,
// at a boundary between two seeds it is rank one, at a junction of three it is rank two.
#include "core/types.h"

namespace pr {

inline constexpr int kTensorChannels = 3;                 // per scale
inline constexpr double kDefaultTensorTemperature = 0.1;  // τ, in units of the normalised φ (q95 = 1)

// fields: #V×k normalised seed fields (one column per seed); seed_positions: k×3, row s the
// coordinates of the seed of column s. Returns #V×3 (λ1, λ2, λ3). Throws InvalidInputError on a
// size mismatch or τ ≤ 0.
Mat seed_covariance_invariants(const Mat& fields, const Eigen::MatrixX3d& seed_positions,
                               double temperature = kDefaultTensorTemperature);

}  // namespace pr
