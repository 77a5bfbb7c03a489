#pragma once
// Helpers shared by the experiment test files (tests/experiments*_test.cpp): scratch folders, the
// small built-in benchmark, running one table in-process and reading its record, YAML edits.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/log.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "repro/config.h"
#include "repro/methods.h"
#include "repro/registry.h"
#include "repro/workspace.h"
#include "test_meshes.h"

namespace pr::test {

namespace fs = std::filesystem;

inline fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PR_BINARY_DIR) / "test-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A scratch folder that several test cases of one binary share. ctest runs every case as its own
// process, in parallel, so the folder is private to this process (a shared name would be wiped by
// one case while another writes into it) and removed when the process ends.
inline fs::path process_scratch(const std::string& name) {
  struct RemoveAtExit {
    fs::path dir;
    ~RemoveAtExit() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  };
  static std::map<std::string, RemoveAtExit> folders;
  auto [where, created] = folders.try_emplace(name);
  if (created) where->second.dir = scratch(name + "." + std::to_string(::getpid()));
  return where->second.dir;
}

// A small prepared dataset: ellipsoids of two aspect ratios ("class" a and b), 3 each.
inline Manifest write_ellipsoid_dataset(const fs::path& root) {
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

inline DescriptorSpec spec_from_yaml(const std::string& yaml) {
  return parse_descriptor_spec(ConfigNode::parse(yaml, "test.yaml"));
}

// The small built-in benchmark (as `--synthetic-size small`), shared by the cross-table checks.
inline RunOptions small_benchmark_run(const fs::path& root) {
  set_quiet(true);  // progress lines would drown the test report
  RunOptions options;
  options.workspace.cache_root = root / "cache";
  options.workspace.data_root = root / "data";
  options.workspace.synthetic.faust_subjects = 3;
  options.workspace.synthetic.faust_poses = 3;
  options.workspace.synthetic.tosca_shapes = 18;
  options.output_dir = root / "out";
  options.experiments_dir = default_experiments_dir();
  return options;
}

inline nlohmann::json run_and_read(const std::string& label, RunOptions options, Workspace& workspace,
                                   const std::optional<std::string>& config_text = std::nullopt) {
  if (config_text) {
    const fs::path path = options.output_dir / "configs" / (label.substr(4) + ".yaml");
    fs::create_directories(path.parent_path());
    std::ofstream(path) << *config_text;
    options.config = path;
  }
  const RunResult result = run_experiment(label, options, workspace);
  std::ifstream in(result.json);
  return nlohmann::json::parse(in)["values"];
}

// The experiment's own YAML with the timed shapes cut to two (timings are not what is checked here).
inline std::string with_two_timed_shapes(const std::string& module) {
  std::ifstream in(default_experiments_dir() / (module + ".yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto at = yaml.find("shapes: 10");
  REQUIRE(at != std::string::npos);
  yaml.replace(at, 10, "shapes: 2");
  return yaml;
}

inline double reproduced(const nlohmann::json& values, const std::string& role, const std::string& row,
                         const std::vector<std::string>& path) {
  const nlohmann::json* node = &values.at(role).at(row).at("reproduced");
  for (const auto& key : path) node = &node->at(key);
  return node->get<double>();
}

// A copy of experiments/ under root with text replacements applied to some YAMLs, so tables that
// run their dependencies with "their own" configs can be made quick in a test.
inline fs::path experiments_copy(const fs::path& root,
                                 const std::map<std::string, std::pair<std::string, std::string>>& edits) {
  const fs::path dir = root / "experiments";
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(default_experiments_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const auto edit = edits.find(entry.path().stem().string());
    if (edit != edits.end()) {
      const auto at = yaml.find(edit->second.first);
      REQUIRE(at != std::string::npos);
      yaml.replace(at, edit->second.first.size(), edit->second.second);
    }
    std::ofstream(dir / entry.path().filename()) << yaml;
  }
  return dir;
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The experiment's YAML with its `perturbations:` block replaced (the grid is too slow for a test).
inline std::string with_perturbations(const std::string& module, const std::string& block) {
  std::string yaml = read_text(default_experiments_dir() / (module + ".yaml"));
  const auto start = yaml.find("perturbations:\n");
  const auto end = yaml.find("seed: 13", start);
  REQUIRE(start != std::string::npos);
  REQUIRE(end != std::string::npos);
  yaml.replace(start, end - start, block);
  return yaml;
}

}  // namespace pr::test
