#pragma once
// Diffused Geodesic Moments (Algorithm 1): seeds → implicit responses (Eq. 1) → distance-like
// fields (Eq. 2) → moments over seeds per scale → concatenation over scales.
#include <cstdint>
#include <string>
#include <vector>

#include "descriptors/moments.h"
#include "descriptors/tensor.h"
#include "fields/heat_method.h"
#include "fields/heat_response.h"
#include "fields/seeds.h"
#include "mesh/trimesh.h"
#include "operators/laplacian.h"

namespace pr {

// The seed field φ_{s,t} fed to the moments (paper, "Seed-Conditioned Fields"; tab:field-time).
enum class DgmField {
  implicit_heat,         // default: Eq. 1 response, Eq. 2 transform
  graph_geodesic,        // Dijkstra edge-graph distances d, then log_distance_field(d, t)
  heat_method_geodesic,  // CGAL heat-method distances d (options.heat_method_mode), then
                         // log_distance_field(d, t)
};
std::string to_string(DgmField field);
DgmField dgm_field_from_string(const std::string& name);  // throws InvalidInputError

// Adaptive spectral time scales (tab:field-time, "adaptive_spectrum"). The text gives no rule; this
// one is pyFM's HKS time grid: `count` scales log-spaced from t_min = 4 ln 10 / λ_max to
// t_max = 4 ln 10 / λ_1, ascending, where λ_max is the largest given eigenvalue and λ_1 the smallest
// one above 1e-8·λ_max (skips the constant mode(s)). On a unit-area sphere with 48 eigenpairs this
// gives t ∈ [0.017, 0.37] against the fixed {0.01, 0.03, 0.07, 0.15}. count = 1 returns t_max.
// Throws InvalidInputError if count < 1 or fewer than two eigenvalues are positive.
std::vector<double> adaptive_scales(const Vec& eigenvalues, int count);

struct DgmOptions {
  HeatResponseOptions heat;  // scales, ε, system sign, steps (only scales matter for distance fields)
  int seed_count = 24;       // paper: k = 24
  SeedMode seed_mode = SeedMode::euclidean_deterministic;
  std::uint64_t random_seed = 13;  // used by euclidean_random only
  std::vector<Moment> moments = kAllMoments;
  DgmField field = DgmField::implicit_heat;
  HeatMethodMode heat_method_mode = HeatMethodMode::intrinsic_delaunay;  // heat_method_geodesic only
  // Replace heat.scales by adaptive_scales(eigenvalues, heat.scales.size()): needs the overload of
  // compute_dgm that takes the eigenvalues.
  bool scales_from_spectrum = false;
  // heat.steps > 1: solve each step at t/steps instead of the full t (the total diffusion time stays
  // t; one factorisation per scale either way). tab:heat-steps' published numbers use the full t.
  bool split_step_time = false;
  // Append kTensorChannels (λ1 ≥ λ2 ≥ λ3 of the seed covariance, descriptors/tensor.h) per scale.
  bool tensor_branch = false;
  double tensor_temperature = kDefaultTensorTemperature;
  // Use these seed vertices instead of farthest-point sampling (tab:synchronized-seed-dgm copies a
  // source shape's seeds to its target through the ground-truth map). Empty: sample seed_count seeds.
  std::vector<int> explicit_seeds;
  // Follow-up / mechanism probes: zero-mean Gaussian noise of standard deviation noise_sigma · rms(column)
  // added to each seed column of the quantity that precedes the Eq. 2 / log transform — the raw
  // implicit response (before clipping) or the geodesic distance (then clipped at 0). 0 = off.
  double noise_sigma = 0.0;
  std::uint64_t noise_seed = 13;
  bool operator==(const DgmOptions&) const = default;  // repro/descriptor_families.h round-trip
};

struct DgmResult {
  // #V×dgm_channel_count, raw (not normalised). Columns: the moments scale-major
  // [m_{t0}(mean..max), m_{t1}(...), ...], then, with tensor_branch, the invariants scale-major
  // [λ1 λ2 λ3 at t0, at t1, ...].
  Mat moments;
  std::vector<int> seeds;
  // One per scale. implicit_heat: the raw responses before clipping; distance fields: the raw
  // distance matrix (the same for every scale).
  std::vector<RawResponseStats> raw_stats;
  std::vector<double> scales;  // the scales actually used (fixed or adaptive)
  // implicit_heat: how each scale's Eq. 1 systems were solved (factorisation, LU fallback, backward
  // error); empty for the distance fields.
  std::vector<HeatSolveReport> heat_solves;
};

// |moments|·|scales| + (tensor_branch ? kTensorChannels·|scales| : 0).
int dgm_channel_count(const DgmOptions& options);

DgmResult compute_dgm(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass, const EdgeGraph& graph,
                      const DgmOptions& options);
// The same, with the spectrum (L φ = λ M φ, ascending) for scales_from_spectrum; the eigenvalues
// are ignored when scales_from_spectrum is false.
DgmResult compute_dgm(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass, const EdgeGraph& graph,
                      const DgmOptions& options, const Vec& eigenvalues);

}  // namespace pr

namespace pr {

// The seed-conditioned fields φ_{s,t} that DGM takes moments over (paper, "Seed-Conditioned
// Fields"): implicit_heat gives Eq. 1 responses after the Eq. 2 transform, the distance modes give
// log_distance_field(d, t). compute_dgm's moment columns at scale j are exactly
// seed_moments(fields[j], options.moments) (same arithmetic, bit for bit). For figures and for
// analyses that need the per-seed fields (soft Voronoi, moment compression).
struct DgmFields {
  std::vector<int> seeds;      // as DgmResult::seeds
  std::vector<double> scales;  // as DgmResult::scales (fixed or adaptive)
  std::vector<Mat> fields;  // one #V×|seeds| matrix per scale: fields[j](x, s) = φ_{seeds[s], scales[j]}(x)
  std::vector<RawResponseStats> raw_stats;   // as DgmResult::raw_stats
  std::vector<HeatSolveReport> heat_solves;  // as DgmResult::heat_solves
};

DgmFields compute_dgm_fields(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                             const EdgeGraph& graph, const DgmOptions& options);
// With the spectrum, for scales_from_spectrum (ignored otherwise), as the matching compute_dgm.
DgmFields compute_dgm_fields(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                             const EdgeGraph& graph, const DgmOptions& options, const Vec& eigenvalues);

}  // namespace pr
