#pragma once
// Per-shape geometry for the workspace: each dataset shape's mesh and operators, built once and kept
// in memory, and its Laplacian spectrum and eigenvalues, cached on disk.
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "core/types.h"
#include "data/manifest.h"
#include "mesh/trimesh.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"

namespace pr {

class Cache;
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

// Shape geometry from a mesh (operators assembled here, so every consumer uses the same ones).
ShapeGeometry make_geometry(TriMesh mesh);
Spectrum compute_shape_spectrum(const ShapeGeometry& geometry, const SpectrumOptions& options, MassType mass);
// Cache key of a shape's spectrum (stage "spectrum", keyed by the mesh hash).
std::string shape_spectrum_key(const ShapeGeometry& geometry, const SpectrumOptions& options, MassType mass);

class GeometryCache {
 public:
  // Load times go to `*record` when it is set.
  GeometryCache(Cache& cache, RunRecord* const& record);

  // Shape `index` of the dataset, loaded and its operators assembled once (one loader per shape).
  const ShapeGeometry& geometry(const Manifest& dataset, std::size_t index);
  std::shared_ptr<const Spectrum> spectrum(const Manifest& dataset, std::size_t index,
                                           const SpectrumOptions& options, MassType mass);
  std::shared_ptr<const Spectrum> spectrum(const ShapeGeometry& geometry, const SpectrumOptions& options,
                                           MassType mass);
  // The eigenvalues alone, cached as their own small entry.
  Vec eigenvalues(const Manifest& dataset, std::size_t index, const SpectrumOptions& options, MassType mass);
  std::string spectrum_key(const Manifest& dataset, std::size_t index, const SpectrumOptions& options,
                           MassType mass);
  // The shape's vertex count: from the manifest where it is listed, else from the loaded mesh.
  Eigen::Index vertex_count(const Manifest& dataset, std::size_t index);

 private:
  Cache& cache_;
  RunRecord* const& record_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const ShapeGeometry>> geometry_;  // key: dataset/index
  std::map<std::string, std::mutex> geometry_locks_;
};

}  // namespace pr
