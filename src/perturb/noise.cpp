// Noise: Gaussian displacement along PCL-estimated vertex normals.
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/features/impl/normal_3d.hpp>  // header-only use: no pcl_features (which pulls VTK at configure time)

#include <cmath>

#include "core/errors.h"
#include "core/rng.h"
#include "perturb/perturb.h"

namespace pr {

Eigen::MatrixX3d noise_normals(const TriMesh& mesh, const PerturbationOptions& options) {
  const Eigen::MatrixX3d mesh_normals = area_weighted_vertex_normals(mesh);
  if (options.noise_normals == NoiseNormals::mesh_area_weighted) return mesh_normals;
  const int n = mesh.num_vertices();
  if (options.noise_normal_neighbours < 3 || options.noise_normal_neighbours > n)
    throw InvalidInputError("noise: normal_neighbours " + std::to_string(options.noise_normal_neighbours) +
                            " must be in [3, #vertices = " + std::to_string(n) + "]");

  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v)
    (*cloud)[static_cast<std::size_t>(v)] = pcl::PointXYZ(
        static_cast<float>(mesh.V(v, 0)), static_cast<float>(mesh.V(v, 1)), static_cast<float>(mesh.V(v, 2)));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal>
      estimator;  // serial (not the OMP variant): thread-count independent
  estimator.setInputCloud(cloud);
  estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimator.setKSearch(options.noise_normal_neighbours);
  pcl::PointCloud<pcl::Normal> pcl_normals;
  estimator.compute(pcl_normals);

  Eigen::MatrixX3d normals(n, 3);
  for (int v = 0; v < n; ++v) {
    const auto& p = pcl_normals[static_cast<std::size_t>(v)];
    Eigen::RowVector3d normal(p.normal_x, p.normal_y, p.normal_z);
    const double length = normal.norm();
    if (!std::isfinite(length) || length == 0.0) {  // PCL gives NaN for a degenerate neighbourhood
      normals.row(v) = mesh_normals.row(v);
      continue;
    }
    normal /= length;
    // A PCA normal has no sign; take the one agreeing with the surface orientation.
    if (normal.dot(mesh_normals.row(v)) < 0.0) normal = -normal;
    normals.row(v) = normal;
  }
  return normals;
}

TriMesh displace_along_normals(const TriMesh& mesh, double sigma, std::uint64_t seed,
                               const PerturbationOptions& options) {
  const Eigen::MatrixX3d normals = noise_normals(mesh, options);
  Rng rng(seed);
  TriMesh out = mesh;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    out.V.row(v) += sigma * rng.normal() * normals.row(v);  // vertex order
  return out;
}

}  // namespace pr
