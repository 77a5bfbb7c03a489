#pragma once
// The smallest eigenpairs of the generalised problem L φ = λ M φ (L PSD stiffness, M diagonal).
#include "core/types.h"

namespace pr {

struct SpectrumOptions {
  int count = 48;        // paper: 48 eigenpairs for HKS/WKS/SI-HKS
  double shift = -0.01;  // shift-invert σ < 0 keeps L − σM SPD (pyFM uses −0.01)
  int subspace = 0;      // Lanczos subspace size; 0 = min(n, max(2·count+1, 20))
  double tolerance = 1e-10;
  int max_iterations = 1000;
  // Re-run Lanczos on the deflated operator to catch copies of exactly repeated eigenvalues that a
  // single Krylov run can miss (symmetric shapes); costs a small second run.
  bool verify_complete = true;
  bool operator==(const SpectrumOptions&) const = default;  // repro/descriptor_families.h round-trip
};

struct Spectrum {
  Vec values;   // count, ascending (values[0] ≈ 0 on a closed connected mesh)
  Mat vectors;  // #V×count, M-orthonormal: Φᵀ M Φ = I
};

// Spectra shift-invert Lanczos on S = M^{-1/2} L M^{-1/2}, with (L − σM) factorised once by
// CHOLMOD (simplicial LDLᵀ: faster than supernodal here for single-vector solves), then a
// deflated check for missed copies of repeated eigenvalues (verify_complete). Sign convention
// (deterministic): each eigenvector is flipped so that its entry of largest magnitude is positive (lowest
// index wins a tie). Throws NumericalError if Lanczos does not converge.
Spectrum compute_spectrum(const SparseMatrix& L, const Vec& mass, const SpectrumOptions& options = {});

}  // namespace pr
