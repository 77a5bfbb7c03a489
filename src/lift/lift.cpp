#include "lift/lift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/errors.h"
#include "mesh/geometry.h"

namespace pr {
namespace {

void check_options(const LiftOptions& options) {
  if (options.views < 1)
    throw InvalidInputError("lift: views must be at least 1, got " + std::to_string(options.views));
  if (options.resolution < 8 || options.resolution > 4096)
    throw InvalidInputError("lift: resolution must be in 8..4096, got " + std::to_string(options.resolution));
  if (!(options.margin >= 1))
    throw InvalidInputError("lift: margin must be >= 1 so the whole mesh is framed");
  if (!(std::abs(options.elevation_degrees) < 90))
    throw InvalidInputError("lift: elevation must be in (-90, 90) degrees");
}

}  // namespace

int ViewRaster::covered_pixels() const {
  return static_cast<int>(std::count_if(face.begin(), face.end(), [](int f) { return f >= 0; }));
}

std::vector<LiftCamera> lift_cameras(const TriMesh& mesh, const LiftOptions& options) {
  check_options(options);
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0) throw InvalidInputError("lift: empty mesh");
  const Eigen::Vector3d centre = area_weighted_centroid(mesh).transpose();
  double radius = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    radius = std::max(radius, (mesh.V.row(v).transpose() - centre).norm());
  if (!(radius > 0)) throw InvalidInputError("lift: mesh has zero extent");
  const double pi = std::numbers::pi;
  const double elevation = options.elevation_degrees * pi / 180;
  const Eigen::Vector3d world_up(0, 1, 0);
  std::vector<LiftCamera> cameras;
  for (int k = 0; k < options.views; ++k) {
    const double azimuth = 2 * pi * (k + 0.5) / options.views;
    const double e = k % 2 == 0 ? elevation : -elevation;
    const Eigen::Vector3d back(std::cos(e) * std::sin(azimuth), std::sin(e), std::cos(e) * std::cos(azimuth));
    const Eigen::Vector3d right = world_up.cross(back).normalized();  // |elevation| < 90°: never parallel
    const Eigen::Vector3d up = back.cross(right);
    LiftCamera camera;
    camera.rotation.row(0) = right.transpose();
    camera.rotation.row(1) = up.transpose();
    camera.rotation.row(2) = back.transpose();
    camera.centre = centre;
    camera.half_extent = options.margin * radius;
    camera.resolution = options.resolution;
    cameras.push_back(camera);
  }
  return cameras;
}

ViewRaster rasterize(const TriMesh& mesh, const LiftCamera& camera) {
  const int n = camera.resolution;
  const auto pixels = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  ViewRaster raster;
  raster.resolution = n;
  raster.face.assign(pixels, -1);
  raster.depth.assign(pixels, -std::numeric_limits<double>::infinity());
  raster.barycentric = Mat::Zero(static_cast<Eigen::Index>(pixels), 3);
  // Screen coordinates in pixel units: x to the right, y downwards, pixel centres at integer + 1/2.
  Eigen::MatrixX3d screen(mesh.num_vertices(), 3);
  const double scale = 0.5 * n / camera.half_extent;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = camera.rotation * (mesh.V.row(v).transpose() - camera.centre);
    screen(v, 0) = (p.x() + camera.half_extent) * scale;
    screen(v, 1) = (camera.half_extent - p.y()) * scale;
    screen(v, 2) = p.z();
  }
  const auto edge = [](double ax, double ay, double bx, double by, double px, double py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const double ax = screen(a, 0), ay = screen(a, 1), bx = screen(b, 0), by = screen(b, 1);
    const double cx = screen(c, 0), cy = screen(c, 1);
    const double area = edge(ax, ay, bx, by, cx, cy);
    if (!(std::abs(area) > 1e-12)) continue;  // edge-on or degenerate: covers no pixel centre
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({ax, bx, cx}) - 0.5)));
    const int x1 = std::min(n - 1, static_cast<int>(std::floor(std::max({ax, bx, cx}) - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({ay, by, cy}) - 0.5)));
    const int y1 = std::min(n - 1, static_cast<int>(std::floor(std::max({ay, by, cy}) - 0.5)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        // Barycentrics by signed sub-areas; dividing by the signed area handles either winding.
        const double wa = edge(bx, by, cx, cy, px, py) / area;
        const double wb = edge(cx, cy, ax, ay, px, py) / area;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double z = wa * screen(a, 2) + wb * screen(b, 2) + wc * screen(c, 2);
        const auto p =
            static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x);
        if (!(z > raster.depth[p])) continue;  // strict: a tie keeps the lower face index
        raster.depth[p] = z;
        raster.face[p] = f;
        raster.barycentric.row(static_cast<Eigen::Index>(p)) << wa, wb, wc;
      }
  }
  return raster;
}

Eigen::MatrixX3d vertex_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                             c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d weighted = (b - a).cross(c - a);  // length = 2·area: area weighting
    for (int k = 0; k < 3; ++k) normals.row(mesh.F(f, k)) += weighted;
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0) normals.row(v) /= length;
  }
  return normals;
}

Mat render_normals(const TriMesh& mesh, const LiftCamera& camera, const ViewRaster& raster) {
  const Eigen::MatrixX3d normals = vertex_normals(mesh);
  Mat image = Mat::Zero(static_cast<Eigen::Index>(raster.face.size()), 3);
  for (std::size_t p = 0; p < raster.face.size(); ++p) {
    const int f = raster.face[p];
    if (f < 0) continue;
    const auto row = static_cast<Eigen::Index>(p);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) n += raster.barycentric(row, k) * normals.row(mesh.F(f, k)).transpose();
    const double length = n.norm();
    if (length > 0) image.row(row) = (camera.rotation * (n / length)).transpose();
  }
  return image;
}

Mat lift_pixel_features(const TriMesh& mesh, const std::vector<ViewRaster>& rasters,
                        const std::vector<Mat>& pixel_features, LiftStats* stats) {
  if (rasters.size() != pixel_features.size() || rasters.empty())
    throw InvalidInputError("lift: need one pixel-feature image per view, got " +
                            std::to_string(pixel_features.size()) + " for " + std::to_string(rasters.size()) +
                            " views");
  const Eigen::Index channels = pixel_features.front().cols();
  const int nv = mesh.num_vertices();
  Mat sum = Mat::Zero(nv, channels);
  Vec weight = Vec::Zero(nv);
  for (std::size_t k = 0; k < rasters.size(); ++k) {
    const ViewRaster& raster = rasters[k];
    const Mat& features = pixel_features[k];
    if (features.rows() != static_cast<Eigen::Index>(raster.face.size()) || features.cols() != channels)
      throw InvalidInputError("lift: view " + std::to_string(k) + " feature image is " +
                              std::to_string(features.rows()) + "×" + std::to_string(features.cols()) +
                              ", expected " + std::to_string(raster.face.size()) + "×" +
                              std::to_string(channels));
    for (std::size_t p = 0; p < raster.face.size(); ++p) {
      const int f = raster.face[p];
      if (f < 0) continue;
      const auto row = static_cast<Eigen::Index>(p);
      for (int c = 0; c < 3; ++c) {
        const double w = raster.barycentric(row, c);
        if (w <= 0) continue;
        const int v = mesh.F(f, c);
        sum.row(v) += w * features.row(row);
        weight(v) += w;
      }
    }
  }
  LiftStats local;
  std::vector<char> filled(static_cast<std::size_t>(nv), 0);
  Mat lifted = Mat::Zero(nv, channels);
  Eigen::RowVectorXd seen_mean = Eigen::RowVectorXd::Zero(channels);
  for (int v = 0; v < nv; ++v)
    if (weight(v) > 0) {
      lifted.row(v) = sum.row(v) / weight(v);
      filled[static_cast<std::size_t>(v)] = 1;
      seen_mean += lifted.row(v);
      ++local.seen_vertices;
    }
  if (local.seen_vertices == 0) throw InvalidInputError("lift: no vertex is visible in any view");
  seen_mean /= local.seen_vertices;

  // Neighbour rounds over the edge graph (values of the previous round only: order-independent).
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(nv));
  const Eigen::MatrixX2i edges = unique_edges(mesh);
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    neighbours[static_cast<std::size_t>(edges(e, 0))].push_back(edges(e, 1));
    neighbours[static_cast<std::size_t>(edges(e, 1))].push_back(edges(e, 0));
  }
  for (;;) {
    std::vector<std::pair<int, Eigen::RowVectorXd>> round;
    for (int v = 0; v < nv; ++v) {
      if (filled[static_cast<std::size_t>(v)]) continue;
      Eigen::RowVectorXd total = Eigen::RowVectorXd::Zero(channels);
      int count = 0;
      for (int u : neighbours[static_cast<std::size_t>(v)])
        if (filled[static_cast<std::size_t>(u)]) {
          total += lifted.row(u);
          ++count;
        }
      if (count > 0) round.emplace_back(v, total / count);
    }
    if (round.empty()) break;
    for (const auto& [v, value] : round) {
      lifted.row(v) = value;
      filled[static_cast<std::size_t>(v)] = 1;
    }
    local.neighbour_filled += static_cast<int>(round.size());
  }
  for (int v = 0; v < nv; ++v)
    if (!filled[static_cast<std::size_t>(v)]) {
      lifted.row(v) = seen_mean;
      ++local.mean_filled;
    }
  if (stats) *stats = local;
  return lifted;
}

Mat lifted_normals(const TriMesh& mesh, const LiftOptions& options, LiftStats* stats) {
  std::vector<ViewRaster> rasters;
  std::vector<Mat> images;
  for (const LiftCamera& camera : lift_cameras(mesh, options)) {
    rasters.push_back(rasterize(mesh, camera));
    images.push_back(render_normals(mesh, camera, rasters.back()));
  }
  return lift_pixel_features(mesh, rasters, images, stats);
}

}  // namespace pr
