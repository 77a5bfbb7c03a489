#pragma once
// Per-shape local descriptors for the workspace: raw descriptors and their cache keys, the DGM side
// outputs, dataset-normalised descriptor sets, and a small memory cache of recently used sets.
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/recent_cache.h"
#include "core/types.h"
#include "data/manifest.h"
#include "repro/dgm_details.h"
#include "repro/geometry_cache.h"
#include "repro/methods.h"

namespace pr {

class Cache;
class RunRecord;
class ShardPolicy;

// The per-shape local normalisations (none, per_shape: z-score + signed log) applied to one shape's
// raw descriptor, as local_descriptors applies them. Fitted scopes (dataset, pca_whiten) need other
// shapes: InvalidInputError naming `what`.
Mat normalize_shape_descriptor(const Mat& raw, NormalizationScope scope, const std::string& what);

// The full pipeline for one mesh outside any dataset (bench, tests).
Mat compute_local_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec,
                             const Spectrum* spectrum = nullptr);
// compute_local_descriptor, and for DGM its side outputs into `details` (the DgmDetails blob) if given.
Mat compute_raw_descriptor(const ShapeGeometry& geometry, const Spectrum* spectrum,
                           const DescriptorSpec& spec, nlohmann::json* details);
// Cache key of a shape's raw descriptor (the family's stage, keyed by the mesh hash).
std::string raw_descriptor_key(const ShapeGeometry& geometry, const DescriptorSpec& spec);
// The same key for the mesh with hash (or upstream key) `mesh`, whose vertex count is not known
// here (the key of a spec's default factorisation path).
std::string raw_descriptor_key(const std::string& mesh, const DescriptorSpec& spec);
// The same key for a mesh of `vertices` vertices (DGM's factorisation rule may depend on the size).
std::string raw_descriptor_key(const std::string& mesh, Eigen::Index vertices, const DescriptorSpec& spec);

class DescriptorStore {
 public:
  // DGM heat-solve counts and stage timings go to `*record` when it is set.
  DescriptorStore(Cache& cache, GeometryCache& geometry, const ShardPolicy& shards, RunRecord* const& record);

  // See Workspace for each of these.
  Mat raw_local_descriptor(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  Mat raw_local_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec);
  std::string descriptor_key(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  std::vector<std::string> descriptor_keys(const Manifest& dataset, const DescriptorSpec& spec);
  DgmDetails dgm_details(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  std::vector<DgmDetails> all_dgm_details(const Manifest& dataset, const DescriptorSpec& spec);
  std::vector<Mat> local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                     const std::vector<int>& fit_indices);
  std::shared_ptr<const std::vector<Mat>> recent_locals(const std::string& key,
                                                        const std::function<std::vector<Mat>()>& load) {
    return recent_.get(key, load);
  }

 private:
  // The cached raw descriptor; a DGM one adds its heat solves to the run record under
  // `heat_solves_dataset` (nullptr for a mesh outside any dataset: not counted).
  Mat cached_raw_descriptor(const ShapeGeometry& g, const DescriptorSpec& spec,
                            const std::string* heat_solves_dataset);

  Cache& cache_;
  GeometryCache& geometry_;
  const ShardPolicy& shards_;
  RunRecord* const& record_;
  // Sets of local descriptors kept in memory while among the most recently used (bounded by bytes).
  RecentCache<std::vector<Mat>> recent_;
};

}  // namespace pr
