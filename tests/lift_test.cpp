// Tests of src/lift: cameras, the z-buffer rasteriser, the normal lift and the .npy feature reader.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <Eigen/LU>

#include "core/errors.h"
#include "core/rng.h"
#include "lift/lift.h"
#include "lift/npy.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "test_meshes.h"

using namespace pr;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "test-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Vertices that receive a positive barycentric weight from some pixel of the raster.
std::set<int> seen_vertices(const TriMesh& mesh, const ViewRaster& raster) {
  std::set<int> seen;
  for (std::size_t p = 0; p < raster.face.size(); ++p)
    if (raster.face[p] >= 0)
      for (int k = 0; k < 3; ++k)
        if (raster.barycentric(static_cast<Eigen::Index>(p), k) > 0) seen.insert(mesh.F(raster.face[p], k));
  return seen;
}

TriMesh concatenated(const TriMesh& a, const TriMesh& b) {
  TriMesh out;
  out.V.resize(a.V.rows() + b.V.rows(), 3);
  out.V << a.V, b.V;
  out.F.resize(a.F.rows() + b.F.rows(), 3);
  out.F << a.F, (b.F.array() + a.num_vertices()).matrix();
  return out;
}

}  // namespace

TEST_CASE("lift cameras: 8 zig-zag views, orthonormal frames looking at the centre, framing the whole mesh") {
  TriMesh mesh = test::icosphere(2);
  mesh.V.col(0) *= 2.0;  // ellipsoid: radius 2 along x
  const auto cameras = lift_cameras(mesh, LiftOptions{});
  REQUIRE(cameras.size() == 8);
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const LiftCamera& c = cameras[k];
    CHECK((c.rotation * c.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(c.rotation.determinant() == doctest::Approx(1.0));
    CHECK(c.rotation(2, 1) == doctest::Approx(k % 2 == 0 ? 0.5 : -0.5));  // back·y = sin(±30°)
    CHECK(c.half_extent == doctest::Approx(2.0 * 1.05));
    const ViewRaster raster = rasterize(mesh, c);
    // The whole mesh is inside the frame: no covered pixel on the image border.
    for (int i = 0; i < c.resolution; ++i) {
      CHECK(raster.face[static_cast<std::size_t>(i)] == -1);
      CHECK(raster.face[static_cast<std::size_t>((c.resolution - 1) * c.resolution + i)] == -1);
    }
  }
  CHECK_THROWS_AS(lift_cameras(mesh, LiftOptions{0, 224, 30, 1.05}), InvalidInputError);
}

TEST_CASE("normal lift: per view, a sphere's lifted camera-space normal matches the analytic normal") {
  const TriMesh sphere = test::icosphere(3);
  const auto cameras = lift_cameras(sphere, LiftOptions{});
  for (std::size_t k = 0; k < cameras.size(); k += 3) {
    const ViewRaster raster = rasterize(sphere, cameras[k]);
    const Mat image = render_normals(sphere, cameras[k], raster);
    const Mat lifted = lift_pixel_features(sphere, {raster}, {image});
    const std::set<int> seen = seen_vertices(sphere, raster);
    // Roughly the front hemisphere is seen (the back half is occluded).
    CHECK(seen.size() > 0.40 * sphere.num_vertices());
    CHECK(seen.size() < 0.62 * sphere.num_vertices());
    double worst = 1, mean = 0;
    for (int v : seen) {
      const Eigen::Vector3d analytic = cameras[k].rotation * sphere.V.row(v).transpose().normalized();
      const Eigen::Vector3d got = lifted.row(v).transpose();
      const double agreement = got.normalized().dot(analytic);
      worst = std::min(worst, agreement);
      mean += agreement / static_cast<double>(seen.size());
      CHECK(got.z() > -0.1);  // seen surfaces face the camera (a wrong depth sign shows the back)
    }
    CHECK(mean > 0.999);
    CHECK(worst > 0.98);
  }
}

TEST_CASE(
    "normal lift: 8 views see nearly every vertex of a convex shape, and hidden geometry is never seen") {
  TriMesh ellipsoid = test::icosphere(3);
  ellipsoid.V.col(1) *= 1.5;
  LiftStats stats;
  const Mat lifted = lifted_normals(ellipsoid, LiftOptions{}, &stats);
  CHECK(lifted.rows() == ellipsoid.num_vertices());
  CHECK(lifted.cols() == 3);
  CHECK(stats.seen_vertices >= 0.99 * ellipsoid.num_vertices());
  CHECK(stats.seen_vertices + stats.neighbour_filled + stats.mean_filled == ellipsoid.num_vertices());

  // A small sphere inside a large one, listed after it (so a missing depth test would draw it on
  // top): none of its vertices is seen and, with no edge to a seen vertex, all get the seen mean.
  TriMesh inner = test::icosphere(2);
  inner.V *= 0.3;
  const TriMesh nested = concatenated(test::icosphere(3), inner);
  LiftStats nested_stats;
  const Mat nested_lift = lifted_normals(nested, LiftOptions{}, &nested_stats);
  CHECK(nested_stats.mean_filled == inner.num_vertices());
  CHECK(nested_stats.seen_vertices <= test::icosphere(3).num_vertices());
  const Eigen::RowVectorXd seen_mean =
      nested_lift.topRows(test::icosphere(3).num_vertices()).colwise().mean();
  CHECK((nested_lift.row(nested.num_vertices() - 1) - seen_mean).norm() < 0.05);
}

TEST_CASE("normal lift: deterministic, and a vertex permutation permutes the lifted features") {
  const TriMesh mesh = load_mesh(test::cgal_mesh("elk.off"));  // a real shape with self-occlusion
  const Mat first = lifted_normals(mesh, LiftOptions{});
  CHECK(first == lifted_normals(mesh, LiftOptions{}));
  Rng rng(7);
  const std::vector<int> perm = random_permutation(mesh.num_vertices(), rng);
  const Mat permuted = lifted_normals(test::permuted_mesh(mesh, perm), LiftOptions{});
  double worst = 0;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    worst = std::max(worst, (permuted.row(i) - first.row(perm[static_cast<std::size_t>(i)])).norm());
  CHECK(worst < 1e-12);
  // The lifted normal of a real scan is not constant (guards against a lift that returns the mean).
  CHECK((first.rowwise() - first.colwise().mean()).norm() >
        0.1 * std::sqrt(static_cast<double>(mesh.num_vertices())));
}

TEST_CASE("npy reader: round trip of float64 and float32, strict rejection naming the file") {
  const fs::path dir = scratch("lift-npy");
  Mat values(5, 3);
  values << 0.1, -2, 3e-7, 4, 5.5, -6, 7, 8, 9, 1e10, -1e-10, 0, 1, 2, 3;
  write_npy_matrix(dir / "f8.npy", values);
  CHECK(read_npy_matrix(dir / "f8.npy", 5) == values);
  write_npy_matrix(dir / "f4.npy", values, true);
  CHECK(read_npy_matrix(dir / "f4.npy") == values.cast<float>().cast<double>());
  // NumPy's own layout: 64-byte aligned header ending in a newline, C order.
  {
    std::ifstream in(dir / "f8.npy", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(bytes.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
    CHECK((bytes.size() - 5 * 3 * 8) % 64 == 0);
    CHECK(bytes[bytes.size() - 5 * 3 * 8 - 1] == '\n');
    CHECK(bytes.find("'shape': (5, 3)") != std::string::npos);
  }
  CHECK(external_feature_path("/data/faust_reg", "dinov2_small", "tr_reg_003") ==
        fs::path("/data/faust_reg/features/dinov2_small/tr_reg_003.npy"));

  const auto write_with_header = [&](const std::string& name, const std::string& dict,
                                     std::size_t data_bytes) {
    std::string header = dict;
    header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
    header.push_back('\n');
    std::string bytes("\x93NUMPY\x01\x00", 8);
    bytes.push_back(static_cast<char>(header.size()));
    bytes.push_back('\0');
    bytes += header + std::string(data_bytes, '\0');
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return dir / name;
  };
  const auto rejects = [](const fs::path& path, const std::string& reason, Eigen::Index rows = -1) {
    CHECK_THROWS_WITH_AS(read_npy_matrix(path, rows), doctest::Contains(path.filename().string().c_str()),
                         DatasetError);
    CHECK_THROWS_WITH_AS(read_npy_matrix(path, rows), doctest::Contains(reason.c_str()), DatasetError);
  };
  rejects(write_with_header("int.npy", "{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }", 16),
          "dtype");
  rejects(write_with_header("big.npy", "{'descr': '>f8', 'fortran_order': False, 'shape': (2, 2), }", 32),
          "dtype");
  rejects(write_with_header("fortran.npy", "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 2), }", 32),
          "fortran_order");
  rejects(write_with_header("rank1.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }", 32),
          "2-D");
  rejects(write_with_header("short.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }", 31),
          "bytes");
  rejects(dir / "f8.npy", "vertices", 6);  // 5 rows, the mesh has 6 vertices
  rejects(dir / "missing.npy", "cannot open");
  std::ofstream(dir / "text.npy") << "0.1 0.2\n";
  rejects(dir / "text.npy", "magic");
  Mat bad = values;
  bad(2, 1) = std::nan("");
  write_npy_matrix(dir / "nan.npy", bad);
  rejects(dir / "nan.npy", "non-finite");
}
