#pragma once
// Shared by the functional-map tables (tab:pyfm-correspondence, tab:pyfm-bandwidth,
// tab:synchronized-seed-dgm; paper "Descriptor–Solver Compatibility", docs/methods.md#functional-maps):
// same-subject shape pairs, their ground truth through the manifest's correspondence files, the
// pyFM fit + ZoomOut protocol and its geodesic evaluation.
//
// Direction (docs/conventions.md#map-direction): "source" is pyFM's mesh1 and "target" its mesh2; point
// maps are indexed by TARGET vertex and hold source vertices (pyFM p2p_21), errors are geodesic
// distances on the source mesh divided by √(source area).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common.h"
#include "core/progress.h"
#include "diagnostics/csas.h"
#include "matching/evaluation.h"
#include "matching/functional_map.h"
#include "repro/protocols.h"
#include "repro/workspace.h"

namespace pr::experiments {

struct PairTruth {
  std::vector<int> target_to_source;  // #V_target: source vertex of each target vertex, −1 = none
  std::vector<int> source_to_target;  // #V_source: target vertex of each source vertex, −1 = none
};
// Through the manifest's per-vertex correspondence files (both shapes index the reference shape's
// vertices; lowest vertex wins if two share one). DatasetError if a shape has no correspondence file
// or the pair has no corresponding vertex.
PairTruth pair_ground_truth(const Manifest& dataset, const ShapePair& pair, int source_vertices,
                            int target_vertices);

// The pyFM pipeline of the paper's matching diagnostics: fit_functional_map at k_fit modes, then
// ZoomOut for `zoomout_iterations` steps of `zoomout_step` modes (pyFM zoomout_refine(nit, step)).
// Which way round a point map is computed and read (`evaluation.map_direction`; docs/conventions.md). The
// paper's errors (0.75-1.2) sit 3-10x above this code's; a map read the wrong way round is one
// candidate explanation, so each reading is a key `paper_repro explain` can try.
enum class MapDirection {
  target_to_source,  // default: maps indexed by target vertex, holding source vertices (pyFM p2p_21)
  source_to_target,  // the roles swapped: maps indexed by source vertex, errors on the target mesh
  // The default map misread as indexed by SOURCE vertex holding TARGET vertices: errors
  // d_target(map[v], gt_source_to_target[v]); defined only for pairs with equal vertex counts.
  misread,
};
// What the mean geodesic error is divided by (`evaluation.error_normalization`).
enum class ErrorNormalization {
  sqrt_area,  // default: √(area of the mesh the error is measured on) (pyFM eval)
  diameter,   // the estimated geodesic diameter (the hit@ threshold's unit)
  none,       // raw distances in the prepared mesh's units (unit area: equal to sqrt_area)
};

struct FmapProtocol {
  SpectrumOptions spectrum;  // eigenpairs per shape; needs k_fit + iterations·step
  MassType mass = MassType::barycentric;
  FunctionalMapOptions fit;  // fit.k_source = fit.k_target = k_fit
  int zoomout_iterations = 15;
  int zoomout_step = 1;
  GeodesicErrorOptions evaluation;
  MapDirection direction = MapDirection::target_to_source;
  ErrorNormalization normalization = ErrorNormalization::sqrt_area;
};
// The pairs in the protocol's direction (source_to_target swaps each pair's roles), so that tables
// extract descriptors and fit maps for the shapes in the roles they are evaluated in.
std::vector<ShapePair> orient_pairs(std::vector<ShapePair> pairs, const FmapProtocol& protocol);
// Reads `matching:` {spectrum: {count, shift}, mass, fit: {k, w_descriptor, w_laplacian, w_dcomm,
// w_orient, descriptor_subsample, normalize_descriptors, init}, zoomout: {iterations, step}} and
// `evaluation:` {samples, hit_fraction, seed}; every key is required (the YAML documents each), except
// the open conventions map_direction (target_to_source | source_to_target | misread) and
// error_normalization (sqrt_area | diameter | none), whose defaults are the first values.
FmapProtocol read_fmap_protocol(const ConfigNode& matching, const ConfigNode& evaluation);
nlohmann::json to_json(const FmapProtocol& protocol);
// Eigenpairs the pipeline needs at fit size k (ConfigError-free check; throws InvalidInputError).
int required_eigenpairs(const FmapProtocol& protocol, int k_fit);

// A GeodesicErrorEvaluator built on first use: its heat-method distances are needed only when an
// evaluation is not in the cache. Copies share one evaluator; get() is thread-safe. With a key
// (the pair's evaluation key), evaluators of the same pair are shared within the process.
class LazyEvaluator {
 public:
  LazyEvaluator() = default;
  LazyEvaluator(std::string key, std::function<GeodesicErrorEvaluator()> make);
  const GeodesicErrorEvaluator& get() const;
  const GeodesicErrorEvaluator* operator->() const { return &get(); }
  explicit operator bool() const { return state_ != nullptr; }  // false: no ground truth to score against

 private:
  struct State;
  std::shared_ptr<State> state_;
};

// One loaded pair: geometry and spectra from the workspace (cached), ground truth, an evaluator
// holding the heat-method distances from the sampled ground-truth vertices (built lazily), and the
// keys under which its functional maps and evaluations are cached.
struct PairData {
  ShapePair pair;
  const ShapeGeometry* source = nullptr;  // owned by the workspace
  const ShapeGeometry* target = nullptr;
  std::shared_ptr<const Spectrum> source_spectrum, target_spectrum;
  PairTruth truth;
  LazyEvaluator evaluator;  // misread: on the target mesh, source-indexed truth
  ErrorNormalization normalization = ErrorNormalization::sqrt_area;
  Cache* cache = nullptr;  // the workspace's (null: nothing is cached)
  std::string source_spectrum_key, target_spectrum_key;
  std::string evaluation_key;  // evaluation mesh + ground truth + evaluation options
};
// Loads every pair (parallel over pairs; spectra computed once per shape through the cache).
std::vector<PairData> load_pairs(Workspace& workspace, const Manifest& dataset,
                                 const std::vector<ShapePair>& pairs, const FmapProtocol& protocol);

struct MapQuality {
  double error = 0.0;  // mean geodesic error / √area
  double hit = 0.0;    // hit@hit_fraction of the geodesic diameter
};
// Cached (stage "map-evaluation", keyed by the pair's evaluation key and the map's content hash).
MapQuality evaluate_map(const PairData& pair, const std::vector<int>& target_to_source);
// evaluate_map(pair, nn_descriptor_map(source, target)), cached by the descriptors' content hashes
// (stage "nn-map-evaluation"), so a rerun does not search nearest neighbours again.
MapQuality evaluate_nn_map(const PairData& pair, const Mat& source_descriptor, const Mat& target_descriptor);
// Cache keys of those two stages (tests check what they depend on).
std::string functional_map_key(const PairData& pair, const Mat& source_descriptor,
                               const Mat& target_descriptor, const FmapProtocol& protocol, int k_fit);
std::string map_evaluation_key(const PairData& pair, const std::vector<int>& target_to_source);

// The descriptor a matching table uses for one shape: the raw local descriptor with the spec's
// per-shape normalisation (none or per_shape; fitted scopes throw InvalidInputError).
Mat matching_descriptor(Workspace& workspace, const Manifest& dataset, std::size_t index,
                        const DescriptorSpec& spec);

struct PyfmResult {
  std::vector<int> point_map;  // #V_target, after ZoomOut
  FunctionalMapFitSummary fit;
  double seconds = 0.0;  // fit + ZoomOut wall time
};
// fit at k_fit (≤ the spectra) + ZoomOut to k_fit + iterations·step; `on_zoomout_iteration` (if
// set) is called after each ZoomOut iteration with (done, total) when the map is computed. Cached
// (stage "functional-map", keyed by both spectra, the descriptors' content hashes and the protocol),
// with the seconds measured when it was computed.
PyfmResult run_pyfm(const PairData& pair, const Mat& source_descriptor, const Mat& target_descriptor,
                    const FmapProtocol& protocol, int k_fit,
                    const std::function<void(int, int)>& on_zoomout_iteration = {});

// Progress of a stage of run_pyfm calls, in steps: per pair its fit and each ZoomOut iteration, so
// lines with counts and ETA appear within a pair (one pair at k = 128 takes minutes), not only after.
class PyfmProgress {
 public:
  PyfmProgress(const std::string& stage, std::size_t pairs, const FmapProtocol& protocol)
      : progress_(stage, pairs * static_cast<std::size_t>(1 + protocol.zoomout_iterations),
                  "steps (fit + ZoomOut iterations per pair)") {}
  // run_pyfm's on_zoomout_iteration.
  std::function<void(int, int)> on_zoomout_iteration() {
    return [this](int, int) { progress_.tick(); };
  }
  void fit_done() { progress_.tick(); }  // after run_pyfm returns: the pair's fit step

 private:
  Progress progress_;
};

// `csas:` {lambda, train_fraction, seed} (diagnostics/csas.h), every key required.

}  // namespace pr::experiments
