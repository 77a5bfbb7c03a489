// Tests of tab:followup-design-probes and tab:mechanism-probes on the small built-in benchmark with
// cut-down grids: the tables complete, the identity settings (sigma 0, DGM weight 0, a one-method
// "concatenation") reproduce the plain runs exactly, and every number quoted in the text cells is a
// recorded value.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "experiments.h"
#include "experiments_support.h"

using namespace pr;
using namespace pr::test;

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, "config text not found: " << from);
  text.replace(at, from.size(), to);
  return text;
}

std::string shown(double value) {
  std::string s = fmt::format("{:.3f}", value);
  return s == "-0.000" ? "0.000" : s;
}

}  // namespace

TEST_CASE(
    "tab:followup-design-probes: identity settings reproduce the plain runs, and cells quote the record") {
  register_paper_experiments();
  const fs::path root = scratch("probes-followup");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::string yaml = read_text(default_experiments_dir() / "tab_followup_design_probes.yaml");
  yaml = replaced(yaml, "sigmas: [0.01, 0.05, 0.2]", "sigmas: [0.0, 0.2]");
  yaml = replaced(yaml, "weights: [0.05, 0.1, 0.2, 0.35, 0.5, 1.0]", "weights: [0.0, 0.5]");
  const auto values = run_and_read("tab:followup-design-probes", options, workspace, yaml);
  const std::string tex = read_text(options.output_dir / "tables" / "tab_followup_design_probes.tex");
  const auto fair = run_and_read("tab:fair-vlad", options, workspace);

  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    const auto& noise = values.at(role).at("raw_response_noise").at("reproduced");
    // sigma = 0 adds no noise (and shares the clean cache entry): the clean score exactly.
    CHECK(noise.at("map_by_sigma").at("0").get<double>() == noise.at("clean").get<double>());
    CHECK(noise.at("map_by_sigma").at("0.2").get<double>() != noise.at("clean").get<double>());
    // The clean noise-probe run is the fair-VLAD DGM row (same spec, same protocol).
    CHECK(noise.at("clean").get<double>() == reproduced(fair, role, "DGM", {"map"}));
    const auto& fusion = values.at(role).at("late_fusion").at("reproduced");
    CHECK(fusion.at("map_by_weight").at("0").get<double>() == fusion.at("base").get<double>());
    CHECK(fusion.at("best").get<double>() >= fusion.at("base").get<double>());
    const auto& concat = values.at(role).at("local_concatenation").at("reproduced");
    CHECK(concat.at("spectral").get<double>() != concat.at("with_dgm").get<double>());
    // Every number the cells print is a recorded value.
    for (const auto& [entry, keys] : std::vector<std::pair<nlohmann::json, std::vector<std::string>>>{
             {noise, {"clean", "best"}},
             {concat, {"spectral", "with_dgm", "change"}},
             {fusion, {"base", "best", "gain"}}})
      for (const auto& key : keys) {
        CAPTURE(key);
        const double v = entry.at(key).get<double>();
        CHECK(tex.find(key == "change" || key == "gain" ? (v >= 0 ? "+" : "") + shown(v) : shown(v)) !=
              std::string::npos);
      }
  }
  CHECK(tex.find("\\best{") != std::string::npos);

  SUBCASE("a one-method concatenation without block scaling is that method's own VLAD run") {
    std::string single = replaced(
        yaml,
        "  spectral:\n    - {name: GMSD-HKS, descriptor: gmsd_hks}\n    - {name: WKS, descriptor: wks}\n",
        "  spectral:\n    - {name: WKS, descriptor: wks}\n");
    single = replaced(single, "block_scaling: unit_rms", "block_scaling: none");
    const auto one = run_and_read("tab:followup-design-probes", options, workspace, single);
    for (const std::string role : {"faust_reg", "tosca"})
      CHECK(reproduced(one, role, "local_concatenation", {"spectral"}) ==
            reproduced(fair, role, "WKS", {"map"}));
  }
}

TEST_CASE(
    "tab:mechanism-probes: completes on the small benchmark, and sigma 0 is clean, and cells quote the "
    "record") {
  register_paper_experiments();
  const fs::path root = scratch("probes-mechanism");
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::string yaml = read_text(default_experiments_dir() / "tab_mechanism_probes.yaml");
  yaml = replaced(yaml, "sigmas: [0.01, 0.05, 0.2]", "sigmas: [0.0, 0.2]");
  yaml = replaced(yaml, "seed_counts: [4, 8, 16, 24, 48]", "seed_counts: [4, 8]");
  yaml = replaced(yaml, "random_seeds: [13, 14, 15, 16, 17]", "random_seeds: [13, 14]");
  yaml = replaced(yaml, "shapes: 20 ", "shapes: 4 ");
  yaml = replaced(yaml, "correlation_shapes: 8", "correlation_shapes: 2");
  const auto values = run_and_read("tab:mechanism-probes", options, workspace, yaml);
  const std::string tex = read_text(options.output_dir / "tables" / "tab_mechanism_probes.tex");
  const auto has = [&](double v) { return tex.find(shown(v)) != std::string::npos; };

  for (const std::string role : {"faust_reg", "tosca"}) {
    CAPTURE(role);
    const auto& noisy = values.at(role).at("noisy_heat_method").at("reproduced");
    CHECK(noisy.at("map_by_sigma").at("0").at("vlad").get<double>() == noisy.at("clean").get<double>());
    CHECK(noisy.at("map_by_sigma").at("0").at("pooled").get<double>() ==
          noisy.at("clean_pooled").get<double>());
    for (const char* key : {"clean", "best", "clean_pooled", "best_pooled", "gain", "implicit_gap"}) {
      CAPTURE(key);
      CHECK(has(noisy.at(key).get<double>()));
    }
    const auto& negative = values.at(role).at("negative_heat").at("reproduced");
    const double fraction = negative.at("negative_fraction").get<double>();
    CHECK(fraction > 0.0);
    CHECK(fraction < 1.0);
    CHECK(tex.find(fmt::format("{:.1f}\\%", 100 * fraction)) != std::string::npos);
    for (const auto& [name, r] : negative.at("correlation").items()) {
      CAPTURE(name);
      CHECK(std::abs(r.get<double>()) <= 1.0);
      CHECK(has(r.get<double>()));
    }
  }

  const auto& curve = values.at("faust_reg").at("symmetry_seed_curve").at("reproduced");
  for (const char* mode : {"euclidean_deterministic", "euclidean_random", "geodesic_deterministic"})
    for (const char* k : {"4", "8"}) {
      CAPTURE(mode);
      CAPTURE(k);
      const double accuracy = curve.at(mode).at(k).get<double>();
      CHECK(accuracy >= 0.0);
      CHECK(accuracy <= 1.0);
      CHECK(has(accuracy));
    }
  // The random-seed value is the mean of its repeats.
  const auto& repeats = curve.at("euclidean_random_repeats").at("4");
  CHECK(curve.at("euclidean_random").at("4").get<double>() ==
        doctest::Approx((repeats.at(0).get<double>() + repeats.at(1).get<double>()) / 2.0));
  CHECK(has(curve.at("mode_spread").get<double>()));

  const auto& decimated = values.at("faust_reg").at("decimated").at("reproduced");
  const int hashes = decimated.at("topology_hashes").get<int>();
  CHECK(decimated.at("clean_topology_hashes").get<int>() == 1);  // the FAUST view shares one topology
  CHECK(hashes > 1);
  CHECK(hashes <= decimated.at("shapes").get<int>());
  CHECK(decimated.at("mean_vertex_ratio").get<double>() == doctest::Approx(0.5).epsilon(0.05));
  CHECK(has(decimated.at("implicit_dgm").get<double>()));
  CHECK(has(decimated.at("heat_method").get<double>()));
  CHECK(tex.find(fmt::format("{} distinct topology hashes", hashes)) != std::string::npos);

  // Cross-shape alignment: either tab:csas-extended's ordering or an explicit "not available".
  if (values.contains("cross_shape_alignment")) {
    CHECK(tex.find("not available") != std::string::npos);
  } else {
    for (const auto& [name, r] :
         values.at("faust_reg").at("cross_shape_alignment").at("reproduced").items()) {
      CAPTURE(name);
      CHECK(has(r.get<double>()));
    }
  }
}
