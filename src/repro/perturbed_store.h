#pragma once
// Perturbed shapes for the robustness tables: each dataset shape after a perturbation (cached mesh)
// and its raw local descriptors, keyed by the perturbed mesh.
#include <cstddef>
#include <string>
#include <vector>

#include "core/recent_cache.h"
#include "core/types.h"
#include "data/manifest.h"
#include "mesh/trimesh.h"
#include "operators/spectrum.h"
#include "perturb/perturb.h"
#include "repro/methods.h"

namespace pr {

class Cache;
class GeometryCache;
class RunRecord;
class ShardPolicy;

class PerturbedStore {
 public:
  // Stage timings go to `*record` when it is set.
  PerturbedStore(Cache& cache, GeometryCache& geometry, const ShardPolicy& shards, RunRecord* const& record);

  // See Workspace for each of these.
  TriMesh perturbed_mesh(const Manifest& dataset, std::size_t index, const Perturbation& perturbation);
  std::vector<Mat> perturbed_local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                               const Perturbation& perturbation);
  std::vector<std::string> perturbed_descriptor_keys(const Manifest& dataset, const DescriptorSpec& spec,
                                                     const Perturbation& perturbation);

 private:
  Cache& cache_;
  GeometryCache& geometry_;
  const ShardPolicy& shards_;
  RunRecord* const& record_;
  // Spectra of perturbed meshes, kept in memory only (on disk they would double the cache): the
  // robustness tables extract HKS and then WKS from the same perturbed shapes, one eigensolve each.
  RecentCache<Spectrum> spectra_;
};

}  // namespace pr
