#pragma once
// Correspondence evaluation (docs/methods.md#geodesic-error, pyFM eval/evaluate.py) and the descriptor
// nearest-neighbour baseline of tab:pyfm-correspondence.
//
// Conventions: maps are indexed by TARGET vertex and hold SOURCE vertices (pyFM p2p_21), so errors
// are geodesic distances on the SOURCE mesh: err[t] = d_source(predicted[t], ground_truth[t]).
// Mean error is divided by √(area of the source mesh), not the diameter (docs/conventions.md#map-direction);
// hit@10% counts err ≤ 0.1 × geodesic diameter of the source mesh.
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "core/types.h"
#include "fields/heat_method.h"
#include "mesh/trimesh.h"
#include "operators/spectrum.h"

namespace pr {

struct GeodesicErrorOptions {
  // Evaluate on at most this many target vertices (0 = all), drawn without replacement by
  // pr::Rng(seed); distances come from one heat-method solve per distinct ground-truth vertex.
  int max_samples = 200;
  std::uint64_t seed = kDefaultSeed;
  double hit_fraction = 0.1;  // hit@10%: threshold as a fraction of the geodesic diameter
  HeatMethodMode mode = HeatMethodMode::intrinsic_delaunay;
};

struct GeodesicErrorResult {
  double mean_error = 0.0;             // mean d_source(pred, gt) / √area_source over the evaluated targets
  double hit_rate = 0.0;               // fraction of evaluated targets with d ≤ hit_fraction × diameter
  double diameter = 0.0;               // max heat-method distance from the sampled ground-truth vertices
  double sqrt_area = 0.0;              // √(surface area of the source mesh)
  std::vector<int> evaluated_targets;  // the sampled target vertices, ascending
  std::vector<double> errors;          // unnormalised d_source(pred, gt), parallel to evaluated_targets
};

// Precomputes heat-method distances on the source mesh from the ground-truth images of a fixed
// deterministic sample of target vertices, so several predicted maps (HKS, WKS, DGM, NN, pyFM,
// ZoomOut) are scored on the same points. The diameter is estimated as the largest distance from
// those sampled sources (a lower bound of the true diameter).
class GeodesicErrorEvaluator {
 public:
  // ground_truth: #V_target entries in [0, #V_source), or −1 for a target vertex without ground truth
  // (never sampled; with all targets valid the sample is the same as before). Throws
  // InvalidInputError on bad indices, no valid entry, and
  // whatever HeatMethodSolver throws on a bad mesh.
  GeodesicErrorEvaluator(const TriMesh& source_mesh, const std::vector<int>& ground_truth,
                         const GeodesicErrorOptions& options = {});
  // predicted: #V_target entries in [0, #V_source); throws InvalidInputError otherwise.
  GeodesicErrorResult evaluate(const std::vector<int>& predicted) const;

 private:
  GeodesicErrorOptions options_;
  int num_source_vertices_ = 0;
  std::vector<int> ground_truth_;
  std::vector<int> evaluated_targets_;
  std::vector<int> distance_column_;  // per evaluated target: its column in distances_
  Mat distances_;                     // #V_source × #distinct sampled ground-truth vertices
  double diameter_ = 0.0;
  double sqrt_area_ = 0.0;
};

// One-shot form of GeodesicErrorEvaluator(source_mesh, ground_truth, options).evaluate(predicted).
GeodesicErrorResult geodesic_error(const TriMesh& source_mesh, const std::vector<int>& predicted,
                                   const std::vector<int>& ground_truth,
                                   const GeodesicErrorOptions& options = {});

// NN baseline: for each target vertex the nearest source vertex in descriptor space (Euclidean,
// rows are vertices, same column count; ties: lowest index). Returns #V_target entries.
std::vector<int> nn_descriptor_map(const Mat& source_descriptors, const Mat& target_descriptors);

// Low-pass descriptors for the "spec. NN" column of tab:pyfm-bandwidth: Φ_k Φ_kᵀ M D, the
// M-orthogonal projection of each descriptor column onto the first k eigenfunctions (#V×p).
// Throws InvalidInputError if k is outside [1, #eigenpairs] or sizes disagree.
Mat spectral_lowpass(const Spectrum& spectrum, const Vec& mass, const Mat& descriptors, int k);

}  // namespace pr
