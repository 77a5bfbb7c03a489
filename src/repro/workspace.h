#pragma once
// The workspace an experiment runs in: dataset resolution (prepared real data or the built-in
// synthetic benchmark), per-shape geometry and operators (memoised), and cached spectra and local
// descriptors. Experiments ask it for descriptors; the cache makes repeats free. A facade: each job
// is one piece (dataset_store, geometry_cache, descriptor_store, perturbed_store, shard_policy,
// extraction_timing) and Workspace delegates to it.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "data/manifest.h"
#include "data/synthetic.h"
#include "mesh/trimesh.h"
#include "operators/spectrum.h"
#include "perturb/perturb.h"
#include "repro/cache.h"
#include "repro/dataset_store.h"
#include "repro/descriptor_store.h"  // normalize_shape_descriptor, compute_local_descriptor
#include "repro/dgm_details.h"
#include "repro/extraction_timing.h"
#include "repro/geometry_cache.h"  // ShapeGeometry, make_geometry, compute_shape_spectrum
#include "repro/methods.h"
#include "repro/perturbed_store.h"
#include "repro/shard_policy.h"

namespace pr {

class RunRecord;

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

class Workspace {
 public:
  explicit Workspace(WorkspaceOptions options, RunRecord* record = nullptr);
  // The pieces hold references to each other and to record_: a workspace stays where it was built.
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const WorkspaceOptions& options() const { return options_; }
  Cache& cache() { return cache_; }
  RunRecord* record() { return record_; }
  // Stage timings go to this record (the runner sets it for each experiment of `paper_repro all`).
  void set_record(RunRecord* record) { record_ = record; }

  static bool is_synthetic_name(const std::string& name) { return DatasetStore::is_synthetic_name(name); }

  // Shard mode. A shard run exists only to fill the shared cache with its part of the extraction
  // work; its tables are not kept. Shape `index` belongs to shard index mod shard_count.
  bool sharded() const { return shards_.sharded(); }
  bool owns(std::size_t index) const { return shards_.owns(index); }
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
    return raw_descriptor_key(geometry, spec);  // descriptor_store.h
  }

  // Computes one shape's descriptor from scratch (no cache), including the spectrum for spectral
  // families; returns seconds. Used by tab:efficiency and `paper_repro bench`.
  double time_extraction(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  // The timing tables' measurement: time_extraction's seconds, cached (stage "extraction-timing",
  // keyed by the descriptor key) with the host, date and thread count it was measured with, and
  // reused unless the workspace was opened with retime.
  ExtractionTiming extraction_timing(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);

 private:
  WorkspaceOptions options_;
  Cache cache_;
  RunRecord* record_;  // the pieces below read it through a reference, so set_record reaches them
  ShardPolicy shards_;
  DatasetStore datasets_;
  GeometryCache geometry_;
  DescriptorStore descriptors_;
  PerturbedStore perturbed_;
  ExtractionTimer timer_;
};

}  // namespace pr
