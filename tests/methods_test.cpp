// Descriptor specs (src/repro/methods.h): parsing, the cache key, and its stability.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "repro/config.h"
#include "repro/methods.h"
#include "repro/registry.h"

namespace fs = std::filesystem;
using namespace pr;

namespace {

// Specs that exercise every option and every conditional branch of the key (non-default values).
const std::vector<std::string> kBranchSpecs = {
    "family: dgm\nmass: voronoi\nnormalization: dataset\nseeds: {count: 7, mode: euclidean_random, "
    "random_seed: 5}\nheat: {scales: [0.1, 0.3], epsilon: 0.001, system: as_written, steps: 3, step_time: "
    "split, spd_factorization: eigen_ldlt, indefinite_factorization: umfpack_lu, pivot_tolerance: 1.0e-9, "
    "backward_error_tolerance: 1.0e-6}\nfield: implicit_heat\ntensor_branch: true\ntensor_temperature: "
    "0.5\nnoise: {sigma: 0.2, seed: 4}\nmoments: [mean, max, kurtosis]\n",
    "family: dgm\nheat: {system: paper, steps: 1, step_time: split, indefinite_factorization: umfpack_lu, "
    "pivot_tolerance: 1.0e-9}\nfield: heat_method_geodesic\nheat_method_mode: direct\nscales_from_spectrum: "
    "true\nspectrum: {count: 30, shift: -0.01, tolerance: 1.0e-8}\ntensor_temperature: 0.5\nnoise: {seed: "
    "4}\n",
    "family: dgm\nfield: graph_geodesic\nheat_method_mode: direct\nseeds: {mode: geodesic_deterministic}\n",
    "family: dgm\nheat: {backward_error_tolerance: 1.0e-5}\nnormalization: pca_whiten\n",
    "family: hks\nmass: voronoi\nnormalization: per_shape\nspectrum: {count: 40, shift: -0.002, tolerance: "
    "1.0e-7, sign: libigl_signed}\ncount: 9\ngrid: fixed\nkeep_zero_mode: false\nscaled: true\nfixed_t0: "
    "0.02\nfixed_base: 1.5\n",
    "family: hks\ngrid: sun\nfixed_t0: 0.02\nspectrum: {sign: psd}\n",
    "family: hks\ngrid: pyfm\nspectrum: {sign: libigl_pyfm}\n",
    "family: wks\nspectrum: {count: 33, sign: libigl_pyfm}\ncount: 11\ngrid: aubry\nvariance_factor: "
    "3.0\nzero_cutoff: 1.0e-4\nscaled: false\n",
    "family: wks\ngrid: pyfm\n",
    "family: sihks\nspectrum: {count: 35, sign: libigl_signed}\nalpha: 1.5\nt0: 0.02\ntau_min: 1.0\ntau_max: "
    "12.0\ntau_step: 0.5\ncount: 7\ndrop_dc: false\nkeep_zero_mode: true\nderivative: finite_difference\n",
    "family: sihks\nderivative: second_difference\n",
    "family: sihks\nderivative: analytic\n",
    "family: gmsd\nsignature: hks\nspectrum: {count: 31, sign: libigl_signed}\nsignature_options: {count: 5, "
    "grid: fixed, fixed_t0: 0.5, fixed_base: 2.0, keep_zero_mode: false, scaled: false}\nlog_signature: "
    "false\nring_weighting: area\ninclude_center: false\n",
    "family: gmsd\nsignature: wks\nmass: voronoi\nsignature_options: {count: 6, grid: pyfm, variance_factor: "
    "2.0, zero_cutoff: 1.0e-3, scaled: false}\nring_weighting: uniform\ninclude_center: true\n",
    "family: hks_cheb\ntimes: [0.01, 0.1]\ndegree: 17\nprobes: 9\nseed: 3\n",
    "family: hks_pade\ntimes: [0.02]\nprobes: 9\nseed: 3\nsteps: 5\n",
    "family: hks_mr\nmass: voronoi\ntimes: [0.03, 0.3]\nlandmarks: 20\n",
    "family: lift\nfeatures: normals\nviews: 3\nresolution: 64\nelevation_degrees: 10.0\nmargin: 1.5\n",
    "family: lift\nfeatures: file\nfeature_name: dinov2_base\nprovider: DINOv2\nnormalization: per_shape\n",
    "family: lift\nfeatures: file\nfeature_name: some_features\n",
};

void merge_into(nlohmann::json& base, const nlohmann::json& overlay) {
  if (!base.is_object() || !overlay.is_object()) {
    base = overlay;
    return;
  }
  for (auto it = overlay.begin(); it != overlay.end(); ++it) merge_into(base[it.key()], it.value());
}

// "<label>\t<raw_key_json>\t<to_json>", or "<label>\terror\t<message>" when the spec does not parse.
std::string key_line(const std::string& label, const std::string& yaml) {
  try {
    const DescriptorSpec spec = parse_descriptor_spec(ConfigNode::parse(yaml, label));
    return label + "\t" + spec.raw_key_json().dump() + "\t" + spec.to_json().dump();
  } catch (const std::exception& error) {
    return label + "\terror\t" + error.what();
  }
}

// Every table config's `descriptor:` mapping (with its `with:` overrides merged as
// descriptor_from_method does), found by walking the whole file.
void collect_methods(const nlohmann::json& node, const std::string& where, const nlohmann::json& library,
                     std::vector<std::string>& lines) {
  if (node.is_object()) {
    if (node.contains("descriptor") && node["descriptor"].is_string() &&
        library.contains(node["descriptor"].get<std::string>())) {
      nlohmann::json merged = library[node["descriptor"].get<std::string>()];
      if (node.contains("with")) merge_into(merged, node["with"]);
      lines.push_back(key_line(where, merged.dump()));
    }
    for (auto it = node.begin(); it != node.end(); ++it)
      collect_methods(it.value(), where + "/" + it.key(), library, lines);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect_methods(node[i], where + "/" + std::to_string(i), library, lines);
  }
}

// `set:` mappings that replace keys of descriptors.yaml (experiments/conventions.yaml): each
// applied to the library, then every descriptor it touched parsed.
void collect_overrides(const nlohmann::json& node, const std::string& where, const fs::path& library_file,
                       std::vector<std::string>& lines) {
  if (node.is_object()) {
    if (node.contains("set") && node["set"].is_object()) {
      std::vector<ConfigOverride> overrides;
      std::vector<std::string> touched;
      for (auto it = node["set"].begin(); it != node["set"].end(); ++it) {
        if (it.key().rfind("descriptors:", 0) != 0) continue;
        const std::string value = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
        overrides.push_back(parse_config_override(it.key() + "=" + value));
        const std::string path = it.key().substr(std::string("descriptors:").size());
        touched.push_back(path.substr(0, path.find('.')));
      }
      if (!overrides.empty()) {
        const ConfigNode library =
            ConfigNode::load_file(library_file, overrides, ConfigOverride::File::descriptors);
        for (const std::string& name : touched)
          lines.push_back(key_line(where + ":" + name, library[name].to_json().dump()));
      }
    }
    for (auto it = node.begin(); it != node.end(); ++it)
      collect_overrides(it.value(), where + "/" + it.key(), library_file, lines);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect_overrides(node[i], where + "/" + std::to_string(i), library_file, lines);
  }
}

std::vector<std::string> descriptor_key_lines() {
  const fs::path dir = fs::path(PR_SOURCE_DIR) / "experiments";
  const fs::path library_file = dir / "descriptors.yaml";
  const nlohmann::json library = ConfigNode::load_file(library_file).to_json();
  std::vector<std::string> lines;
  for (auto it = library.begin(); it != library.end(); ++it)
    lines.push_back(key_line("descriptors.yaml/" + it.key(), it.value().dump()));
  std::vector<fs::path> configs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".yaml" && entry.path().filename() != "descriptors.yaml")
      configs.push_back(entry.path());
  std::sort(configs.begin(), configs.end());
  for (const fs::path& file : configs) {
    const nlohmann::json config = ConfigNode::load_file(file).to_json();
    collect_methods(config, file.filename().string(), library, lines);
    collect_overrides(config, file.filename().string(), library_file, lines);
  }
  for (std::size_t i = 0; i < kBranchSpecs.size(); ++i)
    lines.push_back(key_line("branch-spec-" + std::to_string(i), kBranchSpecs[i]));
  return lines;
}

}  // namespace

// The cache key of every descriptor the experiments use must not change under a refactor (a
// researcher's cache would be invalidated): tests/data/descriptor_keys.tsv was written by the code
// before DescriptorSpec became a variant. PR_WRITE_DESCRIPTOR_KEYS=<file> writes the current keys.
TEST_CASE("descriptor keys: every experiments/*.yaml spec keeps its raw_key_json and to_json") {
  const std::vector<std::string> lines = descriptor_key_lines();
  REQUIRE(lines.size() > 100);
  if (const char* out = std::getenv("PR_WRITE_DESCRIPTOR_KEYS")) {
    std::ofstream file(out);
    for (const std::string& line : lines) file << line << "\n";
    MESSAGE("wrote " << lines.size() << " descriptor keys to " << out);
  }
  std::ifstream expected_file(fs::path(PR_SOURCE_DIR) / "tests" / "data" / "descriptor_keys.tsv");
  REQUIRE(expected_file.good());
  std::vector<std::string> expected;
  for (std::string line; std::getline(expected_file, line);) expected.push_back(line);
  CHECK(lines.size() == expected.size());
  for (std::size_t i = 0; i < std::min(lines.size(), expected.size()); ++i) {
    INFO("line " << i + 1);
    CHECK(lines[i] == expected[i]);
  }
}

namespace {

DescriptorSpec spec_of(const std::string& yaml) {
  return parse_descriptor_spec(ConfigNode::parse(yaml, "test.yaml"));
}

// parse(to_json(s)): the key read back by the parser.
DescriptorSpec reparsed(const DescriptorSpec& spec) {
  return parse_descriptor_spec(ConfigNode::parse(spec.to_json().dump(), "to_json"));
}

std::string error_of(const std::string& yaml) {
  try {
    spec_of(yaml);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

// Every field the parser reads that can change the descriptor is in to_json (the cache key): a
// field to_json forgot would come back as its default. The specs set every field to a non-default
// value; fields the key leaves out on purpose (the factorisation of the other heat system, the
// fixed-grid times on another HKS grid, the lift provider label) keep their defaults here.
TEST_CASE("descriptor specs: parse(to_json(s)) == s for every family") {
  const std::vector<std::pair<DescriptorFamily, std::string>> cases = {
      {DescriptorFamily::dgm,
       "family: dgm\nmass: voronoi\nnormalization: dataset\nseeds: {count: 7, mode: euclidean_random, "
       "random_seed: 5}\nheat: {scales: [0.1, 0.3], epsilon: 0.001, system: as_written, steps: 3, step_time: "
       "split, spd_factorization: eigen_ldlt, pivot_tolerance: 1.0e-9, backward_error_tolerance: 1.0e-6}\n"
       "tensor_branch: true\ntensor_temperature: 0.5\nnoise: {sigma: 0.2, seed: 4}\nmoments: [mean, max]\n"},
      {DescriptorFamily::dgm,
       "family: dgm\nheat: {system: paper, steps: 2, step_time: split, indefinite_factorization: umfpack_lu, "
       "pivot_tolerance: 1.0e-9, backward_error_tolerance: 1.0e-6}\nfield: heat_method_geodesic\n"
       "heat_method_mode: direct\nscales_from_spectrum: true\nspectrum: {count: 30, shift: -0.02, tolerance: "
       "1.0e-8}\nnormalization: pca_whiten\n"},
      {DescriptorFamily::hks, kBranchSpecs[4]},
      {DescriptorFamily::wks, kBranchSpecs[7]},
      {DescriptorFamily::sihks, kBranchSpecs[9]},
      {DescriptorFamily::gmsd, kBranchSpecs[12]},
      {DescriptorFamily::gmsd, kBranchSpecs[13]},
      {DescriptorFamily::hks_cheb, kBranchSpecs[14]},
      {DescriptorFamily::hks_pade, kBranchSpecs[15]},
      {DescriptorFamily::hks_mr, kBranchSpecs[16]},
      {DescriptorFamily::lift, kBranchSpecs[17]},
      {DescriptorFamily::lift, kBranchSpecs[19]},
  };
  for (const auto& [family, yaml] : cases) {
    INFO(yaml);
    const DescriptorSpec spec = spec_of(yaml);
    CHECK(spec.family() == family);
    CHECK(spec != DescriptorSpec{});
    const DescriptorSpec back = reparsed(spec);
    CHECK(back == spec);
    CHECK(back.to_json() == spec.to_json());
  }
  // Each non-default value matters to the comparison: one changed field makes the specs differ.
  const DescriptorSpec dgm = spec_of(cases.front().second);
  DescriptorSpec changed = dgm;
  changed.dgm().noise_seed += 1;
  CHECK(changed != dgm);
  CHECK(changed.raw_key_json() != dgm.raw_key_json());
}

TEST_CASE("descriptor specs: heat.mumps_min_vertices, its key and its contradictions") {
  const DescriptorSpec by_default = spec_of("family: dgm\nheat: {system: paper}\n");
  CHECK(by_default.dgm().heat.mumps_min_vertices == kDefaultMumpsMinVertices);
  CHECK(by_default == spec_of("family: dgm\nheat: {system: paper, indefinite_factorization: cholmod_ldlt, "
                              "mumps_min_vertices: " +
                              std::to_string(kDefaultMumpsMinVertices) + "}\n"));
  const nlohmann::json key = by_default.raw_key_json();
  CHECK(key["heat"]["factorization"] == "cholmod_ldlt");  // the key of every existing spec
  CHECK(key["heat"].count("mumps_min_vertices") == 0);
  // A descriptor's key: unchanged below the threshold; at and above it names mumps_ldlt, the key of a
  // spec that asks for mumps_ldlt at every size (the same computation).
  CHECK(by_default.raw_key_json(kDefaultMumpsMinVertices - 1) == key);
  const DescriptorSpec mumps =
      spec_of("family: dgm\nheat: {system: paper, indefinite_factorization: mumps_ldlt}\n");
  CHECK(by_default.raw_key_json(kDefaultMumpsMinVertices)["heat"]["factorization"] == "mumps_ldlt");
  CHECK(by_default.raw_key_json(kDefaultMumpsMinVertices) == mumps.raw_key_json(3));
  CHECK(mumps.raw_key_json() == mumps.raw_key_json(kDefaultMumpsMinVertices * 10));
  // Other thresholds and `none` (cholmod_ldlt at every size) are keyed, and read back.
  const DescriptorSpec small = spec_of("family: dgm\nheat: {system: paper, mumps_min_vertices: 500}\n");
  const DescriptorSpec never = spec_of("family: dgm\nheat: {system: paper, mumps_min_vertices: none}\n");
  CHECK(small.dgm().heat.mumps_min_vertices == 500);
  CHECK(never.dgm().heat.mumps_min_vertices == 0);
  CHECK(small.raw_key_json()["heat"]["mumps_min_vertices"] == 500);
  CHECK(never.raw_key_json()["heat"]["mumps_min_vertices"] == "none");
  CHECK(never.raw_key_json(kDefaultMumpsMinVertices * 10)["heat"]["factorization"] == "cholmod_ldlt");
  CHECK(small.raw_key_json(499)["heat"]["factorization"] == "cholmod_ldlt");
  CHECK(small.raw_key_json(500)["heat"]["factorization"] == "mumps_ldlt");
  CHECK(reparsed(small) == small);
  CHECK(reparsed(never) == never);
  CHECK(reparsed(by_default) == by_default);
  // The SPD system ignores the rule, so it stays out of its key.
  CHECK(spec_of("family: dgm\nheat: {mumps_min_vertices: 500}\n").raw_key_json(10000) ==
        spec_of("family: dgm\n").raw_key_json());
  // Another indefinite kind is used at every size: a threshold beside it is a contradiction.
  const std::string contradiction = error_of(
      "family: dgm\nheat: {system: paper, indefinite_factorization: umfpack_lu, mumps_min_vertices: 500}\n");
  CHECK(contradiction.find("test.yaml") != std::string::npos);
  CHECK(contradiction.find("key 'heat.mumps_min_vertices'") != std::string::npos);
  CHECK(contradiction.find("indefinite_factorization is umfpack_lu") != std::string::npos);
  CHECK(contradiction.find("mumps_min_vertices: none") != std::string::npos);
  CHECK(error_of("family: dgm\nheat: {factorization: mumps_ldlt, system: paper, mumps_min_vertices: 9}\n")
            .find("key 'heat.mumps_min_vertices'") != std::string::npos);
  CHECK(
      spec_of("family: dgm\nheat: {system: paper, indefinite_factorization: umfpack_lu, mumps_min_vertices: "
              "none}\n")
          .dgm()
          .heat.indefinite_factorization == FactorizationKind::umfpack_lu);
  CHECK(error_of("family: dgm\nheat: {mumps_min_vertices: 0}\n").find("positive vertex count or none") !=
        std::string::npos);
  CHECK(error_of("family: dgm\nheat: {mumps_min_vertices: -5}\n").find("key 'heat.mumps_min_vertices'") !=
        std::string::npos);
  CHECK_FALSE(error_of("family: dgm\nheat: {mumps_min_vertices: lots}\n").empty());
}

TEST_CASE("descriptor specs: the YAML spelling and the key's spelling of grouped options agree") {
  CHECK(spec_of("family: hks\ngrid: fixed\nfixed: [0.5, 2.0]\n") ==
        spec_of("family: hks\ngrid: fixed\nfixed_t0: 0.5\nfixed_base: 2.0\n"));
  CHECK(spec_of("family: sihks\ntau: [1.0, 9.0, 0.5]\n") ==
        spec_of("family: sihks\ntau_min: 1.0\ntau_max: 9.0\ntau_step: 0.5\n"));
  CHECK(spec_of("family: dgm\ntensor: {temperature: 0.3}\n") ==
        spec_of("family: dgm\ntensor_branch: true\ntensor_temperature: 0.3\n"));
  CHECK(spec_of("family: dgm\nheat: {system: paper, factorization: umfpack_lu}\n").dgm().heat ==
        spec_of("family: dgm\nheat: {system: paper, indefinite_factorization: umfpack_lu}\n").dgm().heat);
  CHECK(spec_of("family: dgm\nheat: {check: {pivot_tolerance: 0.1}}\n") ==
        spec_of("family: dgm\nheat: {pivot_tolerance: 0.1}\n"));
  CHECK(error_of("family: hks\nfixed: [0.5, 2.0]\nfixed_t0: 0.5\n")
            .find("give 'fixed' or 'fixed_t0', not both") != std::string::npos);
  CHECK(error_of("family: sihks\ntau: [1.0, 9.0]\n").find("expected [tau_min, tau_max, tau_step]") !=
        std::string::npos);
  CHECK(error_of("family: gmsd\nmass: voronoi\nsignature: {family: hks, mass: barycentric}\n")
            .find("mass must be the descriptor's mass (voronoi)") != std::string::npos);
}

TEST_CASE("descriptor specs: unknown keys and keys of another family are errors naming the key") {
  const std::string unknown = error_of("family: hks\ncount: 8\nwks_sigma: 2\n");
  CHECK(unknown.find("test.yaml") != std::string::npos);
  CHECK(unknown.find("key 'wks_sigma': unknown key") != std::string::npos);
  CHECK(error_of("family: hks\nvariance_factor: 3.0\n").find("key 'variance_factor': unknown key") !=
        std::string::npos);  // a WKS option
  CHECK(error_of("family: wks\nfixed_t0: 3.0\n").find("key 'fixed_t0': unknown key") != std::string::npos);
  CHECK(error_of("family: hks_cheb\ntimes: [0.1]\nlandmarks: 20\n").find("key 'landmarks': unknown key") !=
        std::string::npos);  // an hks_mr option
  CHECK(error_of("family: dgm\nspectrum: {count: 30}\n").find("key 'spectrum': unknown key") !=
        std::string::npos);  // only with scales_from_spectrum
  CHECK(error_of("family: dgm\nscales_from_spectrum: true\nspectrum: {sign: libigl_pyfm}\n")
            .find("key 'spectrum.sign': unknown key") != std::string::npos);
  CHECK(error_of("family: gmsd\nsignature_options: {count: 4, spectrum: {count: 30}}\n")
            .find("key 'signature_options.spectrum': unknown key") != std::string::npos);
  CHECK(error_of("mass: voronoi\n").find("missing key 'family'") != std::string::npos);
}

TEST_CASE("descriptor specs: the accessors name the family a spec is not") {
  const DescriptorSpec hks = spec_of("family: hks\n");
  CHECK(hks.family() == DescriptorFamily::hks);
  CHECK(hks.family_name() == "hks");
  CHECK(hks.hks().num_times == 24);
  CHECK_THROWS_WITH_AS(hks.dgm(), "descriptor of family 'hks' has no dgm options", InvalidInputError);
  CHECK_THROWS_WITH_AS(spec_of("family: lift\n").spectrum(), "descriptor family 'lift' computes no spectrum",
                       InvalidInputError);
  CHECK(spec_of("family: gmsd\nsignature: wks\nspectrum: {sign: libigl_signed}\n").spectrum_sign() ==
        SpectrumSign::libigl_signed);
  CHECK(spec_of("family: dgm\n").spectrum_sign() == SpectrumSign::psd);
}

TEST_CASE("descriptor specs: every family's stage version comes from its spec struct") {
  for (const std::string& yaml : kBranchSpecs) {
    INFO(yaml);
    const DescriptorSpec spec = spec_of(yaml);
    CHECK(spec.stage_version() >= 1);
    CHECK(descriptor_stage_version(spec.family()) == spec.stage_version());
  }
  // Every family of the enum has a spec struct, so none falls back to version 0.
  for (int f = 0; f <= static_cast<int>(DescriptorFamily::lift); ++f) {
    INFO(to_string(static_cast<DescriptorFamily>(f)));
    CHECK(descriptor_stage_version(static_cast<DescriptorFamily>(f)) >= 1);
  }
}
