#include <doctest/doctest.h>

#include <unistd.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include "core/errors.h"
#include "core/parallel.h"

#include "mesh/cgal.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "mesh/openmesh.h"
#include "mesh/validate.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using pr::MeshError;
using pr::TriMesh;

namespace {

// A per-process folder for the files the tests write, removed when the test binary exits.
struct ScratchDir {
  fs::path path = fs::path(PR_BINARY_DIR) / ("mesh_test_tmp_" + std::to_string(::getpid()));
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

fs::path scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

fs::path write_text(const std::string& name, const std::string& contents) {
  const fs::path path = scratch_dir() / name;
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

bool bitwise_equal(const TriMesh& a, const TriMesh& b) {
  return a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() &&
         std::memcmp(a.V.data(), b.V.data(), sizeof(double) * static_cast<std::size_t>(a.V.size())) == 0 &&
         std::memcmp(a.F.data(), b.F.data(), sizeof(int) * static_cast<std::size_t>(a.F.size())) == 0;
}

// Expects load_mesh(path) to throw a MeshError naming the file and containing `reason`.
void require_rejected(const fs::path& path, const std::string& reason,
                      const pr::ValidationOptions& options = {}) {
  try {
    pr::load_mesh(path, options);
    FAIL("accepted " << path.string() << ", expected: " << reason);
  } catch (const MeshError& error) {
    const std::string message = error.what();
    CHECK_MESSAGE(message.find(path.string()) != std::string::npos, message);
    CHECK_MESSAGE(message.find(reason) != std::string::npos, message);
    CHECK_MESSAGE(message.find('\n') == std::string::npos, message);
  }
}

// A regular tetrahedron scaled by `scale` and shifted by `offset` along x, outward-oriented.
std::string tetra_vertices(double scale, double offset) {
  std::string s;
  const double p[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (const auto& v : p)
    s += std::to_string(scale * v[0] + offset) + " " + std::to_string(scale * v[1]) + " " +
         std::to_string(scale * v[2]) + "\n";
  return s;
}
std::string tetra_faces(int base) {
  std::string s;
  const int f[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (const auto& t : f)
    s += "3 " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " +
         std::to_string(base + t[2]) + "\n";
  return s;
}

// Unit cube with coordinates that a float cannot hold (0.1), as six quads.
const double kCube[8][3] = {{0.1, 0.1, 0.1}, {1.1, 0.1, 0.1}, {1.1, 1.1, 0.1}, {0.1, 1.1, 0.1},
                            {0.1, 0.1, 1.1}, {1.1, 0.1, 1.1}, {1.1, 1.1, 1.1}, {0.1, 1.1, 1.1}};
const int kCubeQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                              {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

}  // namespace

TEST_CASE("write_off then read_mesh is bitwise exact, and mesh_hash survives it") {
  TriMesh mesh = pr::test::icosphere(2);
  mesh.V *= 1.0 / 3.0;  // not representable in float: catches a float-precision reader
  mesh.V.col(0).array() += 1e-9;
  const fs::path path = scratch_dir() / "roundtrip.off";
  pr::write_off(path, mesh);
  const TriMesh back = pr::read_mesh(path);
  CHECK(bitwise_equal(mesh, back));
  CHECK(pr::mesh_hash(mesh) == pr::mesh_hash(back));

  TriMesh nudged = back;
  nudged.V(17, 1) = std::nextafter(nudged.V(17, 1), 2.0);
  CHECK(pr::mesh_hash(nudged) != pr::mesh_hash(back));
  TriMesh flipped = back;
  std::swap(flipped.F(3, 1), flipped.F(3, 2));
  CHECK(pr::mesh_hash(flipped) != pr::mesh_hash(back));
}

TEST_CASE("OFF, PLY and OBJ of the same quad cube read identically, fan-triangulated, in double") {
  std::string off = "OFF\n8 6 0\n", ply, obj = "# cube\n";
  ply =
      "ply\nformat ascii 1.0\ncomment test\nelement vertex 8\nproperty double x\nproperty double y\n"
      "property double z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : kCube) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g", v[0], v[1], v[2]);
    off += std::string(buffer) + "\n";
    ply += std::string(buffer) + "\n";
    obj += "v " + std::string(buffer) + "\n";
  }
  for (int f = 0; f < 6; ++f) {
    const int* q = kCubeQuads[f];
    const std::string quad = std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
                             " " + std::to_string(q[3]);
    off += "4 " + quad + "\n";
    ply += "4 " + quad + "\n";
    // OBJ is 1-based; the last face uses relative (negative) indices and v/vt/vn syntax.
    if (f < 5)
      obj += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + "//1 " +
             std::to_string(q[2] + 1) + " " + std::to_string(q[3] + 1) + "\n";
    else
      obj += "f " + std::to_string(q[0] - 8) + " " + std::to_string(q[1] - 8) + " " +
             std::to_string(q[2] - 8) + " " + std::to_string(q[3] - 8) + "\n";
  }
  const TriMesh from_off = pr::read_mesh(write_text("cube.off", off));
  const TriMesh from_ply = pr::read_mesh(write_text("cube.ply", ply));
  const TriMesh from_obj = pr::read_mesh(write_text("cube.obj", obj));
  REQUIRE(from_off.num_vertices() == 8);
  REQUIRE(from_off.num_faces() == 12);
  for (int v = 0; v < 8; ++v)
    for (int c = 0; c < 3; ++c) CHECK(from_off.V(v, c) == kCube[v][c]);  // exact double, not float
  for (int f = 0; f < 6; ++f) {
    const int* q = kCubeQuads[f];
    CHECK(from_off.F.row(2 * f) == Eigen::RowVector3i(q[0], q[1], q[2]));
    CHECK(from_off.F.row(2 * f + 1) == Eigen::RowVector3i(q[0], q[2], q[3]));
  }
  CHECK(bitwise_equal(from_off, from_ply));

  // Binary little-endian PLY with double coordinates and an extra float property per vertex.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float quality\n"
      "property double x\nproperty double y\nproperty double z\nelement face 6\n"
      "property list uchar int vertex_indices\nend_header\n";
  auto append = [&binary](const auto& value) {  // this test machine is little-endian (x86-64)
    char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    binary.append(bytes, sizeof value);
  };
  for (const auto& v : kCube) {
    append(0.5f);
    for (int c = 0; c < 3; ++c) append(v[c]);
  }
  for (const auto& q : kCubeQuads) {
    append(static_cast<unsigned char>(4));
    for (int c = 0; c < 4; ++c) append(q[c]);
  }
  CHECK(bitwise_equal(from_off, pr::read_mesh(write_text("cube_binary.ply", binary))));
  CHECK(bitwise_equal(from_off, from_obj));
  TriMesh validated = from_obj;
  const pr::ValidationReport report = pr::validate_mesh(validated, "cube.obj");
  CHECK(report.warnings.empty());
  CHECK(bitwise_equal(validated, from_obj));
  CHECK(pr::surface_area(validated) == doctest::Approx(6.0).epsilon(1e-12));
}

TEST_CASE("real CGAL demo meshes load and validate") {
  struct Expected {
    const char* name;
    int vertices, faces;
  };
  for (const Expected& e : {Expected{"bunny00.off", 37706, 75408}, Expected{"elephant.off", 2775, 5558},
                            Expected{"camel.off", 9770, 19536}, Expected{"man.off", 17495, 34986}}) {
    const fs::path path = pr::test::cgal_mesh(e.name);
    pr::ValidationReport report;
    const TriMesh mesh = pr::load_mesh(path, {.components = pr::ComponentPolicy::refuse}, &report);
    CHECK(mesh.num_vertices() == e.vertices);
    CHECK(mesh.num_faces() == e.faces);
    CHECK(report.component_count == 1);
    CHECK(report.warnings.empty());
    CHECK(mesh.V.allFinite());
  }

  // An open mesh (boundary loops) is accepted unchanged: boundaries are not defects.
  const fs::path holes = pr::test::cgal_mesh("elephant-with-holes.off");
  {
    const TriMesh raw = pr::read_mesh(holes);
    pr::ValidationReport report;
    const TriMesh mesh = pr::load_mesh(holes, {}, &report);
    CHECK(bitwise_equal(raw, mesh));
    CHECK(report.warnings.empty());
  }

  // Real defects in the demo data: a zero-area face, a pinched vertex, an unused vertex.
  require_rejected(pr::test::cgal_mesh("mpi.off"), "face 74 is degenerate");
  require_rejected(pr::test::cgal_mesh("polygon_mesh.off"), "non-manifold vertex 4113");
  {
    pr::ValidationReport report;
    const TriMesh mesh = pr::load_mesh(pr::test::cgal_mesh("cube-ouvert.off"), {}, &report);
    CHECK(report.removed_unreferenced_vertices == 1);
    CHECK(mesh.num_vertices() == pr::read_mesh(pr::test::cgal_mesh("cube-ouvert.off")).num_vertices() - 1);
  }
}

TEST_CASE("blobby_3cc.off: three components, refused or reduced to the largest by area") {
  const fs::path path = pr::test::cgal_mesh("blobby_3cc.off");
  require_rejected(path, "3 connected components", {.components = pr::ComponentPolicy::refuse});

  const TriMesh raw = pr::read_mesh(path);
  int count = 0;
  const std::vector<int> component = pr::connected_components(raw, &count);
  REQUIRE(count == 3);
  std::vector<double> area(3, 0.0);
  std::vector<int> vertices(3, 0), faces(3, 0);
  const Eigen::VectorXd face_area = pr::face_areas(raw);
  for (int f = 0; f < raw.num_faces(); ++f) {
    area[static_cast<std::size_t>(component[static_cast<std::size_t>(raw.F(f, 0))])] += face_area(f);
    ++faces[static_cast<std::size_t>(component[static_cast<std::size_t>(raw.F(f, 0))])];
  }
  for (int c : component) ++vertices[static_cast<std::size_t>(c)];
  const auto largest = static_cast<std::size_t>(std::max_element(area.begin(), area.end()) - area.begin());

  pr::ValidationReport report;
  const TriMesh mesh = pr::load_mesh(path, {.components = pr::ComponentPolicy::keep_largest}, &report);
  CHECK(report.component_count == 3);
  CHECK(mesh.num_vertices() == vertices[largest]);
  CHECK(mesh.num_faces() == faces[largest]);
  CHECK(report.removed_component_vertices == raw.num_vertices() - vertices[largest]);
  CHECK(report.removed_component_faces == raw.num_faces() - faces[largest]);
  CHECK(pr::surface_area(mesh) == doctest::Approx(area[largest]).epsilon(1e-12));
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].find(path.string()) == 0);
  int kept_count = 0;
  pr::connected_components(mesh, &kept_count);
  CHECK(kept_count == 1);
}

TEST_CASE("bad inputs are rejected with the file name and a specific reason") {
  const std::string tetra = tetra_vertices(1, 0);
  require_rejected(write_text("nan.off", "OFF\n4 4 0\n1 1 1\nnan 0 0\n-1 1 -1\n-1 -1 1\n" + tetra_faces(0)),
                   "vertex 1 has a non-finite coordinate");
  require_rejected(
      write_text("inf.obj",
                 "v 1 1 1\nv 1 -1 -1\nv -1 inf -1\nv -1 -1 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n"),
      "vertex 2 has a non-finite coordinate");
  require_rejected(write_text("range.off", "OFF\n4 4 0\n" + tetra + "3 0 1 2\n3 0 3 1\n3 0 2 7\n3 1 3 2\n"),
                   "face 2 has vertex index 7 out of range [0, 4)");
  require_rejected(write_text("repeat.off", "OFF\n4 4 0\n" + tetra + "3 0 1 2\n3 0 3 3\n3 0 2 3\n3 1 3 2\n"),
                   "face 1 repeats vertex 3");
  require_rejected(write_text("repeat.obj", "v 1 1 1\nv 1 -1 -1\nv -1 1 -1\nv -1 -1 1\nf 1 2 3\nf 1 4 4 2\n"),
                   "face 1 repeats vertex 3");
  require_rejected(write_text("duplicate.off", "OFF\n4 5 0\n" + tetra + tetra_faces(0) + "3 2 1 0\n"),
                   "faces 0 and 4 are duplicates");
  // Vertex 4 lies on the segment 0-1: face (0, 1, 4) has zero area but is otherwise valid.
  require_rejected(
      write_text("zero_area.off", "OFF\n5 5 0\n" + tetra + "1 0 0\n" + tetra_faces(0) + "3 0 4 1\n"),
      "face 4 is degenerate");
  // Edge (0, 1) carries three triangles with apexes 2, 3, 4.
  require_rejected(
      write_text("fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"),
      "non-manifold edge (0, 1) shared by 3 faces");
  // Two closed cones (tetrahedra) touching at their shared apex, vertex 0.
  require_rejected(write_text("pinch.off",
                              "OFF\n7 8 0\n0 0 0\n1 0 -1\n-1 1 -1\n-1 -1 -1\n1 0 1\n-1 1 1\n-1 -1 1\n"
                              "3 0 1 2\n3 0 2 3\n3 0 3 1\n3 1 3 2\n"
                              "3 0 5 4\n3 0 6 5\n3 0 4 6\n3 4 5 6\n"),
                   "non-manifold vertex 0: its faces form 2 separate fans");
  require_rejected(write_text("empty.off", ""), "file is empty");
  require_rejected(write_text("no_faces.off", "OFF\n4 0 0\n" + tetra), "no faces");
  require_rejected(scratch_dir() / "does_not_exist.off", "file not found");
  require_rejected(write_text("mesh.stl", "solid x\nendsolid x\n"), "unsupported file extension '.stl'");
  require_rejected(write_text("garbage.off", "this is not a mesh\n"), "expected an OFF header, got 'this'");
  // OpenMesh's OFF reader would report success with garbage faces here.
  require_rejected(write_text("comment.off", "OFF\n4 4 0\n# vertices\n" + tetra + tetra_faces(0)), "comment");
  require_rejected(
      write_text("bad_number.off", "OFF\n4 4 0\n1 1 1\n1 -1 x\n-1 1 -1\n-1 -1 1\n" + tetra_faces(0)),
      "cannot parse coordinate 'x' of vertex 1");
  require_rejected(write_text("counts_on_header.off", "OFF 4 4 0\n" + tetra + tetra_faces(0)),
                   "counts on the header line");
  require_rejected(write_text("huge_count.off", "OFF\n4 2000000000 0\n" + tetra + tetra_faces(0)),
                   "declares 2000000000 faces, more than its remaining");
  require_rejected(write_text("short.off", "OFF\n4 4 0\n" + tetra + "3 0 1 2\n"),
                   "unexpected end of file, expected the corner count of face 1");
  // Counts are bounded by the file's size before OpenMesh sees them (it would allocate what they say):
  // the first is a libFuzzer finding, 15 bytes that made OpenMesh ask for 1 GiB.
  require_rejected(write_text("fuzz_oom.off", std::string("OFFFOl\0\0\0\0\0\0\0OF", 15)),
                   "expected the vertex count");
  require_rejected(write_text("huge_corners.off", "OFF\n4 1 0\n" + tetra + "1000000 0 1 2\n"),
                   "declares 1000000 corners in face 0, more than its remaining");
  require_rejected(write_text("binary.off", std::string("OFF BINARY\n\x04\0\0\0", 15)),
                   "binary OFF is not supported");
  const std::string ply_header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\n";
  require_rejected(write_text("huge_count.ply",
                              "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\n"
                              "property float x\nelement face 0\n"
                              "property list uchar int vertex_indices\nend_header\n"),
                   "declares 100000000 element records, more than its remaining 0 bytes");
  require_rejected(
      write_text("int_list.ply", ply_header + "property list int int vertex_indices\nend_header\n"),
      "list property with a 'int' length");
  require_rejected(write_text("no_end.ply", ply_header), "no end_header line");
  // libFuzzer findings: OpenMesh hangs on this PLY header and crashes on a face before its vertices.
  require_rejected(
      write_text("typo.ply", "ply\nformat ascii 1.0\nroperty float x\nelement face 1\nend_header\n"),
      "line 3: unexpected 'roperty' in the PLY header");
  require_rejected(write_text("face_first.obj", "f 1 3 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"),
                   "line 1: face 0 has an invalid vertex reference '1'");

  TriMesh empty;
  CHECK_THROWS_AS(pr::validate_mesh(empty, "memory"), MeshError);
}

TEST_CASE("unreferenced vertices are removed and face indices remapped") {
  // Vertex 2 of the file is unused; the tetrahedron uses 0, 1, 3, 4.
  const std::string off =
      "OFF\n5 4 0\n1 1 1\n1 -1 -1\n9 9 9\n-1 1 -1\n-1 -1 1\n3 0 1 3\n3 0 4 1\n3 0 3 4\n3 1 4 3\n";
  const fs::path path = write_text("unreferenced.off", off);
  const TriMesh raw = pr::read_mesh(path);
  pr::ValidationReport report;
  const TriMesh mesh = pr::load_mesh(path, {}, &report);
  CHECK(report.removed_unreferenced_vertices == 1);
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].find(path.string() + ": removed 1 unreferenced") == 0);
  REQUIRE(mesh.num_vertices() == 4);
  REQUIRE(mesh.num_faces() == 4);
  CHECK(mesh.F.maxCoeff() == 3);
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) CHECK(mesh.V.row(mesh.F(f, c)) == raw.V.row(raw.F(f, c)));
  CHECK(mesh.V.row(2) == Eigen::RowVector3d(-1, 1, -1));        // order of the kept vertices preserved
  CHECK(report.kept_vertices == std::vector<int>{0, 1, 3, 4});  // the row map back to the file
}

TEST_CASE("keep_largest keeps the component with the largest area, ties to the lower id") {
  // Component 0: small tetrahedron; component 1: one three times larger.
  const std::string two =
      "OFF\n8 8 0\n" + tetra_vertices(1, 0) + tetra_vertices(3, 10) + tetra_faces(0) + tetra_faces(4);
  const fs::path path = write_text("two_parts.off", two);
  pr::ValidationReport report;
  const TriMesh mesh = pr::load_mesh(path, {.components = pr::ComponentPolicy::keep_largest}, &report);
  CHECK(report.component_count == 2);
  CHECK(report.removed_component_vertices == 4);
  CHECK(report.removed_component_faces == 4);
  REQUIRE(mesh.num_vertices() == 4);
  CHECK(mesh.V(0, 0) == doctest::Approx(13.0));  // first vertex of the large tetrahedron
  CHECK(pr::surface_area(mesh) == doctest::Approx(9 * 8 * std::sqrt(3.0)));
  CHECK(report.kept_vertices == std::vector<int>{4, 5, 6, 7});
  require_rejected(path, "2 connected components", {.components = pr::ComponentPolicy::refuse});

  const std::string tie =
      "OFF\n8 8 0\n" + tetra_vertices(2, 10) + tetra_vertices(2, 0) + tetra_faces(0) + tetra_faces(4);
  const TriMesh tied =
      pr::load_mesh(write_text("tie.off", tie), {.components = pr::ComponentPolicy::keep_largest});
  REQUIRE(tied.num_vertices() == 4);
  CHECK(tied.V(0, 0) == doctest::Approx(12.0));  // component 0 (listed first) wins the tie
}

TEST_CASE("kept_vertices maps the cleaned mesh to the file through both removals") {
  // Vertex 0 unreferenced, then a small and a large tetrahedron: the large one's file vertices 5..8 remain.
  const std::string text =
      "OFF\n9 8 0\n7 7 7\n" + tetra_vertices(1, 0) + tetra_vertices(3, 10) + tetra_faces(1) + tetra_faces(5);
  const fs::path path = write_text("unreferenced_two_parts.off", text);
  const TriMesh raw = pr::read_mesh(path);
  pr::ValidationReport report;
  const TriMesh mesh = pr::load_mesh(path, {.components = pr::ComponentPolicy::keep_largest}, &report);
  REQUIRE(mesh.num_vertices() == 4);
  CHECK(report.kept_vertices == std::vector<int>{5, 6, 7, 8});
  for (int v = 0; v < 4; ++v)
    CHECK(mesh.V.row(v) == raw.V.row(report.kept_vertices[static_cast<std::size_t>(v)]));
}

TEST_CASE("a grid with a boundary passes validation unchanged") {
  TriMesh mesh = pr::test::grid(4, 3);
  const TriMesh before = mesh;
  const pr::ValidationReport report = pr::validate_mesh(mesh, "grid");
  CHECK(report.warnings.empty());
  CHECK(report.kept_vertices.size() == static_cast<std::size_t>(before.num_vertices()));
  CHECK(report.kept_vertices.back() == before.num_vertices() - 1);
  CHECK(bitwise_equal(mesh, before));
}

TEST_CASE("center_and_normalize_area gives unit area and zero area-weighted centroid") {
  TriMesh mesh = pr::test::icosphere(2);
  mesh.V.col(0) *= 3.0;  // anisotropic, so the centroid is a real computation
  mesh.V.rowwise() += Eigen::RowVector3d(5, -2, 7);
  pr::center_and_normalize_area(mesh);
  CHECK(pr::surface_area(mesh) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(pr::area_weighted_centroid(mesh).norm() < 1e-12);
}

TEST_CASE("concurrent reads give the same meshes as serial reads") {
  const fs::path path = pr::test::cgal_mesh("elephant.off");
  const TriMesh serial = pr::read_mesh(path);
  std::vector<TriMesh> parallel(8);
  pr::set_thread_count(2);
  pr::parallel_for(parallel.size(), [&](std::size_t i) { parallel[i] = pr::read_mesh(path); });
  pr::set_thread_count(0);
  for (const TriMesh& mesh : parallel) CHECK(bitwise_equal(mesh, serial));
}

TEST_CASE("to_openmesh then from_openmesh gives the same mesh: vertex order, faces and their corner order") {
  // A closed sphere and a grid with a boundary, whose faces start at varied corners.
  TriMesh grid = pr::test::grid(5, 4);
  for (int f = 0; f < grid.num_faces(); f += 3) {
    const Eigen::RowVector3i face = grid.F.row(f);
    grid.F.row(f) << face(1), face(2), face(0);  // same orientation, another first corner
  }
  for (const TriMesh& mesh : {pr::test::icosphere(2), grid}) {
    const pr::OpenMeshTriMesh om = pr::to_openmesh(mesh, "round trip");
    CHECK(om.n_vertices() == static_cast<std::size_t>(mesh.num_vertices()));
    CHECK(om.n_faces() == static_cast<std::size_t>(mesh.num_faces()));
    const TriMesh back = pr::from_openmesh(om);
    CHECK(back.V == mesh.V);  // bitwise: double-precision points
    CHECK(back.F == mesh.F);
  }
  // A face OpenMesh refuses names the caller and the face.
  TriMesh bad = pr::test::grid(2, 2);
  bad.F.conservativeResize(bad.num_faces() + 1, 3);
  bad.F.row(bad.num_faces() - 1) = bad.F.row(0);  // the same face twice: a non-manifold edge
  CHECK_THROWS_WITH_AS(pr::to_openmesh(bad, "unit test"),
                       "unit test: OpenMesh refused face 8 (non-manifold input)", MeshError);
}

TEST_CASE(
    "to_cgal_surface_mesh then from_cgal_surface_mesh gives the same mesh, in both kernels the library "
    "uses") {
  using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Cartesian = CGAL::Simple_cartesian<double>;
  TriMesh grid = pr::test::grid(5, 4);
  for (int f = 0; f < grid.num_faces(); f += 3) {
    const Eigen::RowVector3i face = grid.F.row(f);
    grid.F.row(f) << face(1), face(2), face(0);  // same orientation, another first corner
  }
  const TriMesh scanned = pr::read_mesh(pr::test::cgal_mesh("elephant.off"));
  for (const TriMesh& mesh : {pr::test::icosphere(2), grid, scanned}) {
    const auto sm = pr::to_cgal_surface_mesh<Epick::Point_3>(mesh, "round trip");
    CHECK(sm.number_of_vertices() == static_cast<std::size_t>(mesh.num_vertices()));
    CHECK(sm.number_of_faces() == static_cast<std::size_t>(mesh.num_faces()));
    const TriMesh back = pr::from_cgal_surface_mesh(sm, "round trip");
    CHECK(back.V == mesh.V);  // bitwise: double-precision points
    CHECK(back.F == mesh.F);
    const TriMesh cartesian = pr::from_cgal_surface_mesh(
        pr::to_cgal_surface_mesh<Cartesian::Point_3>(mesh, "round trip"), "round trip");
    CHECK(cartesian.V == mesh.V);
    CHECK(cartesian.F == mesh.F);
  }
  // Removed elements are collected first: indices stay dense (CGAL moves the last vertex into the hole).
  const TriMesh strip = pr::test::grid(2, 1);  // faces (0 1 4) (0 4 3) (1 2 5) (1 5 4)
  auto sm = pr::to_cgal_surface_mesh<Epick::Point_3>(strip, "round trip");
  using SurfaceMesh = std::decay_t<decltype(sm)>;
  CGAL::Euler::remove_face(sm.halfedge(SurfaceMesh::Face_index(2)), sm);  // and vertex 2, left isolated
  REQUIRE(sm.has_garbage());
  const TriMesh collected = pr::from_cgal_surface_mesh(sm, "round trip");
  REQUIRE(collected.num_vertices() == 5);
  CHECK(collected.num_faces() == 3);
  const std::vector<int> kept = {0, 1, 5, 3, 4};
  for (int v = 0; v < 5; ++v) CHECK(collected.V.row(v) == strip.V.row(kept[static_cast<std::size_t>(v)]));
  CHECK(collected.F.row(0) == Eigen::RowVector3i(0, 1, 4));
  CHECK(collected.F.row(2) == Eigen::RowVector3i(1, 2, 4));  // (1 5 4), vertex 5 now 2
  // A face Surface_mesh refuses, or one outside the vertices, names the caller and the face.
  TriMesh bad = pr::test::grid(2, 2);
  bad.F.conservativeResize(bad.num_faces() + 1, 3);
  bad.F.row(bad.num_faces() - 1) = bad.F.row(0);  // the same face twice: a non-manifold edge
  CHECK_THROWS_WITH_AS(
      pr::to_cgal_surface_mesh<Epick::Point_3>(bad, "unit test"),
      "unit test: CGAL Surface_mesh rejects face 8 (non-manifold or inconsistently oriented)", MeshError);
  bad.F(bad.num_faces() - 1, 2) = 9;
  CHECK_THROWS_WITH_AS(pr::to_cgal_surface_mesh<Epick::Point_3>(bad, "unit test"),
                       "unit test: face 8 references vertex 9 outside the mesh", MeshError);
}
