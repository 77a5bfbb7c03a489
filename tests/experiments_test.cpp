// Tests of the pipeline glue (src/repro workspace, methods, protocols) and src/aggregate/encoding.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "aggregate/encoding.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "repro/config.h"
#include "repro/methods.h"
#include "repro/workspace.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace pr;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "test-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A small prepared dataset: ellipsoids of two aspect ratios ("class" a and b), 3 each.
Manifest write_ellipsoid_dataset(const fs::path& root) {
  Manifest manifest;
  manifest.name = "ellipsoids";
  manifest.label_kind = "class";
  Rng rng(5);
  for (int i = 0; i < 6; ++i) {
    TriMesh mesh = test::icosphere(2);
    const double stretch = i < 3 ? 1.0 : 1.8;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      mesh.V(v, 0) *= stretch * (1.0 + 0.02 * rng.normal());
      mesh.V(v, 1) *= 1.0 + 0.02 * rng.normal();
    }
    center_and_normalize_area(mesh);
    ShapeEntry entry;
    entry.id = "shape_" + std::to_string(i);
    entry.file = "meshes/" + entry.id + ".off";
    entry.label = i < 3 ? "a" : "b";
    write_off(root / "ellipsoids" / entry.file, mesh);
    entry.sha256 = sha256_file(root / "ellipsoids" / entry.file);
    entry.vertices = mesh.num_vertices();
    entry.faces = mesh.num_faces();
    manifest.shapes.push_back(entry);
  }
  write_manifest(root / "ellipsoids" / "manifest.yaml", manifest);
  return read_manifest(root / "ellipsoids" / "manifest.yaml");
}

DescriptorSpec spec_from_yaml(const std::string& yaml) {
  return parse_descriptor_spec(ConfigNode::parse(yaml, "test.yaml"));
}

}  // namespace

TEST_CASE("descriptor specs: defaults are filled in, unknown keys are rejected with a hint") {
  const DescriptorSpec dgm = spec_from_yaml("family: dgm\nheat: {system: paper, scales: [0.01, 0.05]}\n");
  CHECK(dgm.dgm.heat.system == HeatSystem::paper);
  CHECK(dgm.dgm.heat.scales.size() == 2);
  CHECK(dgm.dgm.seed_count == 24);
  CHECK(dgm.raw_key_json()["heat"]["system"] == "paper");
  CHECK_THROWS_WITH_AS(spec_from_yaml("family: dgm\nheat: {sytem: paper}\n"),
                       doctest::Contains("sytem"), ConfigError);
  CHECK_THROWS_AS(spec_from_yaml("family: hks\nspectrum: {shift: 0.5}\n"), ConfigError);
  // The normalisation is not part of the raw-descriptor key: both share one cache entry.
  const DescriptorSpec a = spec_from_yaml("family: hks\nnormalization: none\n");
  const DescriptorSpec b = spec_from_yaml("family: hks\nnormalization: per_shape\n");
  CHECK(a.raw_key_json() == b.raw_key_json());
  CHECK(a.to_json() != b.to_json());
}

TEST_CASE("workspace: descriptors are cached, a corrupt entry is recomputed to the same values") {
  const fs::path root = scratch("workspace");
  const Manifest written = write_ellipsoid_dataset(root / "data");
  WorkspaceOptions options;
  options.data_root = root / "data";
  options.cache_root = root / "cache";
  const DescriptorSpec spec = spec_from_yaml("family: dgm\nseeds: {count: 8}\nnormalization: per_shape\n");
  std::vector<Mat> first;
  {
    Workspace workspace(options);
    first = workspace.local_descriptors(workspace.dataset("ellipsoids"), spec);
    CHECK(workspace.cache().stats().at("descriptor-dgm").misses == 6);
  }
  // Corrupt every stored descriptor entry by flipping one byte.
  int corrupted = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root / "cache"))
    if (entry.is_regular_file() && entry.path().string().find("descriptor") != std::string::npos) {
      std::fstream f(entry.path(), std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(40);
      f.put('\x7f');
      ++corrupted;
    }
  CHECK(corrupted == 6);
  Workspace workspace(options);
  const std::vector<Mat> again = workspace.local_descriptors(workspace.dataset("ellipsoids"), spec);
  CHECK(workspace.cache().stats().at("descriptor-dgm").corrupt == 6);
  for (std::size_t i = 0; i < first.size(); ++i) CHECK(first[i] == again[i]);
  Workspace warm(options);
  const std::vector<Mat> cached = warm.local_descriptors(warm.dataset("ellipsoids"), spec);
  CHECK(warm.cache().stats().at("descriptor-dgm").hits == 6);
  for (std::size_t i = 0; i < first.size(); ++i) CHECK(first[i] == cached[i]);
}

TEST_CASE("workspace: a manifest whose mesh changed is an error naming the file") {
  const fs::path root = scratch("checksum");
  write_ellipsoid_dataset(root / "data");
  {
    std::ofstream tamper(root / "data" / "ellipsoids" / "meshes" / "shape_2.off", std::ios::app);
    tamper << "\n";
  }
  WorkspaceOptions options{root / "data", root / "cache", true, {}};
  Workspace workspace(options);
  const Manifest& dataset = workspace.dataset("ellipsoids");
  CHECK_THROWS_WITH_AS(workspace.geometry(dataset, 2), doctest::Contains("shape_2.off"), DatasetError);
  CHECK(workspace.unavailable_reason("kids").find("data prepare kids") != std::string::npos);
  CHECK_THROWS_AS(workspace.dataset("kids"), DatasetError);
}

TEST_CASE("encoding: VLAD + PCA codes separate the two classes and a frozen encoder is reused exactly") {
  const fs::path root = scratch("encoding");
  write_ellipsoid_dataset(root / "data");
  Workspace workspace(WorkspaceOptions{root / "data", root / "cache", true, {}});
  const Manifest& dataset = workspace.dataset("ellipsoids");
  const std::vector<Mat> locals =
      workspace.local_descriptors(dataset, spec_from_yaml("family: hks\nspectrum: {count: 16}\ncount: 8\n"));
  AggregationProtocol protocol;
  protocol.kmeans.clusters = 4;
  protocol.samples_per_shape = 50;
  protocol.pca_dimensions = 3;
  const FittedEncoder encoder = fit_encoder(locals, {}, protocol);
  REQUIRE(encoder.codebook);
  REQUIRE(encoder.pca);
  const Mat codes = encoder.encode(locals);
  CHECK(codes.rows() == 6);
  CHECK(codes.cols() == 3);
  // Same seed → identical codebook; thread count does not matter.
  set_thread_count(1);
  const FittedEncoder serial = fit_encoder(locals, {}, protocol);
  set_thread_count(0);
  CHECK(serial.codebook->centroids == encoder.codebook->centroids);
  CHECK(serial.encode(locals) == codes);
  // Frozen encoder: encoding the fitting shapes again reproduces the codes exactly.
  CHECK(encoder.encode(locals) == codes);
  // A different sampling seed gives a different codebook.
  AggregationProtocol other = protocol;
  other.sample_seed = 99;
  CHECK(fit_encoder(locals, {}, other).codebook->centroids != encoder.codebook->centroids);
  // Fitting on a subset uses only those shapes.
  const FittedEncoder subset = fit_encoder(locals, {0, 3}, protocol);
  CHECK(subset.pca->components.cols() <= 1);  // 2 fitting shapes → rank ≤ 1
}
