#pragma once
// Spectral compressibility (paper tab:spectral-compressibility): how much of each descriptor
// channel's energy lives in the low-frequency band a functional-map solver retains.
#include <vector>

#include "core/types.h"
#include "operators/spectrum.h"

namespace pr {

struct CompressibilityResult {
  std::vector<int> ks;        // the band sizes asked for, in the given order
  Vec energy_fraction;        // per k: mean over used channels of the retained energy fraction (R²_k)
  Mat channel_energy;         // used channels × ks: the per-channel fractions
  double roughness = 0.0;     // mean over used channels of the Dirichlet Rayleigh quotient
  Vec channel_roughness;      // per used channel
  std::vector<int> channels;  // indices of the used (non-constant) descriptor channels
};

// For each channel d (column of `descriptors`, #V rows), with d_c = d − (Σ m_i d_i / Σ m_i) its
// mass-weighted centring (the constant is what φ₀ would capture for free: uncentred positive
// signatures like HKS would score ≈1 at any k):
//   energy_k(d)  = ‖Φ_kᵀ M d_c‖² / (d_cᵀ M d_c)   (Φ_k = first k columns of the M-orthonormal
//                                                   spectrum, φ₀ included; = 1 − relative M-norm residual)
//   roughness(d) = d_cᵀ L d_c / d_cᵀ M d_c        (scale-free, so equal on z-scored channels; equals
//                                                   λ_j for d = φ_j)
// Averages are unweighted over channels. Constant channels (‖d_c‖_∞ ≤ 1e-12·max(1, ‖d‖_∞)) have no
// defined fraction and are left out (listed in `channels`). L is the PSD cotangent stiffness the
// spectrum was computed from. Throws InvalidInputError when a k is < 1 or exceeds the spectrum size.
CompressibilityResult spectral_compressibility(const Mat& descriptors, const Spectrum& spectrum,
                                               const SparseMatrix& stiffness, const Vec& mass,
                                               const std::vector<int>& ks);

// Φ_k Φ_kᵀ M D: each channel replaced by its M-orthogonal projection on the first k eigenfunctions
// (for the band-limited "spec. NN / spec. CSAS" variants of tab:pyfm-bandwidth).
Mat project_onto_spectrum(const Mat& descriptors, const Spectrum& spectrum, const Vec& mass, int k);

}  // namespace pr
