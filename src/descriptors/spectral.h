#pragma once
// Spectral point signatures from a partial eigendecomposition (docs/methods.md#hks to #si-hks). Every open
// convention is an option; the experiment configs say which value the paper runs use and why.
#include <string>

#include "core/types.h"
#include "operators/spectrum.h"

namespace pr {

// A "zero mode" is an eigenpair with λ ≤ 1e-8·max|λ| (φ₀, one per connected component).
// Ratios (scaled HKS, SI-HKS) factor out e^{−λ_min t} so that large times do not underflow to 0/0.

enum class HksTimeGrid {
  pyfm,   // geomspace(4 ln10/λ_max, 4 ln10/λ_1, n)   (λ_1: first eigenvalue > 1e-8 relative)
  fixed,  // t = t0·base^τ, τ = 0..n−1 (Shape Google style; options.fixed_t0, fixed_base)
};

struct HksOptions {
  int num_times = 24;
  HksTimeGrid grid = HksTimeGrid::pyfm;
  bool keep_zero_mode = true;  // pyFM keeps φ₀; Rodolà's calc_HKS skips it
  bool scaled = true;          // divide by the heat trace Σ_k e^{−λ_k t} (pyFM scaled=True)
  double fixed_t0 = 1024.0;
  double fixed_base = 1.32;
};
Vec hks_times(const Vec& eigenvalues, const HksOptions& options);
Mat hks(const Spectrum& spectrum, const HksOptions& options = {});  // #V×num_times

enum class WksEnergyGrid {
  pyfm,   // σ = 7(log λ_max − log λ_1)/n, e = linspace(log λ_1 + 2σ, log λ_max − 2σ, n)
  aubry,  // e = linspace(log λ_1, log λ_max/1.02, n), σ = variance_factor·(e₂ − e₁); λ_1 = first kept
};

struct WksOptions {
  int num_energies = 24;
  WksEnergyGrid grid = WksEnergyGrid::aubry;
  double variance_factor = 6.0;   // aubry grid: σ = 6·Δe (wks_variance = 6)
  double zero_cutoff = 1e-5;      // eigenvalues ≤ cutoff are dropped (pyFM)
  bool scaled = true;             // divide by C_e = Σ_k exp(−(e − log λ_k)²/2σ²)
};
Mat wks(const Spectrum& spectrum, const WksOptions& options = {});  // #V×num_energies

struct SihksOptions {
  double alpha = 2.0;        // t = t0·α^τ
  double t0 = 0.01;          // Bronstein's t0 = 1 is nearly degenerate on unit-area meshes
  double tau_min = 0.0;
  double tau_max = 15.0;
  double tau_step = 1.0 / 16.0;
  int num_frequencies = 24;  // |FFT| bins kept
  bool drop_dc = true;       // skip the DC bin (1-based index 1 in Bronstein's Omega)
  bool keep_zero_mode = false;  // λ₀ contributes nothing to the derivative numerator
};
// τ = tau_min:tau_step:tau_max (MATLAB colon, 241 samples by default); |DFT| bins 1..F (0..F−1 with DC).
Mat sihks(const Spectrum& spectrum, const SihksOptions& options = {});  // #V×num_frequencies

}  // namespace pr
