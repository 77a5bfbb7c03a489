#pragma once
// Heat-method geodesic distances (Crane et al. 2013; docs/methods.md#heat-method) through CGAL's
// Heat_method_3::Surface_mesh_geodesic_distances_3. CGAL is confined to heat_method.cpp (pimpl):
// its headers cost ~20 s and ~1 GB per translation unit.
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "mesh/trimesh.h"

namespace pr {

enum class HeatMethodMode {
  // Default: CGAL builds an intrinsic Delaunay triangulation (after mollifying near-degenerate
  // triangles, CGAL #5010 / PR #5037, in CGAL ≥ 5.1) and runs the heat method on it. Its cotangent
  // Laplacian has non-negative weights, which matters on scanned meshes where about half the
  // triangles are obtuse; it is also the default of CGAL's free function.
  intrinsic_delaunay,
  direct,  // the input triangulation as is (CGAL requires it to have no degenerate faces)
};
std::string to_string(HeatMethodMode mode);
HeatMethodMode heat_method_mode_from_string(const std::string& name);  // throws InvalidInputError

// CGAL's conventions (docs/methods.md#heat-method): t = (mean edge)², heat step (M + tL)u = δ_s with the
// Kronecker δ (SimplicialLDLT), Poisson step on L + 1e-8·I, distance d_i = |φ_i − φ_s| so d_s = 0.
// Both factorisations happen once, in the constructor; each distances(s) call is then one heat
// solve, one gradient/divergence pass and one Poisson solve.
class HeatMethodSolver {
 public:
  // Throws InvalidInputError for an empty mesh, an out-of-range or unreferenced vertex, or faces
  // CGAL's Surface_mesh rejects (non-manifold configurations).
  explicit HeatMethodSolver(const TriMesh& mesh, HeatMethodMode mode = HeatMethodMode::intrinsic_delaunay);
  ~HeatMethodSolver();
  HeatMethodSolver(HeatMethodSolver&&) noexcept;
  HeatMethodSolver& operator=(HeatMethodSolver&&) noexcept;

  HeatMethodMode mode() const;
  int num_vertices() const;
  // #V distances from one source vertex. Not thread-safe (CGAL keeps the source set in the solver).
  // Throws NumericalError if CGAL returns non-finite values (e.g. a vertex on another component).
  Vec distances(int source);
  // #V×k, column i = distances(sources[i]) (one source at a time, not the multi-source minimum).
  Mat distances(const std::vector<int>& sources);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pr
