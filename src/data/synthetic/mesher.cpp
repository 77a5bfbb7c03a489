// The CGAL-heavy part of the synthetic benchmark, kept in one translation unit because CGAL
// headers cost ~30 s and >1 GB per file: implicit-surface meshing (CGAL surface mesher),
// isotropic remeshing and closest-point queries (AABB tree).
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_with_circumcenter_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Random.h>
#include <CGAL/Robust_circumcenter_traits_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_cell_base_3.h>
#include <CGAL/Surface_mesh_default_criteria_3.h>
#include <CGAL/Surface_mesh_vertex_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/make_surface_mesh.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "data/synthetic.h"
#include "mesh/cgal.h"

namespace pr::synthetic_detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

// CGAL orders triangulation handles by address unless the vertex/cell type carries a time stamp
// (as Mesh_3's do); address order depends on the heap, so without stamps the surface mesher's
// refinement order, and thus its output, changes from call to call. Stamping every vertex and
// cell with its creation index makes the mesher deterministic.
template <class Base>
class TimeStamped : public Base {
 public:
  using Has_timestamp = CGAL::Tag_true;
  template <class Tds>
  struct Rebind_TDS {
    using Other = TimeStamped<typename Base::template Rebind_TDS<Tds>::Other>;
  };
  using Base::Base;
  std::size_t time_stamp() const { return time_stamp_; }
  void set_time_stamp(const std::size_t& stamp) { time_stamp_ = stamp; }

 private:
  std::size_t time_stamp_ = static_cast<std::size_t>(-1);
};

using MesherTraits = CGAL::Robust_circumcenter_traits_3<Kernel>;
using MesherVertex = TimeStamped<CGAL::Surface_mesh_vertex_base_3<MesherTraits>>;
using MesherCell = TimeStamped<CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<
    MesherTraits, CGAL::Surface_mesh_cell_base_3<MesherTraits>>>;
using MesherTriangulation =
    CGAL::Delaunay_triangulation_3<MesherTraits,
                                   CGAL::Triangulation_data_structure_3<MesherVertex, MesherCell>>;

double signed_volume(const TriMesh& mesh) {
  double volume = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

}  // namespace

TriMesh mesh_implicit_surface(const SignedDistance& sdf, const ImplicitMeshingOptions& options) {
  using Triangulation = MesherTriangulation;
  using C2t3 = CGAL::Complex_2_in_triangulation_3<Triangulation>;
  using GT = Triangulation::Geom_traits;
  using Function = std::function<GT::FT(GT::Point_3)>;
  using Surface = CGAL::Implicit_surface_3<GT, Function>;

  if (!(sdf(options.inside_point) < 0))
    throw InvalidInputError("synthetic mesher: the bounding-sphere centre is not inside the surface");
  // The mesher draws its initial points from CGAL's thread-local default generator, which is
  // seeded from the clock; reseeding it here makes the output a function of the options only.
  CGAL::get_default_random() = CGAL::Random(static_cast<unsigned int>(options.seed));

  Triangulation triangulation;
  C2t3 complex(triangulation);
  const Function function = [&sdf](GT::Point_3 p) { return sdf(Eigen::Vector3d(p.x(), p.y(), p.z())); };
  const GT::Point_3 center(options.inside_point.x(), options.inside_point.y(), options.inside_point.z());
  const Surface surface(function, GT::Sphere_3(center, options.bounding_radius * options.bounding_radius),
                        1e-6);
  const CGAL::Surface_mesh_default_criteria_3<Triangulation> criteria(
      options.angle_bound_degrees, options.facet_size, options.facet_distance);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag());

  CGAL::Surface_mesh<GT::Point_3> sm;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, sm);
  if (sm.number_of_faces() == 0)
    throw NumericalError("synthetic mesher: the surface mesher produced no facets");
  SurfaceMesh converted;
  {
    std::vector<SurfaceMesh::Vertex_index> map(sm.number_of_vertices());
    for (const auto v : sm.vertices()) {
      const auto& p = sm.point(v);
      map[v.idx()] = converted.add_vertex(Point(p.x(), p.y(), p.z()));
    }
    for (const auto f : sm.faces()) {
      std::vector<SurfaceMesh::Vertex_index> corners;
      for (const auto v : sm.vertices_around_face(sm.halfedge(f))) corners.push_back(map[v.idx()]);
      converted.add_face(corners);
    }
  }
  TriMesh mesh = from_cgal_surface_mesh(converted, "synthetic");
  // Outward orientation (counter-clockwise seen from outside) is what the rest of the library expects.
  if (signed_volume(mesh) < 0) mesh.F.col(1).swap(mesh.F.col(2));
  return mesh;
}

TriMesh isotropic_remesh(const TriMesh& mesh, double target_edge_length, int iterations) {
  if (!(target_edge_length > 0))
    throw InvalidInputError("synthetic remesher: target edge length must be positive");
  SurfaceMesh sm = to_cgal_surface_mesh<Point>(mesh, "synthetic");
  namespace PMP = CGAL::Polygon_mesh_processing;
  PMP::isotropic_remeshing(faces(sm), target_edge_length, sm,
                           CGAL::parameters::number_of_iterations(static_cast<unsigned>(iterations)));
  return from_cgal_surface_mesh(sm, "synthetic");
}

std::vector<int> nearest_corner_of_closest_face(const TriMesh& surface, const Eigen::MatrixX3d& points,
                                                std::vector<double>* distances) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  const SurfaceMesh sm = to_cgal_surface_mesh<Point>(surface, "synthetic");
  Tree tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  std::vector<int> corners(static_cast<std::size_t>(points.rows()));
  if (distances) distances->assign(static_cast<std::size_t>(points.rows()), 0.0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Point query(points(i, 0), points(i, 1), points(i, 2));
    const auto [closest, face] = tree.closest_point_and_primitive(query);
    int best = -1;
    double best_distance = 0;
    for (const auto v : sm.vertices_around_face(sm.halfedge(face))) {
      const double d = CGAL::squared_distance(sm.point(v), closest);
      if (best < 0 || d < best_distance) {
        best = static_cast<int>(v.idx());
        best_distance = d;
      }
    }
    corners[static_cast<std::size_t>(i)] = best;
    if (distances)
      (*distances)[static_cast<std::size_t>(i)] = std::sqrt(CGAL::squared_distance(query, closest));
  }
  return corners;
}

}  // namespace pr::synthetic_detail
