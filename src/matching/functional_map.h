#pragma once
// Functional maps (Ovsjanikov et al. 2012) with pyFM's energy and defaults (docs/methods.md), for the
// paper's "Descriptor–Solver Compatibility" diagnostic (tab:pyfm-correspondence, tab:pyfm-bandwidth).
//
// Conventions (docs/conventions.md#map-direction):
// - "source" is pyFM's mesh1, "target" is pyFM's mesh2.
// - C is k_target × k_source and maps source spectral coefficients to target ones: g = C f
//   transfers f (coefficients in Φ_s) to g (coefficients in Φ_t), i.e. C ≈ Φ_tᵀ M_t Π Φ_s.
// - A point map is indexed by TARGET vertices: p2p[t] = the source vertex matched to target vertex t
//   (pyFM's p2p_21). It therefore runs opposite to C: the map Π (#V_t × #V_s, Π[t, p2p[t]] = 1)
//   pulls source functions back onto the target, Π f_s ≈ f_t.
// - Spectra come from compute_spectrum (L φ = λ M φ, ascending, Φᵀ M Φ = I); masses are the
//   lumped diagonals used for those spectra.
#include <string>
#include <vector>

#include "core/types.h"
#include "operators/spectrum.h"

namespace pr {

// Initial C of the optimisation. Either way the first column is fixed to
// C[0,0] = sign(φ_s0[0]·φ_t0[0])·√(area_t/area_s), C[i>0,0] = 0 and is not optimised (pyFM get_x0).
enum class FunctionalMapInit {
  zeros,     // pyFM optinit='zeros' (its default)
  identity,  // pyFM optinit='identity': eye(k_t, k_s) outside the fixed first column
};

struct FunctionalMapOptions {
  int k_source = 35;          // basis size on the source; clamped to the computed eigenpairs
  int k_target = 35;          // basis size on the target; clamped likewise
  double w_descriptor = 1.0;  // ½‖C A − B‖² (pyFM fit default 0.1, its notebook uses 1)
  double w_laplacian = 1e-3;  // ½ Σ_ij C_ij² (λ_s,j − λ_t,i)² / Σ_ij (λ_s,j − λ_t,i)² (pyFM's normalisation)
  double w_dcomm = 1.0;   // ½ Σ_d ‖C D_s,d − D_t,d C‖², D = Φᵀ M diag(d) Φ per descriptor column
  double w_orient = 0.0;  // orientation term: NOT implemented; any value > 0 throws InvalidInputError
  int descriptor_subsample = 1;  // keep descriptor columns 0, s, 2s, ... (pyFM subsample_step)
  bool normalize_descriptors =
      true;  // divide each kept column by √(dᵀ M d) on its own shape (pyFM preprocess)
  FunctionalMapInit init = FunctionalMapInit::zeros;
  // Ceres LBFGS stopping rules, set to the scipy fmin_l_bfgs_b defaults pyFM runs with.
  int max_iterations = 15000;                         // maxiter
  double function_tolerance = 2.220446049250313e-09;  // factr·eps = 1e7·2.2e-16 (relative decrease)
  double gradient_tolerance = 1e-5;                   // pgtol (max-norm of the gradient)
  int lbfgs_rank = 10;                                // m
};

// The energy of fit_functional_map in closed form, exposed so that callers can report it and tests
// can check the analytic gradient. Descriptors are #V×p (one column per descriptor function);
// both shapes must have the same p.
class FunctionalMapEnergy {
 public:
  // Throws InvalidInputError on mismatched sizes, an empty basis or descriptor, w_orient > 0.
  FunctionalMapEnergy(const Spectrum& source, const Vec& source_mass, const Mat& source_descriptors,
                      const Spectrum& target, const Vec& target_mass, const Mat& target_descriptors,
                      const FunctionalMapOptions& options);

  int k_source() const { return k_source_; }
  int k_target() const { return k_target_; }
  int num_descriptors() const { return static_cast<int>(source_ops_.size()); }
  // The fixed first column's C[0,0] = sign(φ_s0[0]·φ_t0[0])·√(area_t/area_s).
  double constant_coefficient() const { return constant_coefficient_; }
  // Energy of a k_target × k_source C; if gradient is non-null it receives dE/dC (all entries,
  // including the first column, which the solver then holds fixed).
  double evaluate(const Mat& C, Mat* gradient = nullptr) const;

 private:
  FunctionalMapOptions options_;
  int k_source_ = 0, k_target_ = 0;
  double constant_coefficient_ = 1.0;
  Mat projected_source_;                         // A = Φ_sᵀ M_s D_s   (k_s × p)
  Mat projected_target_;                         // B = Φ_tᵀ M_t D_t   (k_t × p)
  Mat eigen_sqdiff_;                             // (λ_s,j − λ_t,i)² / Σ, k_t × k_s
  std::vector<Mat> source_ops_, target_ops_;     // D_s,d (k_s×k_s), D_t,d (k_t×k_t); empty if w_dcomm = 0
  Mat source_ops_squared_, target_ops_squared_;  // Σ_d D_s,d², Σ_d D_t,d²
};

// What the solver did, for run records.
struct FunctionalMapFitSummary {
  double initial_energy = 0.0;
  double final_energy = 0.0;
  int iterations = 0;
  bool converged = false;  // false: stopped at max_iterations (the C returned is still the best found)
  std::string message;     // Ceres's termination message
};

// Minimises FunctionalMapEnergy with Ceres's GradientProblemSolver (LBFGS line search, analytic
// gradient) over every column of C but the first, from options.init. Returns C (k_target × k_source).
// Throws NumericalError if Ceres reports a failure (not for hitting max_iterations).
Mat fit_functional_map(const Spectrum& source, const Vec& source_mass, const Mat& source_descriptors,
                       const Spectrum& target, const Vec& target_mass, const Mat& target_descriptors,
                       const FunctionalMapOptions& options = {}, FunctionalMapFitSummary* summary = nullptr);

// pyFM FM_to_p2p: p2p[t] = argmin_s ‖Φ_t[t, :k_t] − (Φ_s[:, :k_s] Cᵀ)[s]‖ with (k_t, k_s) = C's size.
// Returns #V_target entries in [0, #V_source). Throws InvalidInputError if C is larger than a basis.
std::vector<int> point_map_from_fmap(const Mat& C, const Spectrum& source, const Spectrum& target);

// pyFM p2p_to_FM with the target mass: C = Φ_t[:, :k_t]ᵀ M_t Φ_s[p2p, :k_s] (k_target × k_source),
// the M-orthonormal pull-back (Φ_tᵀ M_t = Φ_t⁺ on the span). p2p as above (#V_target entries).
// Throws InvalidInputError on a wrong p2p size, an out-of-range index, or k beyond a basis.
Mat fmap_from_point_map(const std::vector<int>& p2p, const Spectrum& source, const Spectrum& target,
                        const Vec& target_mass, int k_source, int k_target);

}  // namespace pr
