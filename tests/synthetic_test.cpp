// The built-in synthetic benchmark: determinism, mesh validity, shared topology, ground truth.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/fs.h"
#include "core/parallel.h"
#include "data/manifest.h"
#include "data/synthetic.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "mesh/validate.h"

namespace fs = std::filesystem;

namespace {

pr::SyntheticOptions small_options() {
  pr::SyntheticOptions options;
  options.faust_subjects = 2;
  options.faust_poses = 2;
  options.tosca_shapes = 11;          // one shape per class
  options.target_edge_length = 0.04;  // a few hundred vertices per shape keeps the test fast
  options.write_posed_templates = true;
  return options;
}

fs::path fresh_dir(const std::string& name) {
  // Per process: ctest runs each test case as its own process, possibly concurrently.
  const fs::path dir =
      fs::temp_directory_path() / ("pr_synthetic_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Generated {
  fs::path root;
  pr::SyntheticSummary faust, tosca;
};

// Generated once per process and shared between the test cases.
const Generated& generated(int copy) {
  static Generated copies[2];
  static bool done[2] = {false, false};
  if (!done[copy]) {
    Generated& g = copies[copy];
    g.root = fresh_dir("copy" + std::to_string(copy));
    pr::set_thread_count(copy + 1);  // 1 vs. 2 threads: the output must not depend on it
    pr::ensure_synthetic_view(g.root, "synth_faust_reg", small_options(), &g.faust);
    pr::ensure_synthetic_view(g.root, "synth_tosca", small_options(), &g.tosca);
    pr::set_thread_count(0);
    done[copy] = true;
  }
  return copies[copy];
}

int boundary_edge_count(const pr::TriMesh& mesh) {
  std::map<std::pair<int, int>, int> count;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  int boundary = 0;
  for (const auto& entry : count) boundary += entry.second == 1;
  return boundary;
}

void check_mesh(const fs::path& path) {
  pr::TriMesh mesh = pr::read_mesh(path);
  const int vertices = mesh.num_vertices();
  pr::ValidationOptions options;
  options.components = pr::ComponentPolicy::refuse;
  const pr::ValidationReport report = pr::validate_mesh(mesh, path.string(), options);
  CHECK(report.component_count == 1);
  CHECK(mesh.num_vertices() == vertices);
  CHECK(boundary_edge_count(mesh) == 0);
  CHECK(pr::surface_area(mesh) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(pr::area_weighted_centroid(mesh).norm() < 1e-9);
}

}  // namespace

TEST_CASE("synthetic generation is byte-identical across runs and thread counts") {
  const Generated& a = generated(0);
  const Generated& b = generated(1);
  int compared = 0;
  for (const auto& item : fs::recursive_directory_iterator(a.root)) {
    if (!item.is_regular_file()) continue;
    const fs::path relative = fs::relative(item.path(), a.root);
    REQUIRE(fs::exists(b.root / relative));
    CHECK_MESSAGE(pr::read_file(item.path()) == pr::read_file(b.root / relative), relative.string());
    ++compared;
  }
  CHECK(compared > 3 * (4 + 11));  // meshes, gt and side files of both views, manifests, stamps
}

TEST_CASE("synthetic cache: a matching stamp reuses the folder, a missing stamp regenerates") {
  const fs::path root = fresh_dir("cache");
  pr::SyntheticOptions options = small_options();
  options.tosca_shapes = 2;
  const fs::path manifest = pr::ensure_synthetic_view(root, "synth_tosca", options);
  const auto written = fs::last_write_time(manifest);
  pr::SyntheticSummary summary;
  pr::ensure_synthetic_view(root, "synth_tosca", options, &summary);
  CHECK(fs::last_write_time(manifest) == written);
  CHECK(summary.shapes == 2);
  // A partial folder (no stamp) must not be trusted.
  fs::remove(root / "synth_tosca" / ".complete");
  fs::remove(root / "synth_tosca" / pr::read_manifest(manifest).shapes[0].file);
  pr::ensure_synthetic_view(root, "synth_tosca", options);
  const pr::Manifest regenerated = pr::read_manifest(manifest);
  CHECK(fs::exists(regenerated.mesh_path(regenerated.shapes[0])));
  CHECK_THROWS_AS(pr::ensure_synthetic_view(root, "synth_nope", options), pr::UnknownNameError);
}

TEST_CASE("synth_faust_reg: shared topology, subject labels, identity correspondence") {
  const Generated& g = generated(0);
  const fs::path manifest_path = g.root / "synth_faust_reg" / "manifest.yaml";
  const pr::Manifest manifest = pr::read_manifest(manifest_path);
  REQUIRE(manifest.shapes.size() == 4);
  CHECK(manifest.synthetic);
  CHECK(manifest.label_kind == "subject");
  CHECK(manifest.num_classes() == 2);
  const pr::TriMesh reference = pr::read_mesh(manifest.folder / manifest.reference_file);
  check_mesh(manifest.folder / manifest.reference_file);
  std::set<std::string> labels;
  bool saw_left = false, saw_right = false;
  for (std::size_t i = 0; i < manifest.shapes.size(); ++i) {
    const pr::ShapeEntry& shape = manifest.shapes[i];
    labels.insert(shape.label);
    check_mesh(manifest.mesh_path(shape));
    const pr::TriMesh mesh = pr::load_shape(manifest, i);
    CHECK(mesh.F == reference.F);
    const std::vector<int> gt =
        pr::read_vertex_ints(manifest.folder / shape.correspondence_file, mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) REQUIRE(gt[static_cast<std::size_t>(v)] == v);
    const std::vector<int> side =
        pr::read_vertex_ints(manifest.folder / shape.side_file, mesh.num_vertices());
    for (const int s : side) {
      saw_left |= s < 0;
      saw_right |= s > 0;
    }
    // Posed shapes differ from one another (poses and subjects actually vary).
    if (i > 0) CHECK((mesh.V - pr::load_shape(manifest, 0).V).norm() > 1e-2);
  }
  CHECK(labels == std::set<std::string>{"subject_00", "subject_01"});
  CHECK(saw_left);
  CHECK(saw_right);
  CHECK(g.faust.mean_edge_length_distortion > 1e-3);  // the poses are not the rest pose
  CHECK(g.faust.mean_edge_length_distortion < 0.1);   // but near-isometric
  CHECK(g.faust.mean_vertices == doctest::Approx(reference.num_vertices()));
}

TEST_CASE("synth_tosca: 11 classes with near-duplicates, independent remeshing, projected correspondence") {
  const Generated& g = generated(0);
  const pr::Manifest manifest = pr::read_manifest(g.root / "synth_tosca" / "manifest.yaml");
  REQUIRE(manifest.shapes.size() == 11);
  CHECK(manifest.label_kind == "class");
  CHECK(manifest.num_classes() == 11);
  // Near-duplicate classes (TOSCA's three humans, dog vs. wolf) have their own templates whose
  // builds differ (identical skeletons would mesh to identical files), but only mildly.
  const auto template_of = [&](const std::string& label) {
    return pr::read_mesh(manifest.folder / ("meshes/template_" + label + ".off"));
  };
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"human_a", "human_b"}, {"human_a", "human_c"}, {"dog", "wolf"}}) {
    const pr::TriMesh ta = template_of(a), tb = template_of(b);
    const Eigen::RowVector3d extent_a = ta.V.colwise().maxCoeff() - ta.V.colwise().minCoeff();
    const Eigen::RowVector3d extent_b = tb.V.colwise().maxCoeff() - tb.V.colwise().minCoeff();
    const double relative = (extent_a - extent_b).norm() / extent_a.norm();
    const std::string pair = a + " vs " + b;
    CHECK_MESSAGE(relative > 1e-3, pair);
    CHECK_MESSAGE(relative < 0.3, pair);
  }
  CHECK(manifest.reference_id.empty());
  std::set<int> vertex_counts;
  bool saw_left = false, saw_right = false;
  for (std::size_t i = 0; i < manifest.shapes.size(); ++i) {
    const pr::ShapeEntry& shape = manifest.shapes[i];
    check_mesh(manifest.mesh_path(shape));
    const pr::TriMesh mesh = pr::load_shape(manifest, i);
    vertex_counts.insert(mesh.num_vertices());
    const pr::TriMesh tpl = pr::read_mesh(manifest.folder / ("meshes/template_" + shape.label + ".off"));
    check_mesh(manifest.folder / ("meshes/template_" + shape.label + ".off"));
    CHECK(mesh.F.rows() != tpl.F.rows());  // its own topology, not the template's
    const std::vector<int> gt =
        pr::read_vertex_ints(manifest.folder / shape.correspondence_file, mesh.num_vertices());
    // The shape is posed and reproportioned, so compare with the template only through
    // intrinsic structure: neighbouring shape vertices map to nearby template vertices, and
    // the map covers most of the template.
    std::set<int> covered;
    for (const int t : gt) {
      REQUIRE(t >= 0);
      REQUIRE(t < tpl.num_vertices());
      covered.insert(t);
    }
    CHECK(static_cast<double>(covered.size()) > 0.5 * std::min(tpl.num_vertices(), mesh.num_vertices()));
    const Eigen::MatrixX2i edges = pr::unique_edges(mesh);
    double mapped = 0;
    for (Eigen::Index e = 0; e < edges.rows(); ++e)
      mapped += (tpl.V.row(gt[static_cast<std::size_t>(edges(e, 0))]) -
                 tpl.V.row(gt[static_cast<std::size_t>(edges(e, 1))]))
                    .norm();
    mapped /= static_cast<double>(edges.rows());
    // A correct map sends an edge to a pair at most a couple of template edges apart.
    CHECK(mapped < 2.0 * pr::mean_edge_length(tpl));
    // Against the posed template itself: each vertex lies on it (up to the tiny noise), so its
    // ground-truth vertex is at most about half an edge away.
    const pr::TriMesh posed = pr::read_mesh(manifest.folder / ("posed/" + shape.id + ".off"));
    REQUIRE(posed.F == tpl.F);
    double distance = 0, worst = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double d = (mesh.V.row(v) - posed.V.row(gt[static_cast<std::size_t>(v)])).norm();
      distance += d;
      worst = std::max(worst, d);
    }
    distance /= mesh.num_vertices();
    const double posed_edge = pr::mean_edge_length(posed);
    CHECK(distance < 0.5 * posed_edge);
    CHECK(worst < 1.5 * posed_edge);
    const std::vector<int> side =
        pr::read_vertex_ints(manifest.folder / shape.side_file, mesh.num_vertices());
    for (const int s : side) {
      saw_left |= s < 0;
      saw_right |= s > 0;
    }
  }
  CHECK(vertex_counts.size() == manifest.shapes.size());
  CHECK(saw_left);
  CHECK(saw_right);
  CHECK(g.tosca.mean_edge_length_distortion < 0.1);
}

TEST_CASE("synthetic_benchmark_mesh hits its vertex count within 1%") {
  const int target = 6890;  // FAUST's vertex count, what `paper_repro bench` times (~3 s here)
  const pr::TriMesh mesh = pr::synthetic_benchmark_mesh(target);
  CHECK(std::abs(mesh.num_vertices() - target) <= target / 100);
  CHECK(boundary_edge_count(mesh) == 0);
  CHECK(pr::surface_area(mesh) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(pr::area_weighted_centroid(mesh).norm() < 1e-9);
  pr::TriMesh copy = mesh;
  pr::ValidationOptions options;
  options.components = pr::ComponentPolicy::refuse;
  CHECK(pr::validate_mesh(copy, "benchmark", options).component_count == 1);
}
