// The descriptor–solver contract tables (tab:spectral-compressibility, tab:csas-extended,
// tab:symmetry-side) on the small built-in benchmark (3 subjects × 3 poses, shared topology,
// identity ground truth, side/ labels), each on a cut-down config.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <string>

#include "core/errors.h"
#include "experiments.h"
#include "experiments_support.h"

using namespace pr;
using namespace pr::test;

namespace {

struct Bench {
  fs::path root;
  RunOptions options;
  std::unique_ptr<Workspace> workspace;
};

Bench& bench() {
  static Bench b = [] {
    register_paper_experiments();
    Bench made;
    made.root = process_scratch("experiments_contract");
    made.options = small_benchmark_run(made.root);
    made.workspace = std::make_unique<Workspace>(made.options.workspace);
    return made;
  }();
  return b;
}

// The module's own YAML with text edits (each `from` must occur once).
std::string edited(const std::string& module, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string yaml = read_text(default_experiments_dir() / (module + ".yaml"));
  for (const auto& [from, to] : edits) {
    const auto at = yaml.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, from);
    yaml.replace(at, from.size(), to);
  }
  return yaml;
}

// Replaces the `methods:` list (up to the next blank line) by `block`.
std::pair<std::string, std::string> methods_edit(const std::string& module, const std::string& block) {
  const std::string yaml = read_text(default_experiments_dir() / (module + ".yaml"));
  const auto start = yaml.find("\nmethods:\n");
  REQUIRE(start != std::string::npos);
  const auto end = yaml.find("\n\n", start + 1);
  REQUIRE(end != std::string::npos);
  return {yaml.substr(start + 1, end - start - 1), block};
}

const nlohmann::json& entry(const nlohmann::json& values, const std::string& row) {
  return values.at("faust_reg").at(row).at("reproduced");
}

}  // namespace

TEST_CASE(
    "tab:csas-extended: spectral descriptors align across poses, DGM less, and optional rows degrade to "
    "text") {
  Bench& b = bench();
  const std::string config = edited(
      "tab_csas_extended",
      {methods_edit("tab_csas_extended",
                    "methods:\n"
                    "  - {name: WKS, descriptor: wks}\n"
                    "  - {name: HKS, descriptor: hks}\n"
                    "  - {name: DGM, descriptor: dgm}\n"
                    "  - {name: DINOv2 lift, descriptor: no_such_lift_descriptor, needs: DINOv2 features}"),
       {"pairs: 20", "pairs: 3"}});
  const nlohmann::json values = run_and_read("tab:csas-extended", b.options, *b.workspace, config);
  for (const std::string row : {"WKS", "HKS", "DGM"}) {
    const nlohmann::json& r = entry(values, row);
    CAPTURE(row);
    CHECK(r.at("pairs").get<int>() == 3);
    const double r2 = r.at("csas_r2").get<double>(), residual = r.at("relative_residual").get<double>();
    CHECK(r2 <= 1.0);
    CHECK(r.at("train_r2").get<double>() >= r2 - 0.05);  // held-out fit cannot be much better than in-sample
    // Per pair residual² = SS_res/‖Y‖² ≤ SS_res/SS_tot = 1 − R² (SS_tot is taken around the held-out
    // means); averaging keeps it (Jensen: mean(res)² ≤ mean(res²)).
    CHECK(residual * residual <= 1.0 - r2 + 1e-9);
    CHECK(residual > 0.0);
    const double nn = r.at("nn_accuracy").get<double>();
    CHECK(nn >= 0.0);
    CHECK(nn <= 1.0);
    CHECK(std::abs(r.at("direct_cosine").get<double>()) <= 1.0);
  }
  // Shared topology, near-isometric poses: WKS coordinates are nearly a linear function of each other.
  CHECK(entry(values, "WKS").at("csas_r2").get<double>() > 0.9);
  CHECK(entry(values, "WKS").at("direct_cosine").get<double>() > 0.9);
  // The paper's ordering of the contract: DGM's seed-conditioned coordinates align worse than WKS.
  CHECK(entry(values, "DGM").at("csas_r2").get<double>() < entry(values, "WKS").at("csas_r2").get<double>());

  const nlohmann::json& lift = entry(values, "DINOv2 lift");
  CHECK(lift.at("available").get<bool>() == false);
  CHECK(lift.at("text").get<std::string>() == "not available: needs DINOv2 features");
  CHECK(lift.at("reason").get<std::string>().find("no_such_lift_descriptor") != std::string::npos);
  const std::string tex = read_text(b.options.output_dir / "tables" / "tab_csas_extended.tex");
  CHECK(tex.find("not available: needs DINOv2 features") != std::string::npos);

  // A required row with an unknown descriptor is a config error, not a silent "not available".
  const std::string broken = edited(
      "tab_csas_extended",
      {methods_edit("tab_csas_extended", "methods:\n  - {name: X, descriptor: no_such_lift_descriptor}"),
       {"pairs: 20", "pairs: 3"}});
  CHECK_THROWS_AS(run_and_read("tab:csas-extended", b.options, *b.workspace, broken), ConfigError);
}

TEST_CASE("tab:spectral-compressibility: retained energy is a fraction, non-decreasing in k") {
  Bench& b = bench();
  const std::string config =
      edited("tab_spectral_compressibility", {methods_edit("tab_spectral_compressibility",
                                                           "methods:\n"
                                                           "  - {name: HKS, descriptor: hks}\n"
                                                           "  - {name: DGM, descriptor: dgm}"),
                                              {"shapes: 20", "shapes: 3"},
                                              {"ks: [32, 64, 96]", "ks: [8, 24, 48]"},
                                              {"count: 96", "count: 48"}});
  const nlohmann::json values = run_and_read("tab:spectral-compressibility", b.options, *b.workspace, config);
  for (const std::string row : {"HKS", "DGM"}) {
    const nlohmann::json& r = entry(values, row);
    CAPTURE(row);
    CHECK(r.at("shapes").get<int>() == 3);
    const double r8 = r.at("r2_8").get<double>(), r24 = r.at("r2_24").get<double>(),
                 r48 = r.at("r2_48").get<double>();
    CHECK(r8 >= 0.0);
    CHECK(r8 <= r24);
    CHECK(r24 <= r48);
    CHECK(r48 <= 1.0 + 1e-12);
    CHECK(r.at("roughness").get<double>() > 0.0);
  }
  // HKS is built from the 48 eigenfunctions of the same kind of basis: its channels are smooth and
  // mostly low-frequency, so a 48-mode basis keeps most of their energy.
  CHECK(entry(values, "HKS").at("r2_48").get<double>() > 0.5);

  // Config checks: descending band sizes and a basis smaller than the largest k are errors.
  CHECK_THROWS_AS(
      run_and_read("tab:spectral-compressibility", b.options, *b.workspace,
                   edited("tab_spectral_compressibility", {{"ks: [32, 64, 96]", "ks: [64, 32]"}})),
      ConfigError);
  CHECK_THROWS_AS(run_and_read("tab:spectral-compressibility", b.options, *b.workspace,
                               edited("tab_spectral_compressibility", {{"count: 96", "count: 64"}})),
                  ConfigError);
}

TEST_CASE(
    "tab:symmetry-side: side labels from the benchmark's side/ files, and intrinsic WKS stays at chance") {
  Bench& b = bench();
  const std::string config =
      edited("tab_symmetry_side", {methods_edit("tab_symmetry_side",
                                                "methods:\n"
                                                "  - {name: DGM, descriptor: dgm}\n"
                                                "  - {name: WKS, descriptor: wks}\n"
                                                "  - {name: HKS, descriptor: hks}"),
                                   {"shapes: 20", "shapes: 4"},
                                   {"max_train_rows_per_shape: 2000", "max_train_rows_per_shape: 1000"}});
  const nlohmann::json values = run_and_read("tab:symmetry-side", b.options, *b.workspace, config);
  const nlohmann::json record =
      nlohmann::json::parse(read_text(b.options.output_dir / "tables" / "tab_symmetry_side.json"));
  CHECK(record.at("side_labels_faust_reg").at("from_side_files").get<int>() == 4);
  for (const std::string row : {"DGM", "WKS", "HKS"}) {
    const nlohmann::json& r = entry(values, row);
    CAPTURE(row);
    CHECK(r.at("shapes").get<int>() == 4);
    REQUIRE(r.at("per_shape_auc").size() == 4);
    double mean = 0;
    for (std::size_t s = 0; s < 4; ++s) {
      const double auc = r.at("per_shape_auc")[s].get<double>(),
                   acc = r.at("per_shape_balanced_accuracy")[s].get<double>();
      CHECK(auc >= 0.0);
      CHECK(auc <= 1.0);
      CHECK(acc >= 0.0);
      CHECK(acc <= 1.0);
      mean += acc / 4.0;
      // Vertices near the median plane (label 0) are dropped, the rest scored.
      CHECK(r.at("test_vertices")[s].get<int>() > 0);
      CHECK(r.at("test_vertices")[s].get<int>() < b.workspace->dataset("synth_faust_reg").shapes[0].vertices);
    }
    CHECK(r.at("balanced_accuracy").get<double>() == doctest::Approx(mean));
  }
  // WKS gives mirror vertices of the near-symmetric benchmark body (almost) the same value.
  CHECK(std::abs(entry(values, "WKS").at("balanced_accuracy").get<double>() - 0.5) < 0.1);
  CHECK(std::abs(entry(values, "WKS").at("auc").get<double>() - 0.5) < 0.1);
}
