#pragma once
// Heat-kernel-diagonal (HKS) approximations that avoid the mesh eigensolver (paper, "Moment and
// heat-approximation baselines"; docs/methods.md#heat-approximations). All return #V×|times| with
// HKS(x,t) ≈ k_t(x,x) = Σ_k e^{−λ_k t} φ_k(x)² (unscaled, zero mode kept: pr::hks with
// scaled=false, keep_zero_mode=true). Controlled implementations, not optimised reference solvers.
#include <cstdint>

#include "core/types.h"
#include "mesh/trimesh.h"
#include "operators/factorization.h"
#include "operators/laplacian.h"

namespace pr {

// Rademacher Hutchinson probes (n×probes, ±1, column-major draws from Rng(seed)); probes = 0
// gives the n×n identity, i.e. the exact diagonal (tests only: O(n²) memory).
Mat hutchinson_probes(int n, int probes, std::uint64_t seed);

// Upper estimate of λ_max(S), S = M^{-1/2} L M^{-1/2}: largest Ritz value of `steps` Lanczos
// steps (full reorthogonalisation, start vector from Rng(seed)) × 1.01, as in Hammond's SGWT
// sgwt_rough_lmax. Lanczos converges to the extreme eigenvalue far faster than power iteration.
double estimate_lambda_max(const SparseMatrix& L, const Vec& mass, int steps = 30, std::uint64_t seed = 13);

// Chebyshev coefficients c_0..c_degree of e^{−tλ} on λ ∈ [0, lambda_max], in the convention
// p(λ) = ½c_0 + Σ_{k≥1} c_k T_k(2λ/lambda_max − 1): c_k = 2(−1)^k e^{−α} I_k(α), α = t·lambda_max/2.
// e^{−α}I_k(α) by Miller's backward recurrence normalised with I_0 + 2Σ I_k = e^α (no overflow
// for any α; std::cyl_bessel_i overflows beyond α ≈ 700).
Vec chebyshev_heat_coefficients(double t, double lambda_max, int degree);

struct HksChebyshevOptions {
  int degree = 24;          // paper: Chebyshev degree 24
  int probes = 8;           // paper: 8 Hutchinson probes; 0 = exact diagonal (tests)
  std::uint64_t seed = 13;  // paper's runtime seed
  int lanczos_steps = 30;   // for λ_max
  bool operator==(const HksChebyshevOptions&) const = default;  // repro/descriptor_families.h round-trip
};
// diag e^{−tS} ≈ (1/p) Σ_j z_j ⊙ p_t(S) z_j, divided by m_x. One Chebyshev recurrence serves all
// times (the T_k(S)Z blocks are shared; only the coefficients depend on t). Degree needed grows
// like √(tλ_max), so large times are poorly resolved at degree 24 (docs/methods.md#heat-approximations).
Mat hks_chebyshev(const SparseMatrix& L, const Vec& mass, const Vec& times,
                  const HksChebyshevOptions& options = {});

struct HksPadeOptions {
  int steps = 4;   // paper: 4 backward-Euler (Padé [0/1]) steps
  int probes = 8;  // 0 = exact diagonal (tests)
  std::uint64_t seed = 13;
  FactorizationKind factorization = FactorizationKind::cholmod_supernodal;  // M + hL is SPD
  bool operator==(const HksPadeOptions&) const = default;  // repro/descriptor_families.h round-trip
};
// k_t ≈ ((M + hL)^{-1} M)^{steps} M^{-1}, h = t/steps (one factorisation per time). The diagonal
// is probed on the symmetric form M^{1/2} k_t M^{1/2} (same estimator as hks_chebyshev), then /m_x.
Mat hks_pade(const SparseMatrix& L, const Vec& mass, const Vec& times, const HksPadeOptions& options = {});

enum class HksCoarseOperator {
  // Rayleigh–Ritz (Galerkin) on the landmark graph: L_c = PᵀLP, M_c = PᵀMP with the
  // interpolation P below; the coarse eigenpairs approximate the low mesh spectrum, so the proxy
  // tracks the HKS from mid to large t (default: the FV operator's landmark values at small t are
  // dominated by cell-area noise of the sampling, correlation with the exact HKS < 0.5).
  galerkin,
  // Finite-volume graph Laplacian on the landmark graph: w_ij = F_ij / d_ij (F_ij the cotangent
  // flux of the linear function along ℓ_j − ℓ_i across the shared cell boundary, i.e. its
  // projected length; d_ij the graph distance below); coarse mass = cell areas.
  finite_volume,
};

struct HksMultiresolutionOptions {
  int landmarks = 384;              // paper: 384 landmarks (capped at #V)
  int interpolation_neighbors = 3;  // inverse-square-distance over the nearest landmarks
  HksCoarseOperator coarse_operator = HksCoarseOperator::galerkin;
  bool operator==(const HksMultiresolutionOptions&) const =
      default;  // repro/descriptor_families.h round-trip
};
// Coarse landmark-graph proxy (after Vaxman et al. 2010, much simplified):
//  1. landmarks by geodesic farthest point sampling (fields/seeds.h, deterministic mode);
//  2. Voronoi cells on the edge graph by labelled multi-source Dijkstra; landmarks i, j are
//     adjacent when their cells share a mesh edge; d_ij = min over shared edges (u,v) of
//     d(u) + |uv| + d(v), the shortest graph path crossing that cell boundary;
//  3. interpolation P (#V×landmarks, rows sum to 1): inverse-square Euclidean distance over the
//     nearest `interpolation_neighbors` landmarks among a vertex's owner and the owner's
//     coarse-graph neighbours;
//  4. the coarse operator (see HksCoarseOperator) and its heat diagonal from a dense
//     landmarks×landmarks eigendecomposition (the coarse graph's, not the mesh's eigenproblem),
//     brought back to the vertices through P.
Mat hks_multiresolution(const TriMesh& mesh, const EdgeGraph& graph, const SparseMatrix& L, const Vec& mass,
                        const Vec& times, const HksMultiresolutionOptions& options = {});

}  // namespace pr
