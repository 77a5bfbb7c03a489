#pragma once
// Spectral point signatures from a partial eigendecomposition (docs/methods.md#hks to #si-hks). Every open
// convention is an option; the experiment configs say which value the paper runs use and why.
#include <string>

#include "core/types.h"
#include "operators/spectrum.h"

namespace pr {

// A "zero mode" is an eigenpair with λ ≤ 1e-8·max|λ| (φ₀, one per connected component).
// Ratios (scaled HKS, SI-HKS) factor out e^{−λ_min t} so that large times do not underflow to 0/0.

// Heat weights e^{−λt} below this are set to 0 before they enter a product. Each sum they join
// also holds a term of weight 1 (the reference mode), so they are far under half an ulp and no sum
// changes; left in, their products are subnormal, which made SI-HKS 13× slower.
inline constexpr double kNegligibleHeatWeight = 1e-200;
inline double drop_negligible_heat_weight(double weight) {
  return weight < kNegligibleHeatWeight ? 0.0 : weight;
}

// Which stiffness sign the eigensolver was handed ("sign of L in the spectrum", docs/conventions.md), and
// so which (λ, φ) pairs the signature code receives. The paper's DGM numbers imply a libigl-sign
// (negative semidefinite) cotangent matrix; if its spectral baselines used the same matrix, a
// shift-invert solve at σ = −0.01 (scipy eigsh, as pyFM's laplacian_spectrum) returns the same
// eigenvectors with eigenvalues −λ, in ascending order, i.e. the mode order reversed:
// [−λ_{K−1}, …, −λ_1, −λ_0] (checked with scipy 1.10: eigsh(−L, M=M, sigma=−0.01) ascending).
enum class SpectrumSign {
  psd,  // L_psd: (λ_k, φ_k) ascending, λ_0 ≈ 0 (this repository; pyFM's cotangent_weights)
  // −L_psd into pyFM's auto_HKS / auto_WKS: they take sorted(|λ|) = [λ_0, …, λ_{K−1}] but leave the
  // eigenvectors in solver order [φ_{K−1}, …, φ_0], so λ_j is paired with φ_{K−1−j}.
  libigl_pyfm,
  // −L_psd into code that uses the eigenvalues as returned (pairs intact, signs negative): HKS
  // becomes Σ e^{+tλ}φ² on a grid from |λ|, SI-HKS differentiates log Σ e^{+λt}φ², WKS works on
  // log|λ| (so it is unchanged), and a grid built from the signed λ (HksTimeGrid::sun) changes sign.
  libigl_signed,
};
std::string to_string(SpectrumSign sign);
SpectrumSign spectrum_sign_from_string(const std::string& name);  // InvalidInputError otherwise
// The (values, vectors) the signature code receives under `sign`, from the PSD spectrum.
Spectrum solver_spectrum(const Spectrum& psd, SpectrumSign sign);

enum class HksTimeGrid {
  pyfm,   // geomspace(4 ln10/λ_max, 4 ln10/λ_1, n) over |λ| (pyFM auto_HKS: sorted(np.abs(evals)));
          // λ_1 the smallest |λ| > 1e-8·max|λ|, λ_max the largest |λ|
  fixed,  // t = t0·base^τ, τ = 0..n−1 (Shape Google style; options.fixed_t0, fixed_base)
  // Sun et al. 2009 §5 written out on the eigenvalues as given, signs kept: t log-spaced from
  // 4 ln10/λ_max to 4 ln10/λ_1 where λ_1, λ_max are the signed eigenvalues of smallest non-zero and
  // largest |λ|. On a PSD spectrum it equals `pyfm`; on a negated one every t is negative, so
  // e^{−tλ} decays again (HKS as in the PSD case, unlike `pyfm` with libigl_signed).
  sun,
};

struct HksOptions {
  int num_times = 24;
  HksTimeGrid grid = HksTimeGrid::pyfm;
  bool keep_zero_mode = true;  // pyFM keeps φ₀; Rodolà's calc_HKS skips it
  bool scaled = true;          // divide by the heat trace Σ_k e^{−λ_k t} (pyFM scaled=True)
  double fixed_t0 = 1024.0;
  double fixed_base = 1.32;
  bool operator==(const HksOptions&) const = default;  // repro/descriptor_families.h round-trip
};
Vec hks_times(const Vec& eigenvalues, const HksOptions& options);
Mat hks(const Spectrum& spectrum, const HksOptions& options = {});  // #V×num_times

enum class WksEnergyGrid {
  pyfm,  // σ = 7(log λ_max − log λ_1)/n, e = linspace(log λ_1 + 2σ, log λ_max − 2σ, n)
  aubry,  // e = linspace(log λ_1, log λ_max/1.02, n), σ = variance_factor·(e₂ − e₁); λ_1 = first kept
};

struct WksOptions {
  int num_energies = 24;
  WksEnergyGrid grid = WksEnergyGrid::aubry;
  double variance_factor = 6.0;  // aubry grid: σ = 6·Δe (wks_variance = 6)
  double zero_cutoff = 1e-5;     // eigenvalues ≤ cutoff are dropped (pyFM)
  bool scaled = true;            // divide by C_e = Σ_k exp(−(e − log λ_k)²/2σ²)
  bool operator==(const WksOptions&) const = default;  // repro/descriptor_families.h round-trip
};
Mat wks(const Spectrum& spectrum, const WksOptions& options = {});  // #V×num_energies

// How SI-HKS takes the scale derivative of log h(x, t0·α^τ) before the |FFT| over τ.
enum class SihksDerivative {
  analytic,  // −ln α · Σ λ t e^{−λt}φ² / Σ e^{−λt}φ² (Bronstein's sihks.m), one value per τ
  finite_difference,  // log h(τ_{i+1}) − log h(τ_i): the discrete derivative (one τ sample fewer)
  // The finite difference of the analytic derivative (ChunyuanLI/spectral_descriptors
  // Get_Signature.m takes an extra difference before the FFT: effectively a second derivative).
  second_difference,
};
std::string to_string(SihksDerivative derivative);

struct SihksOptions {
  double alpha = 2.0;  // t = t0·α^τ
  double t0 = 0.01;    // Bronstein's t0 = 1 is nearly degenerate on unit-area meshes
  double tau_min = 0.0;
  double tau_max = 15.0;
  double tau_step = 1.0 / 16.0;
  int num_frequencies = 24;     // |FFT| bins kept
  bool drop_dc = true;          // skip the DC bin (1-based index 1 in Bronstein's Omega)
  bool keep_zero_mode = false;  // λ₀ contributes nothing to the derivative numerator
  SihksDerivative derivative = SihksDerivative::analytic;
  bool operator==(const SihksOptions&) const = default;  // repro/descriptor_families.h round-trip
};
// τ = tau_min:tau_step:tau_max (MATLAB colon, 241 samples by default); |DFT| bins 1..F (0..F−1 with DC).
Mat sihks(const Spectrum& spectrum, const SihksOptions& options = {});  // #V×num_frequencies

}  // namespace pr
