// Content-addressed cache, workspace, literate configs and run records (src/repro).
#include <doctest/doctest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <thread>

#include "core/errors.h"
#include "core/fs.h"
#include "data/manifest.h"
#include "experiments_support.h"
#include "repro/build_info.h"
#include "repro/cache.h"
#include "repro/config.h"
#include "repro/explain.h"
#include "repro/methods.h"
#include "repro/paper.h"
#include "repro/record.h"
#include "repro/stages.h"
#include "repro/table.h"
#include "repro/verify.h"
#include "repro/workspace.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace pr;
using pr::test::scratch;
using pr::test::spec_from_yaml;
using pr::test::write_ellipsoid_dataset;

namespace {

// A fresh folder per test case, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() /
           ("pr_repro_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

TEST_CASE("cache_key: sensitive to stage, version, config and upstream, not to json key order") {
  const auto config = nlohmann::json::parse(R"({"scales": [0.01, 0.03], "k": 16, "mode": "fps"})");
  const std::string base = cache_key("fields", 1, config, {"mesh-key"});
  CHECK(base.size() == 64);
  CHECK(base == cache_key("fields", 1,
                          nlohmann::json::parse(R"({"mode": "fps", "k": 16, "scales": [0.01, 0.03]})"),
                          {"mesh-key"}));
  // 16 and 16.0 are the same config value.
  CHECK(base == cache_key("fields", 1,
                          nlohmann::json::parse(R"({"scales": [0.01, 0.03], "k": 16.0, "mode": "fps"})"),
                          {"mesh-key"}));
  CHECK(base != cache_key("fields", 2, config, {"mesh-key"}));
  CHECK(base != cache_key("operators", 1, config, {"mesh-key"}));
  CHECK(base != cache_key("fields", 1,
                          nlohmann::json::parse(R"({"scales": [0.01, 0.031], "k": 16, "mode": "fps"})"),
                          {"mesh-key"}));
  CHECK(base != cache_key("fields", 1, config, {"other-mesh"}));
  CHECK(base != cache_key("fields", 1, config, {"mesh-key", "x"}));
  CHECK(cache_key("s", 1, {}, {"ab", "c"}) != cache_key("s", 1, {}, {"a", "bc"}));
}

TEST_CASE("cache: blob and matrix round trips are bitwise exact") {
  TempDir dir;
  Cache cache(dir.path);
  Mat m(3, 2);
  m << 1.0 / 3.0, -0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::quiet_NaN(),
      -std::numeric_limits<double>::infinity(), 1e300;
  const std::string key = cache_key("spectrum", 1, {{"k", 3}});
  cache.store_matrix("spectrum", key, m);
  const auto loaded = cache.load_matrix("spectrum", key);
  REQUIRE(loaded);
  REQUIRE(loaded->rows() == 3);
  REQUIRE(loaded->cols() == 2);
  CHECK(std::memcmp(loaded->data(), m.data(), sizeof(double) * 6) == 0);

  const std::string bytes("a\0b\xff\n", 5);
  cache.store_blob("meshes", key, bytes);
  CHECK(cache.load_blob("meshes", key) == bytes);
  CHECK(!cache.load_blob("meshes", cache_key("meshes", 1, {})));
  const auto stats = cache.stats();
  CHECK(stats.at("spectrum").hits == 1);
  CHECK(stats.at("meshes").hits == 1);
  CHECK(stats.at("meshes").misses == 1);
  CHECK_THROWS_AS(deserialize_matrix(serialize_matrix(m).substr(0, 20)), pr::CacheCorruptionError);
  CHECK_THROWS_AS(cache.store_blob("../escape", key, bytes), InvalidInputError);
}

TEST_CASE("cache: meshes round-trip exactly, and a stored matrix of the wrong size is recomputed") {
  TempDir dir;
  Cache cache(dir.path);
  const TriMesh mesh = pr::test::icosphere(1);
  const TriMesh back = unpack_mesh(pack_mesh(mesh));
  CHECK(back.V == mesh.V);
  CHECK(back.F == mesh.F);
  Mat short_by_one = pack_mesh(mesh).topRows(1 + mesh.num_vertices() + mesh.num_faces() - 1);
  CHECK_THROWS_AS(unpack_mesh(short_by_one), pr::CacheCorruptionError);
  CHECK_THROWS_AS(unpack_mesh(Mat(0, 3)), pr::CacheCorruptionError);
  CHECK_THROWS_AS(unpack_mesh(Mat::Constant(2, 3, -1.0)), pr::CacheCorruptionError);

  const std::string key = cache_key("perturbed-mesh", 1, {{"case", "size check"}});
  int computed = 0;
  const auto compute = [&] {
    ++computed;
    return mesh;
  };
  CHECK(cache.mesh("perturbed-mesh", key, compute).F == mesh.F);
  CHECK(cache.mesh("perturbed-mesh", key, compute).V == mesh.V);
  CHECK(computed == 1);
  cache.store_matrix("perturbed-mesh", key, short_by_one);  // e.g. a payload written by an older layout
  CHECK(cache.mesh("perturbed-mesh", key, compute).F == mesh.F);
  CHECK(computed == 2);
  CHECK(cache.stats().at("perturbed-mesh").corrupt == 1);
}

TEST_CASE("cache: corrupt or truncated entries are detected, removed and counted") {
  TempDir dir;
  Cache cache(dir.path);
  const std::string key = cache_key("descriptors", 1, {{"shape", 7}});
  const fs::path entry = dir.path / "descriptors" / key.substr(0, 2) / (key + ".bin");
  const std::string payload(1000, 'x');

  cache.store_blob("descriptors", key, payload);
  REQUIRE(fs::exists(entry));
  std::string bytes = read_file(entry);
  bytes[500] ^= 0x01;  // one flipped bit in the payload
  write_file_atomic(entry, bytes);
  CHECK(!cache.load_blob("descriptors", key));
  CHECK(!fs::exists(entry));

  cache.store_blob("descriptors", key, payload);
  write_file_atomic(entry, read_file(entry).substr(0, 600));  // truncated mid-payload
  std::vector<std::string> corrupt;
  CHECK(cache.verify_all(&corrupt) == 0);
  CHECK(corrupt.size() == 1);
  CHECK(!cache.load_blob("descriptors", key));
  CHECK(!fs::exists(entry));
  CHECK(cache.stats().at("descriptors").corrupt == 2);

  // Recomputed afterwards.
  int computed = 0;
  CHECK(cache.blob("descriptors", key, [&] {
    ++computed;
    return payload;
  }) == payload);
  CHECK(cache.blob("descriptors", key, [&] {
    ++computed;
    return payload;
  }) == payload);
  CHECK(computed == 1);
  CHECK(cache.verify_all() == 1);
}

TEST_CASE("cache: a disabled cache never hits and writes nothing") {
  TempDir dir;
  Cache cache(dir.path / "cache", false);
  const std::string key = cache_key("operators", 1, {});
  cache.store_blob("operators", key, "payload");
  CHECK(!cache.load_blob("operators", key));
  int computed = 0;
  for (int i = 0; i < 2; ++i)
    cache.matrix("operators", key, [&] {
      ++computed;
      return Mat::Ones(2, 2);
    });
  CHECK(computed == 2);
  CHECK(!fs::exists(dir.path / "cache"));
  CHECK(cache.stats().at("operators").hits == 0);
}

TEST_CASE("cache: concurrent stores of one key leave a single valid entry") {
  TempDir dir;
  Cache cache(dir.path);
  const std::string key = cache_key("fields", 3, {{"seed", 13}});
  const std::string payload(1 << 20, 'q');
  auto writer = [&] {
    for (int i = 0; i < 8; ++i) cache.store_blob("fields", key, payload);
  };
  std::thread a(writer), b(writer);
  a.join();
  b.join();
  CHECK(cache.load_blob("fields", key) == payload);
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.path)) files += entry.is_regular_file();
  CHECK(files == 1);  // no temp file left behind
  CHECK(cache.verify_all() == 1);
}

TEST_CASE("cache: matrix() computes once, then hits, also from a new Cache on the same root") {
  TempDir dir;
  int computed = 0;
  const auto compute = [&] {
    ++computed;
    return Mat::Constant(4, 3, 2.5);
  };
  const std::string key = cache_key("descriptors", 1, {{"method", "dgm"}});
  {
    Cache cache(dir.path);
    CHECK(cache.matrix("descriptors", key, compute) == Mat::Constant(4, 3, 2.5));
    CHECK(cache.matrix("descriptors", key, compute) == Mat::Constant(4, 3, 2.5));
    const auto stats = cache.stats().at("descriptors");
    CHECK(stats.misses == 1);
    CHECK(stats.hits == 1);
    CHECK(stats.compute_seconds >= 0.0);
  }
  Cache reopened(dir.path);
  CHECK(reopened.matrix("descriptors", key, compute) == Mat::Constant(4, 3, 2.5));
  CHECK(computed == 1);
  const auto usage = reopened.usage();
  REQUIRE(usage.size() == 1);
  CHECK(usage[0].stage == "descriptors");
  CHECK(usage[0].entries == 1);
  CHECK(usage[0].bytes == 8 + 8 + (16 + 12 * 8) + 64);
  fs::create_directories(dir.path / "unrelated");
  std::ofstream(dir.path / "unrelated" / "keep.txt") << "not ours";
  reopened.clear();
  CHECK(reopened.usage().empty());
  CHECK(fs::exists(dir.path / "unrelated" / "keep.txt"));
}

// ---- workspace (src/repro/workspace.*) on a small prepared dataset ----------------------------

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

TEST_CASE(
    "workspace: the run record counts each dataset's DGM scale solves and LU fallbacks, also from the "
    "cache") {
  const fs::path root = scratch("heat-solves");
  write_ellipsoid_dataset(root / "data");
  WorkspaceOptions options;
  options.data_root = root / "data";
  options.cache_root = root / "cache";
  const DescriptorSpec checked = spec_from_yaml("family: dgm\nseeds: {count: 8}\nheat: {system: paper}\n");
  // A backward-error threshold no solve with round-off meets: every scale must fall back to LU.
  const DescriptorSpec strict = spec_from_yaml(
      "family: dgm\nseeds: {count: 8}\nheat: {system: paper, backward_error_tolerance: 1e-300}\n");
  const DescriptorSpec by_rule =
      spec_from_yaml("family: dgm\nseeds: {count: 8}\nheat: {system: paper, mumps_min_vertices: 1}\n");
  CHECK(strict.raw_key_json() != checked.raw_key_json());     // the threshold decides the factorisation
  CHECK(checked.raw_key_json()["heat"].count("check") == 0);  // defaults keep the default key
  CHECK_THROWS_AS(spec_from_yaml("family: dgm\nheat: {backward_error_tolerance: 0}\n"), ConfigError);
  const auto counts = [&](const DescriptorSpec& spec) {
    RunRecord record("tab:test", "table");
    Workspace workspace(options, &record);
    workspace.local_descriptors(workspace.dataset("ellipsoids"), spec);
    return record.to_json()["heat_solves"]["ellipsoids"];
  };
  for (int pass = 0; pass < 2; ++pass) {  // computed, then read from the cache with its details
    CAPTURE(pass);
    const nlohmann::json normal = counts(checked), fallen = counts(strict);
    CHECK(normal["shapes"] == 6);
    CHECK(normal["scale_solves"] == 24);
    CHECK(normal["lu_fallbacks"] == 0);
    CHECK(fallen["shapes"] == 6);
    CHECK(fallen["lu_fallbacks"] == 24);
    // Per kind, the factorisation whose solutions were used: the size rule's at a threshold of one
    // vertex, cholmod_ldlt below it, UMFPACK LU for every fallback.
    const nlohmann::json ruled = counts(by_rule);
    CHECK(normal["factorization"] == nlohmann::json{{"cholmod_ldlt", 24}});
    CHECK(ruled["factorization"] == nlohmann::json{{"mumps_ldlt", 24}});
    CHECK(ruled["lu_fallbacks"] == 0);
    CHECK(fallen["factorization"] == nlohmann::json{{"umfpack_lu", 24}});
  }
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
  // The manifest is checked before anything is computed on it (the file is named on the log line).
  CHECK_THROWS_WITH_AS(workspace.dataset("ellipsoids"), doctest::Contains("1 of 6 shapes are unusable"),
                       DatasetError);
  options.skip_bad = true;
  Workspace skipping(options);
  const Manifest& rest = skipping.dataset("ellipsoids");
  CHECK(rest.shapes.size() == 5);
  for (const ShapeEntry& shape : rest.shapes) CHECK(shape.id != "shape_2");
  CHECK(workspace.unavailable_reason("kids").find("data prepare kids") != std::string::npos);
  CHECK_THROWS_AS(workspace.dataset("kids"), DatasetError);
}

TEST_CASE("workspace: a timed extraction leaves the same descriptor in the cache as the cached path") {
  const fs::path root = scratch("timed-extraction");
  write_ellipsoid_dataset(root / "data");
  WorkspaceOptions options{root / "data", root / "timed-cache", true, {}};
  const DescriptorSpec spec = spec_from_yaml("family: dgm\nseeds: {count: 8}\n");
  Mat timed;
  {
    Workspace workspace(options);
    const Manifest& dataset = workspace.dataset("ellipsoids");
    CHECK(workspace.time_extraction(dataset, 1, spec) > 0.0);
    timed = workspace.raw_local_descriptor(dataset, 1, spec);
    CHECK(workspace.cache().stats().at("descriptor-dgm").hits >= 1);
  }
  WorkspaceOptions fresh{root / "data", root / "fresh-cache", true, {}};
  Workspace workspace(fresh);
  CHECK(workspace.raw_local_descriptor(workspace.dataset("ellipsoids"), 1, spec) == timed);
}

TEST_CASE(
    "workspace: a DGM moment subset is the matching columns of the all-moments descriptor, bit for bit") {
  const fs::path root = scratch("moment-subset");
  write_ellipsoid_dataset(root / "data");
  WorkspaceOptions options{root / "data", root / "cache", true, {}};
  Workspace workspace(options);
  const Manifest& dataset = workspace.dataset("ellipsoids");
  for (const std::string tensor : {"false", "true"}) {
    CAPTURE(tensor);
    const DescriptorSpec subset = spec_from_yaml(
        "family: dgm\nseeds: {count: 8}\nmoments: [kurtosis, mean]\n"
        "tensor_branch: " +
        tensor + "\n");
    const Mat derived = workspace.raw_local_descriptor(dataset, 2, subset);
    const Mat direct = compute_local_descriptor(workspace.geometry(dataset, 2), subset);
    CHECK(derived.cols() == (tensor == "true" ? 8 + 12 : 8));
    CHECK(derived == direct);
  }
}

namespace {
const char* kConfigText = R"(# literate config
name: demo
vlad:
  clusters: 16
  scale: 0.5
  enabled: true
  bad_int: sixteen
scales: [0.01, 0.03, 0.07]
methods: [DGM, HKS]
quoted: "16"
mode: fps
)";
}

TEST_CASE("stages: the on-disk stage names stay what existing caches were written under") {
  // Renaming a stage would orphan every cached entry of it: these literals are the cache folders.
  CHECK(descriptor_stage(DescriptorFamily::dgm) == "descriptor-dgm");
  CHECK(descriptor_stage(DescriptorFamily::hks_cheb) == "descriptor-hks_cheb");
  CHECK(std::string(stages::kSpectrum) == "spectrum");
  CHECK(std::string(stages::kEigenvalues) == "eigenvalues");
  CHECK(std::string(stages::kDgmDetails) == "dgm_details");
  CHECK(std::string(stages::kPerturbedMesh) == "perturbed-mesh");
  CHECK(std::string(stages::kLiftDescriptor) == "descriptor-lift");
  CHECK(std::string(stages::kDgmExplicitSeeds) == "descriptor-dgm-explicit-seeds");
  CHECK(std::string(stages::kCodebook) == "codebook");
  CHECK(std::string(stages::kPcaBasis) == "pca-basis");
  CHECK(std::string(stages::kRetrieval) == "retrieval");
  CHECK(std::string(stages::kLocalDescriptor) == "local-descriptor");
  CHECK(std::string(stages::kFunctionalMap) == "functional-map");
  CHECK(std::string(stages::kMapEvaluation) == "map-evaluation");
  CHECK(std::string(stages::kNnMapEvaluation) == "nn-map-evaluation");
  CHECK(std::string(stages::kCsas) == "csas");
  CHECK(std::string(stages::kProbeDecimatedMesh) == "probe-decimated-mesh");
  CHECK(is_descriptor_stage(descriptor_stage(DescriptorFamily::wks)));
  CHECK(is_descriptor_stage(stages::kLiftDescriptor));
  CHECK(!is_descriptor_stage(stages::kSpectrum));
  CHECK(!is_descriptor_stage("descriptor"));
}

TEST_CASE("config: typed getters and defaults") {
  const auto config = ConfigNode::parse(kConfigText, "experiments/demo.yaml");
  CHECK(config["name"].as_string() == "demo");
  CHECK(config["vlad"]["clusters"].as_int() == 16);
  CHECK(config["vlad"]["scale"].as_double() == 0.5);
  CHECK(config["vlad"]["enabled"].as_bool());
  CHECK(config["scales"].as_doubles() == std::vector<double>{0.01, 0.03, 0.07});
  CHECK(config["methods"].as_strings() == std::vector<std::string>{"DGM", "HKS"});
  CHECK(config["vlad"].get_int("pca_dim", 32) == 32);
  CHECK(config.get_string("name", "x") == "demo");
  CHECK(config.get_choice("mode", {"fps", "random"}, "random") == "fps");
  CHECK(config.keys() == std::vector<std::string>{"name", "vlad", "scales", "methods", "quoted", "mode"});
  CHECK(config["scales"].at(1).path() == "scales[1]");
  CHECK(config["vlad"]["scale"].path() == "vlad.scale");
  CHECK_FALSE(config.has("missing"));
  CHECK(!config.optional("missing"));
}

TEST_CASE("config: errors name the file, the dotted key and the reason") {
  const auto config = ConfigNode::parse(kConfigText, "experiments/demo.yaml");
  const auto message_of = [](auto&& action) -> std::string {
    try {
      action();
    } catch (const ConfigError& error) {
      return error.what();
    }
    return "(no error)";
  };
  const std::string missing = message_of([&] { (void)config["vlad"]["clustres"]; });
  CHECK(missing.find("experiments/demo.yaml") != std::string::npos);
  CHECK(missing.find("'vlad.clustres'") != std::string::npos);
  CHECK(missing.find("did you mean 'clusters'") != std::string::npos);

  const std::string bad_int = message_of([&] { (void)config["vlad"]["bad_int"].as_int(); });
  CHECK(bad_int.rfind("experiments/demo.yaml: key 'vlad.bad_int': expected an integer, got 'sixteen'", 0) ==
        0);
  CHECK(bad_int.find("line 7") != std::string::npos);
  CHECK(message_of([&] { (void)config["name"].as_double(); }).find("expected a number, got 'demo'") !=
        std::string::npos);
  CHECK(message_of([&] { (void)config["vlad"].as_string(); }).find("expected a string, got a mapping") !=
        std::string::npos);
  CHECK(message_of([&] { (void)config["scales"].at(5); }).find("'scales'") != std::string::npos);
  CHECK(message_of([&] {
          (void)config.get_choice("mode", {"fsp", "random"}, "random");
        }).find("expected one of fsp, random, got 'fps' (did you mean 'fsp'?)") != std::string::npos);
  const std::string parse = message_of([] { ConfigNode::parse("a: [1, 2\nb: 3\n", "broken.yaml"); });
  CHECK(parse.rfind("broken.yaml: YAML parse error at line", 0) == 0);
  const std::string duplicate = message_of([] { ConfigNode::parse("a: 1\nb: 2\na: 3\n", "dup.yaml"); });
  CHECK(duplicate.find("dup.yaml: key 'a': duplicate key (line 3)") != std::string::npos);
  CHECK_THROWS_AS(ConfigNode::load_file("/nonexistent/config.yaml"), ConfigError);
}

TEST_CASE("config: reject_unknown catches a typo and suggests the intended key") {
  const auto config = ConfigNode::parse("vlad:\n  clustres: 16\n  pca: 8\npublished: {}\n", "typo.yaml");
  // Keys read through one copy of a node count for every copy (shared tracking).
  const ConfigNode vlad = config["vlad"];
  CHECK(vlad.get_int("clusters", 32) == 32);  // the typo silently falls back to the default...
  CHECK(config["vlad"].get_int("pca", 0) == 8);
  try {
    config["vlad"].reject_unknown();  // ...which reject_unknown turns into an error
    FAIL("reject_unknown accepted a typo");
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    CHECK(message.find("typo.yaml: key 'vlad.clustres': unknown key (did you mean 'clusters'?)") !=
          std::string::npos);
  }
  CHECK_THROWS_AS(config.reject_unknown(), ConfigError);  // root: neither vlad nor published read yet
  config.allow({"published"});
  CHECK_NOTHROW(config.reject_unknown());

  const auto clean = ConfigNode::parse("vlad:\n  clusters: 16\n", "clean.yaml");
  CHECK(clean["vlad"]["clusters"].as_int() == 16);
  CHECK_NOTHROW(clean["vlad"].reject_unknown());
  CHECK_NOTHROW(clean.reject_unknown());
}

TEST_CASE("config: to_json is sorted and typed") {
  const auto config = ConfigNode::parse(kConfigText, "demo.yaml");
  CHECK(config.to_json().dump() ==
        R"({"methods":["DGM","HKS"],"mode":"fps","name":"demo","quoted":"16","scales":[0.01,0.03,0.07],)"
        R"("vlad":{"bad_int":"sixteen","clusters":16,"enabled":true,"scale":0.5}})");
  CHECK(ConfigNode::parse("a: ~\nb: -3\nc: 1e-3\n", "x.yaml").to_json().dump() ==
        R"({"a":null,"b":-3,"c":0.001})");
}

TEST_CASE("config overrides: path syntax, wildcards, list elements, modes and errors naming the path") {
  const std::string text =
      "aggregation: {kind: vlad, normalization: [signed_sqrt, l2]}\n"
      "aggregations:\n  vlad: {kind: vlad, normalization: [l2]}\n  pooled: {kind: pooling}\n"
      "methods:\n  - {name: DGM, descriptor: dgm}\n  - {name: HKS, descriptor: hks}\n"
      "published: {faust_reg: {\"t=0.01\": {map: 0.1}}}\n";
  auto apply = [&](std::vector<ConfigOverride> overrides, std::vector<int>* applied = nullptr) {
    return ConfigNode::parse(text, "t.yaml", overrides, ConfigOverride::File::table, applied).to_json();
  };
  ConfigOverride clusters = parse_config_override("aggregation.clusters=8");
  CHECK(clusters.file == ConfigOverride::File::table);
  CHECK(apply({clusters})["aggregation"]["clusters"] == 8);  // created under an existing parent
  CHECK(apply({parse_config_override("aggregation.normalization=[l2]")})["aggregation"]["normalization"] ==
        nlohmann::json::array({"l2"}));
  // `*` over a mapping; in Mode::set a child without the rest of the path is skipped.
  std::vector<int> applied;
  const auto all = apply({parse_config_override("aggregations.*.normalization=[intra_l2]")}, &applied);
  CHECK(applied == std::vector<int>{2});
  CHECK(all["aggregations"]["pooled"]["normalization"] == nlohmann::json::array({"intra_l2"}));
  // replace_existing touches only keys that exist.
  ConfigOverride replace = parse_config_override("aggregations.*.normalization=[intra_l2]");
  replace.mode = ConfigOverride::Mode::replace_existing;
  const auto replaced = apply({replace}, &applied);
  CHECK(applied == std::vector<int>{1});
  CHECK_FALSE(replaced["aggregations"]["pooled"].contains("normalization"));
  CHECK(replaced["aggregations"]["vlad"]["normalization"] == nlohmann::json::array({"intra_l2"}));
  // List elements by index and by `[*]`; quoted keys with dots.
  CHECK(apply({parse_config_override("methods[1].descriptor=wks")})["methods"][1]["descriptor"] == "wks");
  CHECK(apply({parse_config_override("methods[*].descriptor=sihks")})["methods"][0]["descriptor"] == "sihks");
  CHECK(apply({parse_config_override(
            "published.faust_reg.\"t=0.01\".map=0.2")})["published"]["faust_reg"]["t=0.01"]["map"] == 0.2);
  // Structured values are YAML.
  CHECK(apply({parse_config_override("aggregation={kind: pooling}")})["aggregation"] ==
        nlohmann::json({{"kind", "pooling"}}));
  // The descriptors: prefix addresses descriptors.yaml: a table parse ignores it.
  const ConfigOverride descriptor = parse_config_override("descriptors:hks.grid=fixed");
  CHECK(descriptor.file == ConfigOverride::File::descriptors);
  CHECK(descriptor.path == "hks.grid");
  CHECK(descriptor.text() == "descriptors:hks.grid=fixed");
  CHECK(apply({descriptor}) == ConfigNode::parse(text, "t.yaml").to_json());
  // Errors: bad syntax, a missing parent, an index out of range, a wildcard matching nothing.
  CHECK_THROWS_AS(parse_config_override("aggregation.clusters"), ConfigError);
  CHECK_THROWS_AS(parse_config_override("aggregation..clusters=1"), ConfigError);
  CHECK_THROWS_AS(parse_config_override("methods[x]=1"), ConfigError);
  try {
    apply({parse_config_override("aggregaton.clusters=8")});
    FAIL("a missing parent must throw");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("t.yaml: override aggregaton.clusters=8") != std::string::npos);
    CHECK(std::string(e.what()).find("no key 'aggregaton'") != std::string::npos);
  }
  CHECK_THROWS_AS(apply({parse_config_override("methods[5].name=x")}), ConfigError);
  CHECK_THROWS_AS(apply({parse_config_override("published.*.nothing.map=1")}), ConfigError);
  ConfigOverride skipped = parse_config_override("aggregaton.clusters=8");
  skipped.mode = ConfigOverride::Mode::set_in_existing;
  CHECK(apply({skipped}, &applied) == ConfigNode::parse(text, "t.yaml").to_json());
  CHECK(applied == std::vector<int>{0});
}

TEST_CASE(
    "search_combinations: exhaustive when small, coordinate search with restarts otherwise, one call per "
    "combination") {
  // A separable objective with its optimum at (2, 0, 1, 3): coordinate search finds it from the defaults.
  const std::vector<int> target = {2, 0, 1, 3};
  std::map<std::vector<int>, int> calls;
  auto objective = [&](const std::vector<int>& x) {
    ++calls[x];
    SearchScore s;
    for (std::size_t d = 0; d < x.size(); ++d) {
      s.misses += x[d] != target[d];
      s.distance += std::abs(x[d] - target[d]);
    }
    return s;
  };
  SearchSettings settings;
  settings.exhaustive_limit = 1000;
  const std::vector<int> counts = {3, 2, 2, 4};
  SearchResult all = search_combinations(counts, settings, objective);
  CHECK(all.exhaustive);
  CHECK(all.evaluations == 48);
  CHECK(all.best == target);
  CHECK(all.best_score.misses == 0);
  CHECK(all.default_score.misses == 3);
  for (const auto& [x, n] : calls) CHECK(n == 1);
  calls.clear();
  settings.exhaustive_limit = 10;
  SearchResult greedy = search_combinations(counts, settings, objective);
  CHECK_FALSE(greedy.exhaustive);
  CHECK(greedy.best == target);
  CHECK(greedy.evaluations < 48);
  for (const auto& [x, n] : calls) CHECK(n == 1);
  // A coupled objective: only the pair (1, 1) of the first two dimensions scores, a single flip
  // never helps, so the defaults are a local optimum and a random restart must find it.
  auto coupled = [&](const std::vector<int>& x) {
    SearchScore s;
    s.misses = (x[0] == 1 && x[1] == 1) ? 0 : 1;
    s.distance = s.misses + 0.01 * (x[2] + x[3]);
    return s;
  };
  settings.restarts = 0;
  CHECK(search_combinations({2, 2, 2, 2}, settings, coupled).best_score.misses == 1);
  settings.restarts = 12;
  const SearchResult restarted = search_combinations({2, 2, 2, 2}, settings, coupled);
  CHECK(restarted.best_score.misses == 0);
  CHECK(restarted.best == std::vector<int>{1, 1, 0, 0});
  // The budget caps distinct evaluations.
  settings.max_evaluations = 5;
  CHECK(search_combinations({3, 3, 3, 3}, settings, objective).evaluations <= 5);
  // Defaults that miss no cell end the search at one evaluation, unless asked to search on for a
  // smaller distance (which then finds the nearer combination).
  auto fits_at_defaults = [&](const std::vector<int>& x) {
    SearchScore s;
    s.distance = 1.0 - 0.1 * x[0];
    return s;
  };
  settings.max_evaluations = 200;
  const SearchResult stopped = search_combinations({3, 2}, settings, fits_at_defaults);
  CHECK(stopped.evaluations == 1);
  CHECK(stopped.best == std::vector<int>{0, 0});
  settings.search_when_defaults_fit = true;
  const SearchResult searched = search_combinations({3, 2}, settings, fits_at_defaults);
  CHECK(searched.evaluations == 6);
  CHECK(searched.best == std::vector<int>{2, 0});
}

TEST_CASE("close_matches: edit distance suggestions, best first") {
  const std::vector<std::string> labels = {"tab:native", "tab:fair-vlad", "tab:vlad-repeat",
                                           "tab:fair-vlad-ext"};
  const auto matches = close_matches("tab:fair-vald", labels);
  REQUIRE(!matches.empty());
  CHECK(matches[0] == "tab:fair-vlad");
  CHECK(close_matches("TAB:FAIR-VLAD", labels, 1) == std::vector<std::string>{"tab:fair-vlad"});
  CHECK(close_matches("fig:unrelated-thing", labels).empty());
}

TEST_CASE("environment_report and RunRecord") {
  const auto env = environment_report();
  for (const char* field :
       {"version", "commit", "dirty", "build", "libraries", "blas", "host", "os", "cpu", "cores"}) {
    CHECK_MESSAGE(env.contains(field), field);
  }
  CHECK(env["version"].get<std::string>().find('.') != std::string::npos);
  CHECK(env["cores"].get<unsigned>() >= 1);
  CHECK(env["libraries"]["Eigen"].get<std::string>().rfind("3.", 0) == 0);
  for (const char* library :
       {"CGAL", "OpenMesh", "CHOLMOD", "Ceres", "TBB", "fmt", "nlohmann_json", "Spectra", "yaml-cpp"}) {
    CHECK_MESSAGE(!env["libraries"][library].get<std::string>().empty(), library);
  }
  CHECK(!env["build"]["compiler"].get<std::string>().empty());
  if (env["commit_source"] == "git") {
    CHECK(env["commit"].get<std::string>().size() == 40);
    CHECK(env["dirty"].is_boolean());
  }
  // The versions built against are recorded for a runtime without the -dev packages (the image).
  for (const char* package : {"libspectra-dev=", "libyaml-cpp-dev=", "libpcl-dev=", "libopen3d-dev="}) {
    CHECK_MESSAGE(std::string(build_info::kPackageVersions).find(package) != std::string::npos, package);
  }
  const std::string dirty_at_build = build_info::kDirty;
  CHECK((dirty_at_build == "true" || dirty_at_build == "false" || dirty_at_build == "unknown"));

  const TexHeader header = make_tex_header("experiments/x.yaml", "abcd");
  CHECK(header.commit == env["commit"].get<std::string>());
  CHECK(header.program_version == env["version"].get<std::string>());
  Table table;
  table.columns = {Column::label("method")};
  table.rows.resize(1);
  table.rows[0].cells = {Cell::text("DGM")};
  const std::string tex = render_latex(table, header);
  CHECK(tex.rfind("% Generated by paper_repro " + header.program_version + " (commit " + header.commit +
                      (header.dirty ? ", dirty)" : ", clean)") +
                      " from experiments/x.yaml [config sha256 abcd]\n",
                  0) == 0);

  RunRecord record("tab:golden", "table");
  record.set("config_sha256", "ff00");
  record.at("cells") = nlohmann::json::array({1, 2});
  record.add_stage_time("descriptors", 1.5);
  record.add_stage_time("descriptors", 0.25);
  { StageTimer timer(record, "retrieval"); }
  const auto json = record.to_json();
  CHECK(json["label"] == "tab:golden");
  CHECK(json["kind"] == "table");
  CHECK(json["cells"].size() == 2);
  CHECK(json["stage_seconds"]["descriptors"].get<double>() == 1.75);
  CHECK(json["stage_seconds"]["retrieval"].get<double>() >= 0.0);
  CHECK(json["environment"] == env);
  const std::string dumped = record.dump();
  CHECK(dumped.find("\n  \"environment\": {") != std::string::npos);
  CHECK(nlohmann::json::parse(dumped) == json);
}

namespace {

// A run record as registry.cpp writes it: published block, tolerance rules, the columns' datasets.
nlohmann::json verify_fixture() {
  return nlohmann::json::parse(R"({
    "label": "tab:fair-vlad",
    "published": {
      "faust_reg": {"dgm": {"map": 0.361, "top1": 0.5, "map_std": 0.010, "runs": 5, "seconds_per_shape": 0.6},
                    "wks": {"map": 0.697}, "hks": {"map": 0.3}, "sihks": {"mAP": 0.2}},
      "tosca": {"dgm": {"map": 0.58}},
      "kids": {"dgm": {"map": 0.8}}
    },
    "tolerances": {"default_kind": "score",
                   "kinds": {"score": {"absolute": 0.02}, "spread": {"relative": 0.5},
                             "runtime": {"informational": true}, "fixed": {"fixed": true}},
                   "keys": {"*_std": "spread", "seconds_per_shape": "runtime", "runs": "fixed"}},
    "datasets": [
      {"role": "faust_reg", "name": "faust_reg", "available": true, "synthetic": false, "paper_dataset": "faust_reg"},
      {"role": "tosca", "name": "synth_tosca", "available": true, "synthetic": true, "paper_dataset": ""}
    ],
    "values": {
      "faust_reg": {
        "dgm": {"dataset": "faust_reg", "reproduced": {"map": 0.370, "top1": 0.45, "map_std": 0.014, "runs": 5,
                                                      "seconds_per_shape": 0.2}},
        "wks": {"dataset": "faust_reg", "reproduced": {"map": "not available: needs DINOv2 features"}},
        "hks": {"dataset": "faust_reg", "reproduced": {"map": 0.25}},
        "sihks": {"dataset": "faust_reg", "reproduced": {"map": 0.2}}
      },
      "tosca": {"dgm": {"dataset": "synth_tosca", "published": "synthetic: no published value",
                        "reproduced": {"map": 0.58}}}
    }})");
}

const VerifyCell& find_cell(const VerifyReport& report, const std::string& role, const std::string& row,
                            const std::string& key) {
  for (const auto& cell : report.cells)
    if (cell.role == role && cell.row == row && cell.key == key) return cell;
  FAIL("no cell " << role << " " << row << " " << key);
  static VerifyCell none;
  return none;
}

}  // namespace

TEST_CASE(
    "verify loops over the published values: pass, fail, missing, synthetic, runtimes and fixed values") {
  VerifyReport report;
  verify_record(verify_fixture(), report);
  REQUIRE(report.cells.size() == 10);  // every published leaf, none of the unpublished ones
  CHECK(find_cell(report, "faust_reg", "dgm", "map").status == VerifyStatus::pass);  // |0.370 − 0.361| ≤ 0.02
  CHECK(find_cell(report, "faust_reg", "dgm", "top1").status == VerifyStatus::fail);  // |0.45 − 0.5| > 0.02
  CHECK(find_cell(report, "faust_reg", "hks", "map").status == VerifyStatus::fail);
  // A spread is compared within a fraction of its value: 0.014 vs 0.010 is within 50 %, not ±0.02 by luck.
  const VerifyCell& spread = find_cell(report, "faust_reg", "dgm", "map_std");
  CHECK(spread.status == VerifyStatus::pass);
  CHECK(*spread.tolerance == doctest::Approx(0.005));
  CHECK(spread.kind == "spread");
  CHECK(find_cell(report, "faust_reg", "dgm", "seconds_per_shape").status == VerifyStatus::informational);
  CHECK(find_cell(report, "faust_reg", "dgm", "runs").status == VerifyStatus::fixed);
  // Published but not reproduced: the record's own words, a mistyped key, a dataset left out.
  const VerifyCell& text = find_cell(report, "faust_reg", "wks", "map");
  CHECK(text.status == VerifyStatus::missing);
  CHECK(text.note == "not available: needs DINOv2 features");
  const VerifyCell& typo = find_cell(report, "faust_reg", "sihks", "mAP");
  CHECK(typo.status == VerifyStatus::missing);
  CHECK(typo.note.find("mistyped") != std::string::npos);
  const VerifyCell& left_out = find_cell(report, "kids", "dgm", "map");
  CHECK(left_out.status == VerifyStatus::missing);
  CHECK(left_out.note.find("left out") != std::string::npos);
  // The synthetic stand-in is shown, never passed, even with the published number reproduced exactly.
  const VerifyCell& synthetic = find_cell(report, "tosca", "dgm", "map");
  CHECK(synthetic.status == VerifyStatus::synthetic);
  CHECK(synthetic.within_tolerance);
  CHECK(report.count(VerifyStatus::pass) == 2);
  CHECK(report.count(VerifyStatus::fail) == 2);
  CHECK(report.count(VerifyStatus::missing) == 3);
  CHECK_FALSE(report.passed());
  const std::string md = render_verify_markdown(report);
  CHECK(md.find("| `tab:fair-vlad` | 2 | 2 | 3 | 0 | 1 | 1 | 1 |") != std::string::npos);
  CHECK(render_verify_text(report).find("2 pass, 2 fail, 3 missing") != std::string::npos);

  // Missing cells alone fail --strict: the failed ones removed, it still does not pass.
  nlohmann::json only_missing = verify_fixture();
  only_missing["published"]["faust_reg"].erase("hks");
  only_missing["published"]["faust_reg"]["dgm"].erase("top1");
  VerifyReport strict;
  verify_record(only_missing, strict);
  CHECK(strict.count(VerifyStatus::fail) == 0);
  CHECK_FALSE(strict.passed());
  only_missing["published"].erase("kids");
  only_missing["published"]["faust_reg"].erase("wks");
  only_missing["published"]["faust_reg"].erase("sihks");
  VerifyReport clean;
  verify_record(only_missing, clean);
  CHECK(clean.passed());
}

TEST_CASE(
    "verify: a column filled by another dataset is a stand-in with its delta, never a pass, and planted "
    "values compare") {
  nlohmann::json record = verify_fixture();
  // role=other: faust_reg filled by an imported set whose manifest names no paper dataset.
  record["datasets"][0] = {{"role", "faust_reg"},
                           {"name", "mine"},
                           {"available", true},
                           {"synthetic", false},
                           {"paper_dataset", ""}};
  VerifyReport report;
  verify_record(record, report);
  const VerifyCell& cell = find_cell(report, "faust_reg", "dgm", "map");
  CHECK(cell.status == VerifyStatus::stand_in);
  CHECK(cell.within_tolerance);  // its value is within tolerance, and it is still not a pass
  CHECK(cell.note == "mine for faust_reg, within tolerance");
  CHECK(render_verify_text(report).find("stand-in (mine for faust_reg, within tolerance)") !=
        std::string::npos);
  CHECK(report.count(VerifyStatus::pass) == 0);
  CHECK(render_verify_text(report).find("+0.0090") != std::string::npos);  // the delta is shown
  // Another paper dataset in the column (tosca_r for tosca) is a stand-in too.
  record["datasets"][0]["paper_dataset"] = "tosca";
  VerifyReport other;
  verify_record(record, other);
  CHECK(find_cell(other, "faust_reg", "dgm", "map").status == VerifyStatus::stand_in);
  // A config copy that names the dataset its values were planted on is compared on it.
  record["published_on"] = {{"tosca", "synth_tosca"}};
  VerifyReport planted;
  verify_record(record, planted);
  CHECK(find_cell(planted, "tosca", "dgm", "map").status == VerifyStatus::pass);
  CHECK(find_cell(planted, "faust_reg", "dgm", "map").status == VerifyStatus::stand_in);
}

TEST_CASE("tolerances: shared kinds, a table's tolerance and its own block, exact keys before globs") {
  TempDir dir;
  std::ofstream(dir.path / "tolerances.yaml")
      << "default_kind: score\n"
         "kinds:\n  score: {absolute: 0.02}\n  spread: {relative: 0.5}\n"
         "  runtime: {informational: true}\n  count: {exact: true}\n"
         "keys:\n  \"*_std\": spread\n  top1_std: count\n  seconds_per_shape: runtime\n";
  const ConfigNode config =
      ConfigNode::parse("tolerance: 0.05\ntolerances: {kinds: {spread: {relative: 0.25}}}\n", "t.yaml");
  const nlohmann::json t = resolve_tolerances(dir.path, config);
  CHECK(*tolerance_rule(t, "map").accepted(0.5) == doctest::Approx(0.05));      // the table's tolerance
  CHECK(*tolerance_rule(t, "map_std").accepted(0.2) == doctest::Approx(0.05));  // 25 % of 0.2
  CHECK(*tolerance_rule(t, "top1_std").accepted(0.2) == 0.0);  // exact key wins over the glob
  CHECK_FALSE(tolerance_rule(t, "seconds_per_shape").accepted(1.0));
  CHECK(tolerance_rule(t, "map_std").text(0.2) == "±25% (0.05)");
  CHECK_THROWS_AS(
      resolve_tolerances(dir.path, ConfigNode::parse("tolerances: {keys: {map: nonsense}}\n", "u.yaml")),
      ConfigError);
  CHECK_THROWS_AS(
      resolve_tolerances(
          dir.path, ConfigNode::parse("tolerances: {kinds: {x: {absolute: 1, relative: 1}}}\n", "v.yaml")),
      ConfigError);
}

TEST_CASE("verify names the convention that comes nearest a failed fair-VLAD cell") {
  VerifyReport report;
  verify_record(nlohmann::json::parse(R"({"label": "tab:fair-vlad", "tolerance": 0.02,
      "published": {"faust_reg": {"DGM": {"map": 0.360}, "HKS": {"map": 0.297}}},
      "datasets": [{"role": "faust_reg", "name": "faust_reg", "available": true, "paper_dataset": "faust_reg"}],
      "values": {"faust_reg": {
      "DGM": {"dataset": "faust_reg", "reproduced": {"map": 0.300}},
      "HKS": {"dataset": "faust_reg", "reproduced": {"map": 0.200}}}}})"),
                report);
  const nlohmann::json conventions =
      nlohmann::json::parse(R"({"label": "tab:conventions", "values": {"faust_reg": {
      "sign_of_L": {"reproduced": {"method": "DGM", "used": {"map": 0.300}, "alternative": {"map": 0.340, "setting": "as written"}}},
      "zscore_scope": {"reproduced": {"method": "DGM", "used": {"map": 0.300}, "alternative": {"map": 0.365, "setting": "dataset"}}},
      "hks_grid": {"reproduced": {"method": "HKS", "used": {"map": 0.200}, "alternative": {"map": 0.100, "setting": "fixed"}}}}}})");
  annotate_nearest_conventions(report, conventions);
  REQUIRE(report.cells.size() == 2);
  for (const auto& cell : report.cells) {
    CAPTURE(cell.row);
    if (cell.row == "DGM") CHECK(cell.note == "nearest convention: zscore_scope = dataset: 0.3650");
    if (cell.row == "HKS")
      CHECK(cell.note.empty());  // the alternative is further from the paper than the used setting
  }
}

TEST_CASE("assemble_paper replaces regenerated tables and figures and keeps the rest of the paper verbatim") {
  const std::string paper = R"(\documentclass{article}
\begin{document}
Intro.
\begin{table}[t]
\caption{Published A.}
\label{tab:a}
\begin{tabular}{l}old A\end{tabular}
\end{table}
\begin{table}[t]
\refstepcounter{algorithm}
\label{alg:x}
\begin{tabular}{l}algorithm\end{tabular}
\end{table}
\begin{table*}[!htbp]
\label{tab:b}
\begin{tabular}{l}old B\end{tabular}
\end{table*}
\begin{figure}[t]
  \includegraphics[width=\linewidth]{ }
  \caption{F.}
  \label{fig:f}
\end{figure}
\begin{figure}[t]
  \includegraphics{ }
  \label{fig:g}
\end{figure}
Outro.
\end{document}
)";
  std::vector<std::pair<std::string, std::string>> asked;
  const PaperAssembly assembly =
      assemble_paper(paper, "paper.tex", [&](const std::string& label, const std::string& kind) {
        asked.emplace_back(label, kind);
        std::optional<std::string> file;
        if (label == "tab:a") file = "../tables/tab_a.tex";
        if (label == "fig:f") file = "../figures/fig_f.pdf";
        return file;
      });
  // The algorithm float is not a paper table: it is never asked about and stays as it is.
  CHECK(asked == std::vector<std::pair<std::string, std::string>>{
                     {"tab:a", "table"}, {"tab:b", "table"}, {"fig:f", "figure"}, {"fig:g", "figure"}});
  CHECK(assembly.replaced == std::vector<std::string>{"tab:a", "fig:f"});
  CHECK(assembly.kept == std::vector<std::string>{"tab:b", "fig:g"});
  const std::string& tex = assembly.tex;
  CHECK(tex.find("\\input{../tables/tab_a.tex}") != std::string::npos);
  CHECK(tex.find("old A") == std::string::npos);  // the whole published float is replaced
  CHECK(tex.find("Published A.") == std::string::npos);
  CHECK(tex.find("\\begin{tabular}{l}old B\\end{tabular}") != std::string::npos);
  CHECK(tex.find("\\refstepcounter{algorithm}\n\\label{alg:x}") != std::string::npos);
  CHECK(tex.find("\\includegraphics[width=\\linewidth]{../figures/fig_f.pdf}") != std::string::npos);
  CHECK(tex.find("\\caption{F.}") != std::string::npos);  // a figure keeps its caption
  CHECK(tex.find("fig:g: not regenerated") != std::string::npos);
  CHECK(tex.find("\\includegraphics{ }") == std::string::npos);  // no empty file name is left to fail
  CHECK(tex.find("Outro.\n\\end{document}") != std::string::npos);
  CHECK(tex.substr(0, 40) == paper.substr(0, 40));

  CHECK_THROWS_WITH_AS(
      assemble_paper("\\begin{table}\\label{tab:a}", "broken.tex",
                     [](const std::string&, const std::string&) { return std::optional<std::string>(); }),
      doctest::Contains("broken.tex: \\begin{table} at offset 0 is never closed"), InvalidInputError);
}
