// Tests of the functional-map tables (tab:pyfm-correspondence, tab:pyfm-bandwidth,
// tab:synchronized-seed-dgm) and their shared pipeline (experiments/correspondence_common.h), on
// the small built-in benchmark with cut-down configs; and the ground-truth reader of `paper_repro match`
// (experiments/standalone.h).
#include <doctest/doctest.h>
#include <fcntl.h>
#include <unistd.h>

#include <set>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "correspondence_common.h"
#include "experiments.h"
#include "experiments_support.h"
#include "matching/evaluation.h"
#include "repro/protocols.h"
#include "standalone.h"

namespace fs = std::filesystem;
using namespace pr;
using namespace pr::test;

namespace {

// Replaces every occurrence of `from` in `text` (the YAML edits below must all apply).
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  while (at != std::string::npos) {
    text.replace(at, from.size(), to);
    at = text.find(from, at + to.size());
  }
  return text;
}

// A module's YAML with 2 pairs, a 24-eigenpair spectrum, fit k (or the bandwidth grid) small and 4
// ZoomOut steps, 100 evaluation samples.
std::string quick_config(const std::string& module, const std::string& fit_k_line,
                         const std::string& small_k_line) {
  std::string yaml = read_text(default_experiments_dir() / (module + ".yaml"));
  yaml = replace_all(yaml, "pairs: 20", "pairs: 2");
  const auto spectrum_at = yaml.find("spectrum: {count: ");
  REQUIRE(spectrum_at != std::string::npos);
  yaml.replace(spectrum_at, yaml.find(',', spectrum_at) - spectrum_at, "spectrum: {count: 24");
  yaml = replace_all(yaml, fit_k_line, small_k_line);
  yaml = replace_all(yaml, "zoomout: {iterations: 15, step: 1}", "zoomout: {iterations: 4, step: 2}");
  yaml = replace_all(yaml, "samples: 500", "samples: 100");
  return yaml;
}

// One scratch root per process: when the whole binary runs, the small benchmark is generated once
// and the spectra and descriptors of the shared pairs are cached across the test cases.
const fs::path& shared_root() {
  static const fs::path root = process_scratch("experiments-correspondence");
  return root;
}

// Redirects stderr into `file` with progress lines on while it lives (quiet again afterwards).
class StderrToFile {
 public:
  explicit StderrToFile(const fs::path& file) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    REQUIRE(saved_ >= 0);
    REQUIRE(fd >= 0);
    ::dup2(fd, 2);
    ::close(fd);
    set_quiet(false);
  }
  ~StderrToFile() {
    set_quiet(true);
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
  }
  StderrToFile(const StderrToFile&) = delete;
  StderrToFile& operator=(const StderrToFile&) = delete;

 private:
  int saved_ = -1;
};

void check_unit_interval(double value) {
  CHECK(std::isfinite(value));
  CHECK(value >= 0.0);
  CHECK(value <= 1.0);
}

}  // namespace

TEST_CASE("correspondence pipeline: pairs, ground truth and the self-pair sanity check") {
  const fs::path& root = shared_root();
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const Manifest& dataset = workspace.dataset("synth_faust_reg");

  // Same-label pairs: distinct shapes of one subject, consecutive poses first, round-robin.
  const std::vector<experiments::ShapePair> pairs = experiments::same_label_pairs(dataset, 4);
  REQUIRE(pairs.size() == 4);
  for (const auto& pair : pairs) {
    CHECK(pair.source != pair.target);
    CHECK(dataset.shapes[pair.source].label == dataset.shapes[pair.target].label);
  }
  CHECK(dataset.shapes[pairs[0].source].label != dataset.shapes[pairs[1].source].label);
  // 3 subjects × 3 poses: asking for more pairs than exist gives every distinct pair once.
  const std::vector<experiments::ShapePair> all_pairs = experiments::same_label_pairs(dataset, 100);
  CHECK(all_pairs.size() == 9);
  std::set<std::pair<std::size_t, std::size_t>> distinct;
  for (const auto& pair : all_pairs) distinct.insert({pair.source, pair.target});
  CHECK(distinct.size() == all_pairs.size());

  // A shape matched with itself: the ground truth is the identity, the DGM descriptor NN map and
  // the pyFM + ZoomOut map both recover it (zero error, every sample a hit).
  const ConfigNode matching = ConfigNode::parse(
      "spectrum: {count: 24, shift: -0.01}\nmass: barycentric\n"
      "fit: {k: 12, w_descriptor: 1.0, w_laplacian: 1.0e-2, w_dcomm: 1.0e-1, w_orient: 0, "
      "descriptor_subsample: 1, "
      "normalize_descriptors: true, init: zeros}\nzoomout: {iterations: 6, step: 2}\n",
      "matching.yaml");
  const ConfigNode evaluation =
      ConfigNode::parse("samples: 100\nhit_fraction: 0.1\nseed: 13\n", "evaluation.yaml");
  const experiments::FmapProtocol protocol = experiments::read_fmap_protocol(matching, evaluation);
  CHECK(experiments::required_eigenpairs(protocol, 12) == 24);
  const std::vector<experiments::PairData> self =
      experiments::load_pairs(workspace, dataset, {{pairs[0].source, pairs[0].source}, pairs[0]}, protocol);
  for (std::size_t t = 0; t < self[0].truth.target_to_source.size(); ++t)
    REQUIRE(self[0].truth.target_to_source[t] == static_cast<int>(t));
  // The benchmark shares one topology: the ground truth of a real pair is the identity as well.
  for (std::size_t t = 0; t < self[1].truth.target_to_source.size(); ++t)
    REQUIRE(self[1].truth.target_to_source[t] == static_cast<int>(t));

  const DescriptorSpec dgm =
      parse_descriptor_spec(ConfigNode::load_file(default_experiments_dir() / "descriptors.yaml")["dgm"]);
  const Mat desc = experiments::matching_descriptor(workspace, dataset, pairs[0].source, dgm);
  const experiments::MapQuality nn = experiments::evaluate_map(self[0], nn_descriptor_map(desc, desc));
  CHECK(nn.error == 0.0);
  CHECK(nn.hit == 1.0);
  const experiments::PyfmResult fm = experiments::run_pyfm(self[0], desc, desc, protocol, 12);
  const experiments::MapQuality refined = experiments::evaluate_map(self[0], fm.point_map);
  CHECK(refined.error < 0.01);
  CHECK(refined.hit > 0.99);

  // A real pair is harder than the self pair, and still a valid map.
  const Mat target = experiments::matching_descriptor(workspace, dataset, pairs[0].target, dgm);
  const experiments::MapQuality real = experiments::evaluate_map(self[1], nn_descriptor_map(desc, target));
  CHECK(real.error > refined.error);
}

TEST_CASE("tab:pyfm-correspondence runs on a cut-down config and scores every method") {
  register_paper_experiments();
  const fs::path& root = shared_root();
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  // Progress goes to stderr: captured into a file for this run, with progress lines on.
  const fs::path progress_log = root / "pyfm-correspondence-progress.txt";
  const nlohmann::json values = [&] {
    const StderrToFile capture(progress_log);
    return run_and_read("tab:pyfm-correspondence", options, workspace,
                        quick_config("tab_pyfm_correspondence", "k: 35 ", "k: 12 "));
  }();
  // Per method one stage of 2 pairs x (the fit + 4 ZoomOut iterations) steps, every step counted.
  const std::string progress = read_text(progress_log);
  const std::string unit = "steps (fit + ZoomOut iterations per pair)";
  for (const std::string method : {"WKS", "HKS", "DGM"})
    CHECK_MESSAGE(
        progress.find("[functional maps " + method + " synth_faust_reg] 10/10 " + unit) != std::string::npos,
        progress);
  for (const std::string method : {"WKS", "HKS", "DGM"}) {
    CAPTURE(method);
    CHECK(reproduced(values, "faust_reg", method, {"pairs"}) == 2);
    for (const std::string key : {"nn_hit", "pyfm_hit"})
      check_unit_interval(reproduced(values, "faust_reg", method, {key}));
    for (const std::string key : {"nn_error", "pyfm_error"}) {
      const double error = reproduced(values, "faust_reg", method, {key});
      CHECK(std::isfinite(error));
      CHECK(error > 0.0);
      CHECK(error < 3.0);  // a unit-area shape's geodesic diameter is ~1.5-2 √area
    }
  }
  // Different descriptors give different maps.
  CHECK(reproduced(values, "faust_reg", "WKS", {"nn_error"}) !=
        reproduced(values, "faust_reg", "DGM", {"nn_error"}));

  // The open conventions of the evaluation (`paper_repro explain` searches them).
  const std::string config = quick_config("tab_pyfm_correspondence", "k: 35 ", "k: 12 ");
  auto run_with = [&](const std::string& override) {
    RunOptions changed = options;
    changed.overrides = {parse_config_override(override)};
    return run_and_read("tab:pyfm-correspondence", changed, workspace, config);
  };
  // Per diameter instead of per √area (unit-area meshes: √area = 1): the same maps and hits, errors
  // divided by a diameter above 1.
  const auto by_diameter = run_with("evaluation.error_normalization=diameter");
  const auto raw = run_with("evaluation.error_normalization=none");
  for (const std::string method : {"WKS", "DGM"}) {
    CAPTURE(method);
    CHECK(reproduced(by_diameter, "faust_reg", method, {"nn_hit"}) ==
          reproduced(values, "faust_reg", method, {"nn_hit"}));
    CHECK(reproduced(by_diameter, "faust_reg", method, {"nn_error"}) <
          reproduced(values, "faust_reg", method, {"nn_error"}));
    CHECK(reproduced(raw, "faust_reg", method, {"nn_error"}) ==
          doctest::Approx(reproduced(values, "faust_reg", method, {"nn_error"})).epsilon(1e-9));
  }
  // The other direction (roles swapped) and the default map misread as source-indexed are real,
  // different maps/evaluations of the same pairs.
  for (const std::string direction : {"source_to_target", "misread"}) {
    CAPTURE(direction);
    const auto other = run_with("evaluation.map_direction=" + direction);
    const double error = reproduced(other, "faust_reg", "WKS", {"nn_error"});
    CHECK(std::isfinite(error));
    CHECK(error > 0.0);
    CHECK(error != reproduced(values, "faust_reg", "WKS", {"nn_error"}));
  }
}

TEST_CASE("tab:pyfm-bandwidth: low-passed DGM, spectral CSAS and pyFM per basis size") {
  register_paper_experiments();
  const fs::path& root = shared_root();
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  std::string config = quick_config("tab_pyfm_bandwidth", "bases: [32, 64, 96, 128]", "bases: [4, 16]");
  config = replace_all(config, "k: 32 ", "k: 4 ");
  const auto values = run_and_read("tab:pyfm-bandwidth", options, workspace, config);
  const double unprojected = reproduced(values, "faust_reg", "unprojected", {"nn_error"});
  for (const std::string row : {"k4", "k16"}) {
    CAPTURE(row);
    check_unit_interval(reproduced(values, "faust_reg", row, {"spec_nn_hit"}));
    check_unit_interval(reproduced(values, "faust_reg", row, {"pyfm_hit"}));
    const double r2 = reproduced(values, "faust_reg", row, {"spec_csas"});
    CHECK(std::isfinite(r2));
    CHECK(r2 <= 1.0);
    CHECK(reproduced(values, "faust_reg", row, {"zoomout_final_k"}) == (row == "k4" ? 12 : 24));
  }
  // The low-pass changes the descriptor: the projected NN maps differ from the unprojected one and
  // from each other (on the small benchmark 4 modes can even beat the raw descriptor, so no order).
  const double k4 = reproduced(values, "faust_reg", "k4", {"spec_nn_error"});
  const double k16 = reproduced(values, "faust_reg", "k16", {"spec_nn_error"});
  for (const double error : {unprojected, k4, k16}) {
    CHECK(std::isfinite(error));
    CHECK(error > 0.0);
    CHECK(error < 3.0);
  }
  CHECK(k4 != unprojected);
  CHECK(k4 != k16);
}

TEST_CASE("tab:synchronized-seed-dgm: synchronised seeds overlap exactly and align the descriptors") {
  register_paper_experiments();
  const fs::path& root = shared_root();
  const RunOptions options = small_benchmark_run(root);
  Workspace workspace(options.workspace);
  const auto values = run_and_read("tab:synchronized-seed-dgm", options, workspace,
                                   quick_config("tab_synchronized_seed_dgm", "k: 128 ", "k: 16 "));
  for (const std::string frame : {"Euclidean", "Geodesic"}) {
    CAPTURE(frame);
    CHECK(reproduced(values, "faust_reg", frame + " / synchronized", {"overlap"}) == 1.0);
    const double independent = reproduced(values, "faust_reg", frame + " / independent", {"overlap"});
    check_unit_interval(independent);
    CHECK(independent < 1.0);  // the poses differ, so independently sampled seeds do too
    // The same seeds make the two descriptors more linearly comparable and the NN map better.
    CHECK(reproduced(values, "faust_reg", frame + " / synchronized", {"csas"}) >
          reproduced(values, "faust_reg", frame + " / independent", {"csas"}));
    CHECK(reproduced(values, "faust_reg", frame + " / synchronized", {"nn_error"}) <
          reproduced(values, "faust_reg", frame + " / independent", {"nn_error"}));
    for (const std::string policy : {" / independent", " / synchronized"})
      check_unit_interval(reproduced(values, "faust_reg", frame + policy, {"pyfm_hit"}));
  }
}

TEST_CASE(
    "match --gt: a .vts is 1-based, a vertex-index file 0-based, two .vts compose through the template") {
  const fs::path dir = scratch("match-ground-truth");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const fs::path source = "source.off", target = "target.off";  // only named in errors
  const auto read = [&](const std::vector<fs::path>& files, int source_vertices, int target_vertices) {
    return experiments::read_match_ground_truth(files, source, source_vertices, target, target_vertices);
  };
  // Per target vertex its source vertex: 1-based in a .vts, 0-based (-1 = none) otherwise.
  CHECK(read({write("gt.vts", "3\n1\n2\n")}, 3, 3) == std::vector<int>{2, 0, 1});
  CHECK(read({write("gt.txt", "2\n-1\n1\n")}, 3, 3) == std::vector<int>{2, -1, 1});
  // Template layout: template vertex j lies at source vertex s[j] and target vertex t[j]. Template
  // vertices 1 and 2 land on target vertex 1: the lower template vertex decides; target vertex 2
  // has no template vertex.
  const fs::path source_vts = write("source.vts", "4\n1\n2\n");
  const fs::path target_vts = write("target.vts", "1\n2\n2\n");
  CHECK(read({source_vts, target_vts}, 4, 3) == std::vector<int>{3, 0, -1});
  // Errors name the file and the reason.
  const auto message = [&](const std::vector<fs::path>& files, int source_vertices, int target_vertices) {
    try {
      read(files, source_vertices, target_vertices);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string short_file = message({dir / "gt.txt"}, 3, 4);
  CHECK(short_file.find("gt.txt: 3 entries, but the target target.off has 4 vertices") != std::string::npos);
  const std::string out_of_range = message({write("far.txt", "0\n5\n1\n")}, 3, 3);
  CHECK(out_of_range.find("far.txt: entry 2 (target vertex 1): source vertex 5 outside -1..2") !=
        std::string::npos);
  CHECK(message({source_vts, write("short.vts", "1\n2\n")}, 4, 3).find("template vertices") !=
        std::string::npos);
  CHECK(message({dir / "gt.txt", dir / "gt.txt"}, 3, 3).find("--gt takes one file") != std::string::npos);
  CHECK(message({write("zero.vts", "0\n1\n2\n")}, 3, 3).find("zero.vts") != std::string::npos);
}
