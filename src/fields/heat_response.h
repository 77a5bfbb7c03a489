#pragma once
// Eq. 1: (M ± tL + εI) u_{s,t} = e_s — one sparsity pattern analysed once per shape, one numeric
// factorisation per scale, one checked block solve over all seeds — and Eq. 2, the Varadhan-style
// transform to a distance-like field.
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "operators/factorization.h"

namespace pr {

// The sign of L in Eq. 1 (docs/conventions.md#sign-of-l).
enum class HeatSystem {
  as_written,  // M + t·L_psd + εI: SPD (the Notation section's stiffness L), CHOLMOD supernodal LLᵀ
  paper,       // M − t·L_psd + εI: symmetric indefinite (libigl-sign cotmatrix), reproduces the paper's
               // negative-response diagnostics; singular when 1/t is an eigenvalue of (L, M + εI)
};
std::string to_string(HeatSystem system);
HeatSystem heat_system_from_string(const std::string& name);

// The default of HeatResponseOptions::mumps_min_vertices: where the MUMPS and simplicial LDLᵀ bounds
// cross (38k-47k vertices interpolated from scripts/bench-scale.sh; experiments/descriptors.yaml).
inline constexpr int kDefaultMumpsMinVertices = 45000;

struct HeatResponseOptions {
  std::vector<double> scales{0.01, 0.03, 0.07, 0.15};  // paper: four DGM scales
  double epsilon = 1e-8;                               // paper: ε = 1e-8
  HeatSystem system = HeatSystem::as_written;
  int steps = 1;  // >1: sequential implicit steps u_{j+1} = A⁻¹ (M u_j), u_1 = A⁻¹ e_s
  // The factorisation each system uses. The indefinite system is still symmetric: LDLᵀ without
  // pivoting, checked as below, with UMFPACK LU (partial pivoting) as the fallback.
  FactorizationKind spd_factorization = FactorizationKind::cholmod_supernodal;
  FactorizationKind indefinite_factorization = FactorizationKind::cholmod_ldlt;
  // The size rule (heat.mumps_min_vertices): the `paper` system of a mesh with at least this many
  // vertices uses mumps_ldlt instead of cholmod_ldlt (MUMPS's multifrontal LDLᵀ grows more slowly but
  // costs more on small meshes); 0 turns the rule off. Only cholmod_ldlt is switched: another
  // indefinite_factorization is used at every size.
  int mumps_min_vertices = kDefaultMumpsMinVertices;
  // The check of every LDLᵀ/LLᵀ scale: it is solved with UMFPACK LU instead when its factorisation
  // fails, when an LDLᵀ pivot is near zero, |d_k| ≤ pivot_tolerance · max_i |A_ii| (without pivoting
  // a tiny pivot means element growth; mumps_ldlt, which pivots, instead counts the pivots whose row
  // has ∞-norm ≤ pivot_tolerance · ‖A‖∞ when it reaches them), or when a block solve's normwise backward
  // error (symmetric_backward_error) exceeds backward_error_tolerance. On the test meshes LDLᵀ gives 5e-17 to
  // 3e-15 and its smallest pivot ratio is above 3e-5.
  double pivot_tolerance = 1e-10;
  double backward_error_tolerance = 1e-12;
  bool operator==(const HeatResponseOptions&) const = default;  // repro/descriptor_families.h round-trip
};

// The factorisation HeatSystems uses for a mesh of `vertices` vertices: spd_factorization for
// as_written; for paper indefinite_factorization, or mumps_ldlt by the size rule above.
FactorizationKind heat_factorization(const HeatResponseOptions& options, Eigen::Index vertices);

// How one scale's systems were solved (run records count the LU fallbacks per dataset).
struct HeatSolveReport {
  FactorizationKind factorization = FactorizationKind::umfpack_lu;  // whose solutions were returned
  bool lu_fallback = false;     // the configured LDLᵀ/LLᵀ was rejected by the check, LU used instead
  std::string fallback_reason;  // why, one line (empty without a fallback)
  double backward_error = 0;    // largest normwise backward error of the returned solves
  double smallest_pivot = -1;   // min_k |d_k| / max_i |A_ii| of the LDLᵀ attempt; −1 without one
};

// The Eq. 1 matrices of every scale of one shape. They share one sparsity pattern (L's plus the
// diagonal), analysed once here; each scale is then assembled in place on that pattern and
// factorised numerically on its own.
class HeatSystems {
 public:
  HeatSystems(const SparseMatrix& L, const Vec& mass, HeatResponseOptions options);
  ~HeatSystems();
  HeatSystems(HeatSystems&&) noexcept;

  const HeatResponseOptions& options() const;
  int num_scales() const;
  SparseMatrix matrix(int scale_index) const;  // M ± t_j L + εI on the shared pattern
  // Factorises scale j, solves Eq. 1 for the seeds (`steps` implicit steps) with the check and LU
  // fallback above, and frees the factor. Thread-safe: concurrent calls share only the analysis.
  Mat raw_responses(int scale_index, const std::vector<int>& seeds, HeatSolveReport* report = nullptr) const;
  // The same for any right-hand sides (#V rows), e.g. seed_rhs(seeds) built once for every scale.
  Mat solve(int scale_index, const Mat& rhs, HeatSolveReport* report = nullptr) const;
  // Eq. 1's right-hand sides: column i is the Kronecker unit vector e_{seeds[i]} (not M e_s).
  Mat seed_rhs(const std::vector<int>& seeds) const;

 private:
  friend class HeatResponseSolver;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// HeatSystems with every scale factorised up front (in parallel across scales) and kept, for
// callers that solve several seed sets per scale.
class HeatResponseSolver {
 public:
  HeatResponseSolver(const SparseMatrix& L, const Vec& mass, HeatResponseOptions options);
  ~HeatResponseSolver();
  HeatResponseSolver(HeatResponseSolver&&) noexcept;

  const HeatResponseOptions& options() const { return systems_.options(); }
  int num_scales() const { return systems_.num_scales(); }
  // Raw responses for scale index j: #V×k, column i solves the system with RHS e_{seeds[i]}.
  // Not concurrently for one scale (the factor's solve workspace is shared).
  Mat raw_responses(int scale_index, const std::vector<int>& seeds, HeatSolveReport* report = nullptr) const;

 private:
  struct ScaleFactor;
  HeatSystems systems_;
  std::vector<std::unique_ptr<ScaleFactor>> factors_;
};

struct RawResponseStats {
  double negative_fraction = 0;  // fraction of entries < 0 (before clipping)
  double min = 0;
  double max = 0;
};

// Eq. 2 in place, column by column: ψ = −log([u]₊/(max u + 1e-12) + 1e-12),
// φ = (ψ − min ψ)/(q95(ψ − min ψ) + 1e-12). q95 uses linear interpolation between order
// statistics (numpy's default percentile). raw_stats (optional): raw_response_stats of the input,
// taken in the same pass.
void varadhan_transform(Mat& responses, RawResponseStats* raw_stats = nullptr);
double quantile_linear(const Vec& values, double q);

RawResponseStats raw_response_stats(const Mat& responses);

}  // namespace pr
