// Tests of the pipeline glue across tables (src/repro methods and protocols, the summary tables).
// The workspace's own tests are in repro_test.cpp, the encoding's in aggregate_test.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "experiments.h"
#include "experiments_support.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "repro/config.h"
#include "repro/methods.h"
#include "repro/protocols.h"
#include "repro/record.h"
#include "repro/registry.h"
#include "repro/verify.h"
#include "repro/workspace.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace pr;
using namespace pr::test;

TEST_CASE("descriptor specs: defaults are filled in, unknown keys are rejected with a hint") {
  const DescriptorSpec dgm = spec_from_yaml("family: dgm\nheat: {system: paper, scales: [0.01, 0.05]}\n");
  CHECK(dgm.dgm().heat.system == HeatSystem::paper);
  CHECK(dgm.dgm().heat.scales.size() == 2);
  CHECK(dgm.dgm().seed_count == 24);
  CHECK(dgm.raw_key_json()["heat"]["system"] == "paper");
  CHECK_THROWS_WITH_AS(spec_from_yaml("family: dgm\nheat: {sytem: paper}\n"), doctest::Contains("sytem"),
                       ConfigError);
  CHECK_THROWS_AS(spec_from_yaml("family: hks\nspectrum: {shift: 0.5}\n"), ConfigError);
  // The normalisation is not part of the raw-descriptor key: both share one cache entry.
  const DescriptorSpec a = spec_from_yaml("family: hks\nnormalization: none\n");
  const DescriptorSpec b = spec_from_yaml("family: hks\nnormalization: per_shape\n");
  CHECK(a.raw_key_json() == b.raw_key_json());
  CHECK(a.to_json() != b.to_json());
}

// The ablation tables share rows with the main tables by construction (the paper's own numbers
// repeat across them: heat-steps' one-step VLAD row is the fair-VLAD DGM entry, etc.). Equal
// configurations must give bitwise-equal scores, whichever table computes them first.
TEST_CASE("ablation tables agree with the main tables on their shared configurations") {
  register_paper_experiments();
  const fs::path root = scratch("cross-table");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const auto fair = run_and_read("tab:fair-vlad", options, workspace);
  const auto native = run_and_read("tab:native", options, workspace);
  const auto steps =
      run_and_read("tab:heat-steps", options, workspace, with_two_timed_shapes("tab_heat_steps"));
  const auto linear = run_and_read("tab:dgm-linear", options, workspace);
  const auto field_time = run_and_read("tab:field-time", options, workspace);
  const auto moments = run_and_read("tab:moment-tensor", options, workspace);
  const auto heat_method = run_and_read("tab:field-mode-heat-method", options, workspace,
                                        with_two_timed_shapes("tab_field_mode_heat_method"));
  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    const double fair_dgm = reproduced(fair, role, "DGM", {"map"});
    CHECK(reproduced(steps, role, "vlad / 1", {"map"}) == fair_dgm);
    CHECK(reproduced(linear, role, "DGM-NL", {"VLAD", "map"}) == fair_dgm);
    CHECK(reproduced(linear, role, "DGM-NL", {"pooled", "map"}) ==
          reproduced(steps, role, "pooled / 1", {"map"}));
    const double native_vlad = reproduced(native, role, "DGM-VLAD", {"map"});
    CHECK(reproduced(field_time, role, "heat / fixed", {"map"}) == native_vlad);
    CHECK(reproduced(moments, role, "+min/max", {"vlad_map"}) == native_vlad);
    CHECK(reproduced(moments, role, "+min/max", {"pooled_map"}) == reproduced(native, role, "DGM", {"map"}));
    CHECK(reproduced(heat_method, role, "heat_method_geodesic / vlad", {"map"}) ==
          reproduced(field_time, role, "heat_method_geodesic / fixed", {"map"}));
    // The variants are really different descriptors: more steps or another field change the score.
    CHECK(reproduced(steps, role, "vlad / 8", {"map"}) != fair_dgm);
    CHECK(reproduced(field_time, role, "graph_geodesic / fixed", {"map"}) != native_vlad);
    CHECK(reproduced(linear, role, "DGM-Linear", {"VLAD", "map"}) != fair_dgm);
    // Tensor delta is the difference of the two pooled runs it names.
    const double delta = reproduced(moments, role, "mean+var", {"tensor_delta"});
    CHECK(delta == reproduced(moments, role, "mean+var", {"pooled_map_with_tensor"}) -
                       reproduced(moments, role, "mean+var", {"pooled_map"}));
  }
}

TEST_CASE("tab:extended-timing reports each method's computed local dimension and a runtime") {
  register_paper_experiments();
  const fs::path root = scratch("extended-timing");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::ifstream in(default_experiments_dir() / "tab_extended_timing.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("shapes: 10"), 10, "shapes: 1");
  const auto values = run_and_read("tab:extended-timing", options, workspace, yaml);
  const std::map<std::string, double> dims = {
      {"GMSD-HKS", 6}, {"GMSD-WKS", 6}, {"HKS-Cheb", 4}, {"HKS-Pad\\'e", 4}, {"HKS-MR proxy", 24}};
  for (const std::string role : {"faust_reg", "tosca"})
    for (const auto& [method, dim] : dims) {
      CAPTURE(method);
      CHECK(reproduced(values, role, method, {"local_dim"}) == dim);
      CHECK(reproduced(values, role, method, {"seconds_per_shape"}) > 0.0);
    }
}

TEST_CASE(
    "tab:efficiency's published runtimes are keyed like its record: shown beside the measured ones, none "
    "missing") {
  register_paper_experiments();
  const fs::path root = scratch("efficiency-verify");
  RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::ifstream in(default_experiments_dir() / "tab_efficiency.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto at = yaml.find("shapes: 20");
  REQUIRE(at != std::string::npos);
  yaml.replace(at, 10, "shapes: 1");
  // Planted on the synthetic FAUST column: a compared runtime is informational, never a pass.
  yaml += "\npublished_on: {faust_reg: synth_faust_reg}\n";
  options.config = root / "tab_efficiency.yaml";
  fs::create_directories(root);
  std::ofstream(*options.config) << yaml;
  const RunResult result = run_experiment("tab:efficiency", options, workspace);
  std::ifstream record_in(result.json);
  VerifyReport report;
  verify_record(nlohmann::json::parse(record_in), report);
  CHECK(report.cells.size() == 16);  // 4 datasets x 4 methods, every published runtime walked
  int shown = 0;
  for (const VerifyCell& cell : report.cells) {
    CAPTURE(cell.role);
    CAPTURE(cell.row);
    CAPTURE(cell.note);
    CHECK(cell.key == "seconds_per_shape");
    CHECK(cell.note.find("mistyped") == std::string::npos);  // the key mismatch that made all 16 missing
    if (cell.role == "faust_reg" || cell.role == "tosca") {
      ++shown;
      REQUIRE(cell.reproduced);
      CHECK(*cell.reproduced > 0.0);
      CHECK(cell.status ==
            (cell.role == "faust_reg" ? VerifyStatus::informational : VerifyStatus::synthetic));
    } else {
      CHECK(cell.status == VerifyStatus::missing);  // kids / shrec20b are not on this machine
    }
  }
  CHECK(shown == 8);
  CHECK(report.count(VerifyStatus::pass) == 0);
  CHECK(report.count(VerifyStatus::fail) == 0);
}

TEST_CASE("codebook protocols: repeat, transfer and split-fit agree with tab:fair-vlad where they coincide") {
  register_paper_experiments();
  const fs::path root = scratch("codebook-protocols");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const auto fair = run_and_read("tab:fair-vlad", options, workspace);
  const auto repeat = run_and_read("tab:vlad-repeat", options, workspace);
  const auto transfer = run_and_read("tab:codebook-transfer", options, workspace);
  const auto split = run_and_read("tab:split-codebook-protocol", options, workspace);
  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    // Codebook seed 13 is the first repeat: exactly the fair-VLAD codebook.
    for (const std::string method : {"DGM", "WKS", "HKS"})
      CHECK(repeat[role][method]["reproduced"]["map_per_seed"][0].get<double>() ==
            reproduced(fair, role, method, {"map"}));
    const auto& seeds = repeat[role]["DGM"]["reproduced"]["map_per_seed"];
    CHECK(seeds.size() == 5);
    CHECK(reproduced(repeat, role, "DGM", {"map_std"}) > 0.0);  // different seeds, different codebooks
    for (const std::string method : {"DGM", "HKS", "SI-HKS", "WKS"})
      CHECK(reproduced(split, role, "VLAD / " + method, {"all_fit_map"}) ==
            reproduced(fair, role, method, {"map"}));
    CHECK(reproduced(split, role, "VLAD / DGM", {"split_fit_map"}) !=
          reproduced(split, role, "VLAD / DGM", {"all_fit_map"}));
  }
  // Transfer: the in-domain column is tab:fair-vlad's DGM; the FAUST codebook scores differently.
  CHECK(reproduced(transfer, "tosca", "DGM", {"in_domain_map"}) == reproduced(fair, "tosca", "DGM", {"map"}));
  CHECK(reproduced(transfer, "tosca", "DGM", {"transfer_map"}) !=
        reproduced(transfer, "tosca", "DGM", {"in_domain_map"}));
  CHECK(reproduced(transfer, "tosca", "DGM", {"transfer_gap"}) ==
        reproduced(transfer, "tosca", "DGM", {"in_domain_map"}) -
            reproduced(transfer, "tosca", "DGM", {"transfer_map"}));
  CHECK_FALSE(transfer.contains("kids"));  // not prepared here: the row says n/a, nothing is recorded
  // The stratified split gives every class at least one fitting and one evaluated shape.
  std::ifstream record_file(options.output_dir / "tables" / "tab_split_codebook_protocol.json");
  const auto record = nlohmann::json::parse(record_file);
  for (const std::string name : {"synth_faust_reg", "synth_tosca"}) {
    const Manifest& dataset = workspace.dataset(name);
    const std::vector<int> labels = dataset.label_indices();
    std::map<int, std::pair<int, int>> per_class;  // fit, evaluation
    for (int i : record["splits"][name]["fit"]) ++per_class[labels[static_cast<std::size_t>(i)]].first;
    for (int i : record["splits"][name]["evaluation"])
      ++per_class[labels[static_cast<std::size_t>(i)]].second;
    for (const auto& [label, counts] : per_class) {
      CHECK(counts.first >= 1);
      if (counts.first + counts.second >= 2) CHECK(counts.second >= 1);  // a singleton class is fit-only
    }
  }
}

TEST_CASE("tab:protocol-cascade is computed from the other tables' records and fig:protocol-audit draws it") {
  register_paper_experiments();
  const fs::path root = scratch("cascade");
  RunOptions options = small_benchmark_run(root);
  options.experiments_dir = experiments_copy(root, {{"tab_heat_steps", {"shapes: 10", "shapes: 1"}}});
  Workspace workspace(options.workspace);
  // The dependencies run with their own configs (here: copies with heat-steps timing one shape).
  const auto cascade = run_and_read("tab:protocol-cascade", options, workspace);
  const auto read_record = [&](const std::string& module) {
    std::ifstream in(options.output_dir / "tables" / (module + ".json"));
    return nlohmann::json::parse(in)["values"];
  };
  const auto steps = read_record("tab_heat_steps");
  const auto extended = read_record("tab_extended_baselines");
  const auto repeat = read_record("tab_vlad_repeat");
  const auto transfer = read_record("tab_codebook_transfer");
  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    CHECK(reproduced(cascade, role, "aggregation: VLAD - pooling", {"effect"}) ==
          reproduced(steps, role, "vlad / 1", {"map"}) - reproduced(steps, role, "pooled / 1", {"map"}));
    CHECK(reproduced(cascade, role, "input signal: GMSD-HKS - DGM", {"effect"}) ==
          reproduced(extended, role, "GMSD-HKS", {"map"}) - reproduced(extended, role, "DGM", {"map"}));
    CHECK(reproduced(cascade, role, "heat steps: best - one-step", {"effect"}) >= 0.0);
    CHECK(reproduced(cascade, role, "codebook repeat std.", {"effect"}) ==
          reproduced(repeat, role, "DGM", {"map_std"}));
  }
  CHECK(reproduced(cascade, "tosca", "codebook transfer drop", {"effect"}) ==
        -reproduced(transfer, "tosca", "DGM", {"transfer_gap"}));
  CHECK_FALSE(cascade["faust_reg"].contains("codebook transfer drop"));
  // The figure reuses the cascade run of this process and draws one box per cascade stage.
  const RunResult figure = run_experiment("fig:protocol-audit", options, workspace);
  CHECK(fs::file_size(options.output_dir / "figures" / "fig_protocol_audit.pdf") > 1000);
  CHECK(fs::file_size(options.output_dir / "figures" / "fig_protocol_audit.png") > 1000);
  std::ifstream in(figure.json);
  const auto values = nlohmann::json::parse(in)["values"];
  CHECK(values["stages"].size() == protocol_cascade().size());
  CHECK(values["effects"].size() == 9);  // 4 factors x 2 datasets + the TOSCA transfer drop
}

TEST_CASE("protocol_cascade names keys that the paper configs really have") {
  const ConfigNode library = ConfigNode::load_file(default_experiments_dir() / "descriptors.yaml");
  const ConfigNode fair = ConfigNode::load_file(default_experiments_dir() / "tab_fair_vlad.yaml");
  const DescriptorSpec dgm = parse_descriptor_spec(library["dgm"]);
  const nlohmann::json dgm_json = dgm.to_json();
  const nlohmann::json aggregation = fair["aggregation"].to_json();
  for (const CascadeStage& stage : protocol_cascade()) {
    CAPTURE(stage.name);
    CHECK(fs::exists(fs::path(PR_SOURCE_DIR) / stage.code));
    for (const auto& key : stage.descriptor_keys) CHECK((dgm_json.contains(key) || key == "family"));
    for (const auto& key : stage.aggregation_keys) CHECK(aggregation.contains(key));
  }
}

TEST_CASE(
    "robustness: a frozen encoder on identity perturbations reproduces the clean mAP and drops are "
    "deterministic") {
  register_paper_experiments();
  const fs::path root = scratch("robustness");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const std::string block =
      "perturbations:\n  - {kind: partial, severities: [1.0]}\n  - {kind: noise, severities: [0.0, 0.01]}\n"
      "  - {kind: decimation, severities: [0.8]}\n";
  const std::string yaml = with_perturbations("tab_robustness_full_grid", block);
  const auto first = run_and_read("tab:robustness-full-grid", options, workspace, yaml);
  for (const std::string role : {"faust_reg", "tosca"})
    for (const std::string method : {"DGM-VLAD", "HKS-VLAD", "WKS-VLAD"}) {
      CAPTURE(role);
      CAPTURE(method);
      CHECK(reproduced(first, role, "partial / 1.000", {method, "drop"}) == 0.0);
      CHECK(reproduced(first, role, "noise / 0.000", {method, "drop"}) == 0.0);
      CHECK(reproduced(first, role, "noise / 0.010", {method, "drop"}) != 0.0);
      const double ratio = reproduced(first, role, "decimation / 0.800", {method, "mean_vertex_ratio"});
      CHECK(ratio == doctest::Approx(0.8).epsilon(0.02));
    }
  // Perturbing again without any cache gives the same meshes (per-shape seed streams).
  WorkspaceOptions uncached = options.workspace;
  uncached.use_cache = false;
  Workspace other(uncached);
  for (const std::string name : {"synth_faust_reg", "synth_tosca"}) {
    const Manifest& a = workspace.dataset(name);
    const Manifest& b = other.dataset(name);
    for (const std::size_t index : {std::size_t{0}, a.shapes.size() - 1}) {
      const Perturbation noise{PerturbationKind::noise, 0.01, 13};
      CHECK(mesh_hash(workspace.perturbed_mesh(a, index, noise)) ==
            mesh_hash(other.perturbed_mesh(b, index, noise)));
      const Perturbation cut{PerturbationKind::partial, 0.8, 13};
      CHECK(mesh_hash(workspace.perturbed_mesh(a, index, cut)) ==
            mesh_hash(other.perturbed_mesh(b, index, cut)));
      // `perturbed_scale: none` keeps the cut mesh in the clean shape's frame: 80 % of its unit area.
      CHECK(surface_area(workspace.perturbed_mesh(a, index, cut)) == doctest::Approx(1.0));
      Perturbation unscaled = cut;
      unscaled.rescale_to_unit_area = false;
      CHECK(surface_area(workspace.perturbed_mesh(a, index, unscaled)) == doctest::Approx(0.8).epsilon(0.05));
    }
  }
  // The perturbed shapes' normalisation: skipped or with the clean shapes' statistics, DGM's drops
  // move (it is z-scored per shape); HKS and WKS are not normalised, so theirs stay.
  for (const std::string reading : {"skipped", "clean_shape"}) {
    CAPTURE(reading);
    RunOptions changed = options;
    changed.overrides = {parse_config_override("perturbed_normalization=" + reading)};
    const auto other_run = run_and_read("tab:robustness-full-grid", changed, workspace, yaml);
    CHECK(reproduced(other_run, "faust_reg", "partial / 1.000", {"HKS-VLAD", "drop"}) == 0.0);
    CHECK(reproduced(other_run, "faust_reg", "decimation / 0.800", {"HKS-VLAD", "drop"}) ==
          reproduced(first, "faust_reg", "decimation / 0.800", {"HKS-VLAD", "drop"}));
    CHECK(reproduced(other_run, "faust_reg", "decimation / 0.800", {"DGM-VLAD", "drop"}) !=
          reproduced(first, "faust_reg", "decimation / 0.800", {"DGM-VLAD", "drop"}));
  }
}

TEST_CASE(
    "tab:seed-permutation: deterministic seed modes are invariant to vertex reordering, random FPS is not") {
  register_paper_experiments();
  const fs::path root = scratch("seed-permutation");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::string yaml = read_text(default_experiments_dir() / "tab_seed_permutation.yaml");
  yaml.replace(yaml.find("shapes: 10"), 10, "shapes: 2");
  const auto values = run_and_read("tab:seed-permutation", options, workspace, yaml);
  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    for (const std::string mode : {"euclidean_deterministic", "geodesic_deterministic"}) {
      CAPTURE(mode);
      CHECK(reproduced(values, role, mode, {"max_local_rel_l2"}) < 1e-9);
      CHECK(reproduced(values, role, mode, {"min_global_cosine"}) > 1.0 - 1e-9);
    }
    CHECK(reproduced(values, role, "euclidean_random", {"local_rel_l2"}) > 1e-3);
  }
}

TEST_CASE(
    "tab:seed-stability: the deterministic k = 24 row is tab:fair-vlad's DGM, random rows spread over their "
    "starts") {
  register_paper_experiments();
  const fs::path root = scratch("seed-stability");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::string yaml = read_text(default_experiments_dir() / "tab_seed_stability.yaml");
  yaml.replace(yaml.find("counts: [8, 16, 24, 32]"), 23, "counts: [24]");
  yaml.replace(yaml.find("counts: [16, 24]"), 16, "counts: [24]");
  const auto fair = run_and_read("tab:fair-vlad", options, workspace);
  const auto values = run_and_read("tab:seed-stability", options, workspace, yaml);
  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    CHECK(reproduced(values, role, "euclidean_deterministic / 24", {"map"}) ==
          reproduced(fair, role, "DGM", {"map"}));
    CHECK(reproduced(values, role, "euclidean_random / 24", {"runs"}) == (role == "faust_reg" ? 5 : 3));
    CHECK(reproduced(values, role, "euclidean_random / 24", {"std"}) > 0.0);
    CHECK(reproduced(values, role, "geodesic_deterministic / 24", {"runs"}) == 1);
  }
}

TEST_CASE(
    "fig:native-fair shows the tab:native and tab:fair-vlad values, fig:dimensionality meets tab:fair-vlad "
    "at 96") {
  register_paper_experiments();
  const fs::path root = scratch("native-fair");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const auto native = run_and_read("tab:native", options, workspace);
  const auto fair = run_and_read("tab:fair-vlad", options, workspace);
  const auto figure = run_and_read("fig:native-fair", options, workspace);
  const std::vector<std::pair<std::string, std::string>> categories = {
      {"DGM", "DGM-VLAD"}, {"HKS", "HKS"}, {"WKS", "WKS"}, {"SI-HKS", "SI-HKS"}};
  for (const std::string role : {"faust_reg", "tosca"})
    for (const auto& [name, native_row] : categories) {
      CAPTURE(name);
      CHECK(reproduced(figure, role, name, {"native"}) == reproduced(native, role, native_row, {"map"}));
      CHECK(reproduced(figure, role, name, {"fair"}) == reproduced(fair, role, name, {"map"}));
    }
  const std::string csv = read_text(options.output_dir / "figures" / "fig_native_fair.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 4 * 2);  // header + panels x methods x series
  std::string yaml = read_text(default_experiments_dir() / "fig_dimensionality.yaml");
  yaml.replace(yaml.find("dimensions: [8, 16, 32, 48, 64, 96, 128]"), 40, "dimensions: [4, 96]");
  const auto dimensionality = run_and_read("fig:dimensionality", options, workspace, yaml);
  for (const std::string role : {"faust_reg", "tosca"}) {
    const auto& points = dimensionality[role]["DGM"]["reproduced"];
    REQUIRE(points.size() == 2);
    CHECK(points[0]["effective_dimension"].get<int>() == 4);
    CHECK(points[1]["map"].get<double>() == reproduced(fair, role, "DGM", {"map"}));
  }
  CHECK(fs::exists(options.output_dir / "figures" / "fig_dimensionality.pdf"));
  CHECK(fs::exists(options.output_dir / "figures" / "fig_dimensionality.png"));
}

TEST_CASE("tab:positioning derives eig.? and seed? from the descriptor specs and rejects a wrong claim") {
  register_paper_experiments();
  const fs::path root = scratch("positioning");
  RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const auto values = run_and_read("tab:positioning", options, workspace);
  CHECK(values["families"]["DGM (this work)"]["seed"] == "yes");
  CHECK(values["families"]["DGM (this work)"]["derived"] == true);
  CHECK(values["families"]["HKS / SI-HKS / WKS"]["eig"] == "yes");
  CHECK(values["families"]["Geodesic distribution / eccentricity descriptors"]["derived"] == false);
  std::string yaml = read_text(default_experiments_dir() / "tab_positioning.yaml");
  const auto at = yaml.find("    seed: \"no\"\n    role: canonical");
  REQUIRE(at != std::string::npos);
  yaml.replace(at, 14, "    seed: \"yes\"");
  CHECK_THROWS_WITH_AS(run_and_read("tab:positioning", options, workspace, yaml),
                       doctest::Contains("hks is not seed-conditioned"), ConfigError);
}

TEST_CASE("tab:conventions: the used setting is tab:fair-vlad's run, the delta is alternative minus used") {
  register_paper_experiments();
  const fs::path root = scratch("conventions");
  RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  // Two conventions only (the full list extracts every alternative descriptor).
  std::string yaml = read_text(default_experiments_dir() / "tab_conventions.yaml");
  const auto cut = yaml.find("  - key: zscore_scope");
  const auto resume = yaml.find("  - key: spectral_zscore");
  REQUIRE(cut != std::string::npos);
  REQUIRE(resume != std::string::npos);
  yaml.erase(cut, resume - cut);
  const auto conventions = run_and_read("tab:conventions", options, workspace, yaml);
  const auto fair = run_and_read("tab:fair-vlad", options, workspace);
  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    CHECK(reproduced(conventions, role, "sign_of_L", {"used", "map"}) ==
          reproduced(fair, role, "DGM", {"map"}));
    CHECK(reproduced(conventions, role, "spectral_zscore", {"used", "map"}) ==
          reproduced(fair, role, "WKS", {"map"}));
    for (const std::string key : {"sign_of_L", "spectral_zscore"})
      CHECK(reproduced(conventions, role, key, {"delta_map"}) ==
            reproduced(conventions, role, key, {"alternative", "map"}) -
                reproduced(conventions, role, key, {"used", "map"}));
    // The two signs of L give different descriptors, so (almost surely) different mAP.
    CHECK(reproduced(conventions, role, "sign_of_L", {"alternative", "map"}) !=
          reproduced(conventions, role, "sign_of_L", {"used", "map"}));
  }
}

namespace {
std::string three_decimals(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", value);
  return text;
}
}  // namespace

TEST_CASE("tab:negative-insights writes its observations from the source tables' records") {
  register_paper_experiments();
  const fs::path root = scratch("negative-insights");
  RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  // The two rows whose sources are cheap on the small benchmark.
  std::string yaml = read_text(default_experiments_dir() / "tab_negative_insights.yaml");
  const auto keep_from = yaml.find("  multistep:");
  const auto keep_to = yaml.find("  foundation:");
  const auto rows = yaml.find("rows:\n");
  REQUIRE(keep_from != std::string::npos);
  REQUIRE(keep_to != std::string::npos);
  yaml = yaml.substr(0, rows + 6) + yaml.substr(keep_from, keep_to - keep_from);
  options.experiments_dir = experiments_copy(root, {{"tab_heat_steps", {"shapes: 10", "shapes: 1"}}});
  const auto values = run_and_read("tab:negative-insights", options, workspace, yaml);
  REQUIRE(values["rows"].size() == 2);
  std::ifstream steps_in(options.output_dir / "tables" / "tab_heat_steps.json");
  const auto steps = nlohmann::json::parse(steps_in)["values"];
  std::ifstream linear_in(options.output_dir / "tables" / "tab_dgm_linear.json");
  const auto linear = nlohmann::json::parse(linear_in)["values"];
  const std::string multistep = values["rows"]["multistep"]["observation"];
  const std::string whitening = values["rows"]["linear_whitening"]["observation"];
  // Every number quoted is the source record's, to the printed precision.
  for (const std::string step : {"1", "2", "4", "8"})
    CHECK(multistep.find(three_decimals(reproduced(steps, "faust_reg", "vlad / " + step, {"map"}))) !=
          std::string::npos);
  // The multistep row agrees only when both claims hold, each on its own column: one step best on
  // faust_reg and a non-monotonic curve on tosca.
  std::map<std::string, std::vector<double>> curves;
  for (const std::string role : {"faust_reg", "tosca"})
    for (const std::string step : {"1", "2", "4", "8"})
      curves[role].push_back(reproduced(steps, role, "vlad / " + step, {"map"}));
  const auto& faust = curves["faust_reg"];
  const auto& tosca = curves["tosca"];
  const bool one_step_best = std::max_element(faust.begin(), faust.end()) == faust.begin();
  const bool rises = std::adjacent_find(tosca.begin(), tosca.end(), std::less<>()) != tosca.end();
  const bool falls = std::adjacent_find(tosca.begin(), tosca.end(), std::greater<>()) != tosca.end();
  CHECK(values["rows"]["multistep"]["agrees_with_paper"].get<bool>() == (one_step_best && rises && falls));
  const double with_linear = reproduced(linear, "tosca", "DGM-Linear", {"VLAD", "map"});
  const double with_nonlinear = reproduced(linear, "tosca", "DGM-NL", {"VLAD", "map"});
  CHECK(whitening.find("tosca VLAD: DGM-Linear " + three_decimals(with_linear) + " vs DGM-NL " +
                       three_decimals(with_nonlinear) +
                       (with_linear > with_nonlinear ? " (improves)" : " (does not improve)")) !=
        std::string::npos);
}
