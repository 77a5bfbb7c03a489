#include "repro/geometry_cache.h"

#include <chrono>

#include <nlohmann/json.hpp>

#include "mesh/geometry.h"
#include "repro/cache.h"
#include "repro/record.h"
#include "repro/stages.h"

namespace pr {
namespace {

constexpr int kSpectrumStageVersion = 1;

// Spectrum <-> one matrix: row 0 holds the eigenvalues, rows 1..n the eigenvectors.
Mat pack_spectrum(const Spectrum& s) {
  Mat packed(s.vectors.rows() + 1, s.vectors.cols());
  packed.row(0) = s.values.transpose();
  packed.bottomRows(s.vectors.rows()) = s.vectors;
  return packed;
}

Spectrum unpack_spectrum(const Mat& packed) {
  Spectrum s;
  s.values = packed.row(0).transpose();
  s.vectors = packed.bottomRows(packed.rows() - 1);
  return s;
}

}  // namespace

ShapeGeometry make_geometry(TriMesh mesh) {
  ShapeGeometry g;
  g.hash = mesh_hash(mesh);
  g.L = cotan_stiffness(mesh);
  g.mass_barycentric = lumped_mass(mesh, MassType::barycentric);
  g.mass_voronoi = lumped_mass(mesh, MassType::voronoi);
  g.graph = edge_graph(mesh);
  g.mesh = std::move(mesh);
  return g;
}

Spectrum compute_shape_spectrum(const ShapeGeometry& g, const SpectrumOptions& options, MassType mass) {
  return compute_spectrum(g.L, g.mass(mass), options);
}

std::string shape_spectrum_key(const ShapeGeometry& g, const SpectrumOptions& o, MassType mass) {
  const nlohmann::json config = {{"count", o.count},
                                 {"shift", o.shift},
                                 {"tolerance", o.tolerance},
                                 {"mass", mass == MassType::voronoi ? "voronoi" : "barycentric"}};
  return cache_key(stages::kSpectrum, kSpectrumStageVersion, config, {g.hash});
}

GeometryCache::GeometryCache(Cache& cache, RunRecord* const& record) : cache_(cache), record_(record) {}

const ShapeGeometry& GeometryCache::geometry(const Manifest& dataset, std::size_t index) {
  const std::string key = dataset.name + "/" + std::to_string(index);
  std::mutex* shape_lock;
  {
    std::lock_guard lock(mutex_);
    auto it = geometry_.find(key);
    if (it != geometry_.end()) return *it->second;
    shape_lock = &geometry_locks_[key];
  }
  std::lock_guard shape_guard(*shape_lock);  // one loader per shape; others wait for it
  {
    std::lock_guard lock(mutex_);
    auto it = geometry_.find(key);
    if (it != geometry_.end()) return *it->second;
  }
  const auto start = std::chrono::steady_clock::now();
  auto g = std::make_shared<const ShapeGeometry>(make_geometry(load_shape(dataset, index)));
  if (record_)
    record_->add_stage_time("load+operators",
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::lock_guard lock(mutex_);
  return *geometry_.emplace(key, std::move(g)).first->second;
}

std::shared_ptr<const Spectrum> GeometryCache::spectrum(const Manifest& dataset, std::size_t index,
                                                        const SpectrumOptions& options, MassType mass) {
  return spectrum(geometry(dataset, index), options, mass);
}

std::shared_ptr<const Spectrum> GeometryCache::spectrum(const ShapeGeometry& g,
                                                        const SpectrumOptions& options, MassType mass) {
  const Mat packed = cache_.matrix(stages::kSpectrum, shape_spectrum_key(g, options, mass),
                                   [&] { return pack_spectrum(compute_shape_spectrum(g, options, mass)); });
  return std::make_shared<const Spectrum>(unpack_spectrum(packed));
}

Vec GeometryCache::eigenvalues(const Manifest& dataset, std::size_t index, const SpectrumOptions& options,
                               MassType mass) {
  const ShapeGeometry& g = geometry(dataset, index);
  const std::string key =
      cache_key(stages::kEigenvalues, kSpectrumStageVersion, {{"of", shape_spectrum_key(g, options, mass)}});
  const Mat values = cache_.matrix(
      stages::kEigenvalues, key, [&] { return Mat(this->spectrum(dataset, index, options, mass)->values); });
  return values.col(0);
}

std::string GeometryCache::spectrum_key(const Manifest& dataset, std::size_t index,
                                        const SpectrumOptions& options, MassType mass) {
  return shape_spectrum_key(geometry(dataset, index), options, mass);
}

Eigen::Index GeometryCache::vertex_count(const Manifest& dataset, std::size_t index) {
  return static_cast<Eigen::Index>(dataset.shapes[index].vertices > 0
                                       ? dataset.shapes[index].vertices
                                       : geometry(dataset, index).mesh.num_vertices());
}

}  // namespace pr
