#pragma once
// The workspace an experiment runs in: dataset resolution (prepared real data or the built-in
// synthetic benchmark), per-shape geometry and operators (memoised), and cached spectra and local
// descriptors. Experiments ask it for descriptors; the cache makes repeats free.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/recent_cache.h"
#include "core/types.h"
#include "data/manifest.h"
#include "data/synthetic.h"
#include "mesh/trimesh.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "perturb/perturb.h"
#include "repro/cache.h"
#include "repro/dgm_details.h"
#include "repro/methods.h"

namespace pr {

class RunRecord;

struct ShapeGeometry {
  TriMesh mesh;
  std::string hash;  // mesh_hash(mesh)
  SparseMatrix L;    // cotangent stiffness (PSD)
  Vec mass_barycentric;
  Vec mass_voronoi;
  EdgeGraph graph;
  const Vec& mass(MassType type) const { return type == MassType::voronoi ? mass_voronoi : mass_barycentric; }
};

struct WorkspaceOptions {
  std::filesystem::path data_root;   // prepared datasets: <data_root>/<name>/manifest.yaml
  std::filesystem::path cache_root;  // content-addressed cache + generated synthetic benchmark
  bool use_cache = true;
  SyntheticOptions synthetic;
  // Shard `shard_index` of `shard_count` (`--shard i/n`): the batched extractions compute only the
  // shapes they own (index mod n) and give stand-ins for the others that are not yet cached, and
  // only extraction stages are written to the cache. See Workspace::owns.
  int shard_index = 0;
  int shard_count = 1;
  // --retime: measure extraction times again (and replace the cached measurements) instead of
  // reusing the timings recorded in the cache.
  bool retime = false;
  // `--skip-bad`: run on the usable shapes of a prepared dataset whose manifest lists missing,
  // mismatched or non-file entries (each reported), instead of refusing the dataset.
  bool skip_bad = false;
};

// One cached extraction-time measurement (Workspace::extraction_timing).
struct ExtractionTiming {
  double seconds = 0;
  std::string host;          // where it was measured
  std::string measured_utc;  // when, ISO 8601
  int threads = 0;           // worker threads of the measuring process
  bool reused = false;       // read from the cache (false: measured by this call)
};

class Workspace {
 public:
  explicit Workspace(WorkspaceOptions options, RunRecord* record = nullptr);

  const WorkspaceOptions& options() const { return options_; }
  Cache& cache() { return cache_; }
  RunRecord* record() { return record_; }
  // Stage timings go to this record (the runner sets it for each experiment of `paper_repro all`).
  void set_record(RunRecord* record) { record_ = record; }

  static bool is_synthetic_name(const std::string& name);

  // Shard mode. A shard run exists only to fill the shared cache with its part of the extraction
  // work; its tables are not kept. Shape `index` belongs to shard index mod shard_count.
  bool sharded() const { return options_.shard_count > 1; }
  bool owns(std::size_t index) const {
    return !sharded() ||
           static_cast<int>(index % static_cast<std::size_t>(options_.shard_count)) == options_.shard_index;
  }
  // Why a dataset cannot be used ("" if it can): e.g. "not prepared: run `paper_repro data prepare kids --raw
  // <dir>`".
  std::string unavailable_reason(const std::string& name) const;
  // The dataset's manifest (synthetic views are generated on first use). DatasetError if missing.
  // A prepared dataset's entries are checked first (check_manifest_files): every problem is one
  // error line, then DatasetError refuses the dataset unless options().skip_bad drops those shapes.
  const Manifest& dataset(const std::string& name);
  // Generation summary of a synthetic view opened by dataset() (shapes, vertices, edge distortion).
  std::optional<SyntheticSummary> synthetic_summary(const std::string& name) const;

  const ShapeGeometry& geometry(const Manifest& dataset, std::size_t index);
  std::shared_ptr<const Spectrum> spectrum(const Manifest& dataset, std::size_t index,
                                           const SpectrumOptions& options, MassType mass);
  // The eigenvalues alone, cached as their own small entry (diagnostics need only these).
  Vec eigenvalues(const Manifest& dataset, std::size_t index, const SpectrumOptions& options, MassType mass);

  // The raw (unnormalised) local descriptor of one shape: #V×d, cached on disk.
  Mat raw_local_descriptor(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  // Cache key of a shape's raw local descriptor (upstream key of fitted models such as codebooks).
  std::string descriptor_key(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  // descriptor_key of every shape (parallel): identifies the descriptors without loading them.
  std::vector<std::string> descriptor_keys(const Manifest& dataset, const DescriptorSpec& spec);
  // Cache key of a shape's spectrum (upstream key of functional maps).
  std::string spectrum_key(const Manifest& dataset, std::size_t index, const SpectrumOptions& options,
                           MassType mass);
  // DGM side outputs (seeds, scales, raw response statistics and solves per scale) of the cached computation.
  DgmDetails dgm_details(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  // dgm_details of every shape (parallel over shapes; missing ones computed with their descriptor).
  std::vector<DgmDetails> all_dgm_details(const Manifest& dataset, const DescriptorSpec& spec);

  // Local descriptors of every shape, normalised as the spec says (dataset scope: z-score
  // statistics pooled over `fit_indices`, all shapes if empty). Computed in parallel over shapes
  // with a progress line.
  std::vector<Mat> local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                     const std::vector<int>& fit_indices = {});

  // The local-descriptor set `key` (e.g. a hash of its shapes' keys), loaded once and kept in
  // memory while it is among the most recently used (bounded by bytes), so repeated fits over the
  // same descriptors (codebook seeds, a PCA sweep) read and verify the disk cache once.
  std::shared_ptr<const std::vector<Mat>> recent_locals(const std::string& key,
                                                        const std::function<std::vector<Mat>()>& load);

  // --- Perturbed shapes (robustness tables) ---
  // The mesh of shape `index` after apply_perturbation, centred and scaled to unit area like any
  // input. Cached (stage "perturbed-mesh", keyed by the clean mesh hash and the perturbation).
  TriMesh perturbed_mesh(const Manifest& dataset, std::size_t index, const Perturbation& perturbation);
  // Raw local descriptors of every shape after the perturbation, normalised per shape as the spec
  // says. Only `none` and `per_shape` are accepted (a dataset-fitted normalisation would need the
  // clean fit: InvalidInputError). Parallel over shapes; operators are built only on a cache miss.
  std::vector<Mat> perturbed_local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                               const Perturbation& perturbation);
  // Content identity of each shape's raw perturbed descriptor without building the perturbed mesh:
  // the descriptor stage keyed by the perturbed-mesh entry's key (the clean mesh hash at the
  // identity severity, i.e. the clean descriptor's key).
  std::vector<std::string> perturbed_descriptor_keys(const Manifest& dataset, const DescriptorSpec& spec,
                                                     const Perturbation& perturbation);

  // --- Meshes outside any dataset (`describe`, `match`): the same cache entries as a dataset
  // shape with the same mesh (keys are mesh hashes). External-lift specs throw DatasetError. ---
  std::shared_ptr<const Spectrum> spectrum(const ShapeGeometry& geometry, const SpectrumOptions& options,
                                           MassType mass);
  Mat raw_local_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec);
  std::string descriptor_key(const ShapeGeometry& geometry, const DescriptorSpec& spec) const {
    return raw_descriptor_key(geometry, spec);
  }

  // Computes one shape's descriptor from scratch (no cache), including the spectrum for spectral
  // families; returns seconds. Used by tab:efficiency and `paper_repro bench`.
  double time_extraction(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  // The timing tables' measurement: time_extraction's seconds, cached (stage "extraction-timing",
  // keyed by the descriptor key) with the host, date and thread count it was measured with, and
  // reused unless the workspace was opened with retime.
  ExtractionTiming extraction_timing(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);

 private:
  std::string raw_descriptor_key(const ShapeGeometry& g, const DescriptorSpec& spec) const;
  std::string perturbed_mesh_key(const ShapeGeometry& clean, const Perturbation& perturbation) const;
  Mat compute_raw(const ShapeGeometry& g, const Spectrum* spectrum, const DescriptorSpec& spec,
                  nlohmann::json* details) const;
  // The cached raw descriptor; a DGM one adds its heat solves to the run record under
  // `heat_solves_dataset` (nullptr for a mesh outside any dataset: not counted).
  Mat cached_raw_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec,
                            const std::string* heat_solves_dataset);
  // Shard mode: fills the non-owned shapes of a batch (empty matrices) with cached entries where
  // they exist (`cached(i)`), else with stand-ins: an owned shape's rows, cycled to the shape's
  // vertex count. Stand-ins are never cached. A batch with no owned shape computes shape 0.
  void fill_unowned(const Manifest& dataset, std::vector<Mat>& locals,
                    const std::function<std::optional<Mat>(std::size_t)>& cached,
                    const std::function<Mat(std::size_t)>& compute);

  WorkspaceOptions options_;
  Cache cache_;
  RunRecord* record_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Manifest>> datasets_;
  std::map<std::string, std::string>
      refused_datasets_;  // name → why its manifest was refused (reported once)
  std::map<std::string, SyntheticSummary> synthetic_summaries_;
  std::map<std::string, std::shared_ptr<const ShapeGeometry>> geometry_;  // key: dataset/index
  std::map<std::string, std::mutex> geometry_locks_;
  std::mutex recent_mutex_;
  std::vector<std::pair<std::string, std::shared_ptr<const std::vector<Mat>>>> recent_;  // most recent last
  // Spectra of perturbed meshes, kept in memory only (on disk they would double the cache): the
  // robustness tables extract HKS and then WKS from the same perturbed shapes, one eigensolve each.
  RecentCache<Spectrum> perturbed_spectra_;
};

// The per-shape local normalisations (none, per_shape: z-score + signed log) applied to one shape's
// raw descriptor, as local_descriptors applies them. Fitted scopes (dataset, pca_whiten) need other
// shapes: InvalidInputError naming `what`.
Mat normalize_shape_descriptor(const Mat& raw, NormalizationScope scope, const std::string& what);

// Shape geometry from a mesh (operators assembled here, so every consumer uses the same ones).
ShapeGeometry make_geometry(TriMesh mesh);
// The full pipeline for one mesh outside any dataset (bench, tests).
Mat compute_local_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec,
                             const Spectrum* spectrum = nullptr);
Spectrum compute_shape_spectrum(const ShapeGeometry& geometry, const SpectrumOptions& options, MassType mass);

}  // namespace pr
