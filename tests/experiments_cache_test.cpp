// Tests of the content-addressed stages that make a rerun free: the retrieval stages (codebook,
// PCA basis, codes + scores), cached timings, perturbed-descriptor identities, functional maps and
// their evaluations, CSAS and side-classifier fits. For each: the key changes with every input that
// matters and not with the thread count; and a warm rerun of the tables is byte-identical to the
// cold run and computes nothing (every stage's `computed` count in the run record is 0).
#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/parallel.h"
#include "correspondence_common.h"
#include "experiments.h"
#include "experiments_support.h"
#include "repro/cache.h"
#include "repro/protocols.h"

namespace fs = std::filesystem;
using namespace pr;
using namespace pr::test;

namespace {

// Restores the process-wide thread count when a test case ends.
struct ThreadCount {
  explicit ThreadCount(int threads) { set_thread_count(threads); }
  ~ThreadCount() { set_thread_count(0); }
};

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  std::size_t at = text.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, from);
  while (at != std::string::npos) {
    text.replace(at, from.size(), to);
    at = text.find(from, at + to.size());
  }
  return text;
}

struct TableRun {
  std::string tex;        // empty for a figure
  nlohmann::json record;  // the run record
};

TableRun run_table(const std::string& label, RunOptions options, Workspace& workspace,
                   const std::optional<std::string>& config_text) {
  if (config_text) {
    const fs::path path = options.output_dir / "configs" / (module_name(label) + ".yaml");
    fs::create_directories(path.parent_path());
    std::ofstream(path) << *config_text;
    options.config = path;
  }
  const RunResult result = run_experiment(label, options, workspace);
  TableRun run;
  if (!result.tex.empty()) run.tex = read_text(result.tex);
  run.record = nlohmann::json::parse(read_text(result.json));
  return run;
}

int computed(const nlohmann::json& record, const std::string& stage) {
  const nlohmann::json& cache = record.at("cache");
  return cache.contains(stage) ? cache[stage].at("computed").get<int>() : 0;
}

// Runs each table cold (2 threads, fresh cache) and then warm (1 thread, a new workspace on the same
// cache): the .tex is the same byte for byte (runtime cells included: the warm run reuses the cached
// timings), a figure's values are the same, and the warm run computes no cache entry at all.
void check_warm_rerun(const std::string& name,
                      const std::vector<std::pair<std::string, std::optional<std::string>>>& tables) {
  register_paper_experiments();
  const fs::path root = scratch("experiments-cache-" + name);
  RunOptions options = small_benchmark_run(root);
  std::map<std::string, TableRun> cold;
  {
    ThreadCount threads(2);
    Workspace workspace(options.workspace);
    for (const auto& [label, config] : tables) cold[label] = run_table(label, options, workspace, config);
  }
  ThreadCount threads(1);
  Workspace workspace(options.workspace);
  for (const auto& [label, config] : tables) {
    CAPTURE(label);
    const TableRun warm = run_table(label, options, workspace, config);
    CHECK(warm.tex == cold[label].tex);
    CHECK(warm.record.at("values") == cold[label].record.at("values"));
    int cold_work = 0;
    for (const auto& [stage, stats] : warm.record.at("cache").items()) {
      CAPTURE(stage);
      CHECK(stats.at("computed").get<int>() == 0);
      cold_work += computed(cold[label].record, stage);
    }
    CHECK(cold_work > 0);  // the cold run did compute what the warm one reused
  }
}

RunOptions small_options(const fs::path& root) { return small_benchmark_run(root); }

DescriptorSpec library_spec(const std::string& name) {
  return parse_descriptor_spec(ConfigNode::load_file(default_experiments_dir() / "descriptors.yaml")[name]);
}

}  // namespace

TEST_CASE(
    "retrieval keys: the codebook ignores the PCA target, every stage follows its inputs, threads do not "
    "matter") {
  const std::vector<std::string> locals = {"a", "b", "c", "d"};
  const std::vector<int> labels = {0, 0, 1, 1};
  AggregationProtocol fair;
  fair.pca_dimensions = 96;
  const RetrievalKeys base = retrieval_keys(locals, labels, fair);
  CHECK(!base.codebook.empty());
  CHECK(!base.projection.empty());
  {
    ThreadCount threads(1);
    const RetrievalKeys one = retrieval_keys(locals, labels, fair);
    CHECK(one.codebook == base.codebook);
    CHECK(one.projection == base.projection);
    CHECK(one.retrieval == base.retrieval);
  }
  // fig:dimensionality: another PCA target refits the projection only.
  AggregationProtocol other_pca = fair;
  other_pca.pca_dimensions = 32;
  const RetrievalKeys pca = retrieval_keys(locals, labels, other_pca);
  CHECK(pca.codebook == base.codebook);
  CHECK(pca.projection != base.projection);
  CHECK(pca.retrieval != base.retrieval);
  AggregationProtocol whiten = fair;
  whiten.pca_whiten = true;
  CHECK(retrieval_keys(locals, labels, whiten).projection != base.projection);
  // A shape's descriptor changes everything downstream.
  const RetrievalKeys changed = retrieval_keys({"a", "b", "c", "e"}, labels, fair);
  CHECK(changed.codebook != base.codebook);
  CHECK(changed.projection != base.projection);
  CHECK(changed.retrieval != base.retrieval);
  // Labels are read by the evaluation only.
  const RetrievalKeys relabelled = retrieval_keys(locals, {0, 1, 0, 1}, fair);
  CHECK(relabelled.codebook == base.codebook);
  CHECK(relabelled.projection == base.projection);
  CHECK(relabelled.retrieval != base.retrieval);
  // Every k-means setting is part of the codebook's key.
  for (int change = 0; change < 7; ++change) {
    CAPTURE(change);
    AggregationProtocol p = fair;
    if (change == 0) p.kmeans.clusters = 8;
    if (change == 1) p.kmeans.seed = 14;
    if (change == 2) p.kmeans.max_iterations = 50;
    if (change == 3) p.kmeans.restarts = 2;
    if (change == 4) p.kmeans.tolerance = 1e-4;
    if (change == 5) p.samples_per_shape = 500;
    if (change == 6) p.sample_seed = 14;
    const RetrievalKeys keys = retrieval_keys(locals, labels, p);
    CHECK(keys.codebook != base.codebook);
    CHECK(keys.retrieval != base.retrieval);
  }
  // The VLAD normalisation changes the codes, not the codebook.
  AggregationProtocol no_sqrt = fair;
  no_sqrt.vlad.signed_sqrt = false;
  const RetrievalKeys normalisation = retrieval_keys(locals, labels, no_sqrt);
  CHECK(normalisation.codebook == base.codebook);
  CHECK(normalisation.projection != base.projection);
  CHECK(normalisation.retrieval != base.retrieval);
  // A split fit: only the fitting shapes' descriptors enter the codebook.
  const RetrievalKeys split = retrieval_keys(locals, labels, fair, {0, 2});
  CHECK(split.codebook != base.codebook);
  CHECK(retrieval_keys({"a", "x", "c", "y"}, labels, fair, {0, 2}).codebook == split.codebook);
  CHECK(retrieval_keys({"a", "x", "c", "y"}, labels, fair, {0, 2}).retrieval != split.retrieval);
  // Pooling has no codebook.
  AggregationProtocol pooled;
  pooled.kind = AggregationKind::pooling;
  CHECK(retrieval_keys(locals, labels, pooled).codebook.empty());
  CHECK(retrieval_keys(locals, labels, pooled).retrieval != base.retrieval);
}

TEST_CASE("local sets: keys follow the descriptor and its normalisation, and equal content hashes alike") {
  const fs::path root = scratch("experiments-cache-local-set");
  WorkspaceOptions options;
  options.cache_root = root / "cache";
  options.data_root = root / "data";
  write_ellipsoid_dataset(options.data_root);
  Workspace workspace(options);
  const Manifest& dataset = workspace.dataset("ellipsoids");
  const DescriptorSpec hks = spec_from_yaml("family: hks\nnormalization: per_shape\n");
  const LocalSet base = local_set(workspace, dataset, hks);
  REQUIRE(base.keys.size() == dataset.shapes.size());
  {
    ThreadCount threads(1);
    CHECK(local_set(workspace, dataset, hks).keys == base.keys);
  }
  DescriptorSpec unnormalised = hks;
  unnormalised.normalization = NormalizationScope::none;
  CHECK(local_set(workspace, dataset, unnormalised).keys[0] != base.keys[0]);
  DescriptorSpec dataset_scope = hks;
  dataset_scope.normalization = NormalizationScope::dataset;
  // A dataset-fitted normalisation makes every shape's key depend on the fitting shapes.
  CHECK(local_set(workspace, dataset, dataset_scope, {0, 1}).keys[5] !=
        local_set(workspace, dataset, dataset_scope, {0, 2}).keys[5]);
  CHECK(local_set(workspace, dataset, hks, {0, 1}).keys == base.keys);  // per-shape: the fit does not matter
  const DescriptorSpec wks = spec_from_yaml("family: wks\nnormalization: per_shape\n");
  CHECK(local_set(workspace, dataset, wks).keys[0] != base.keys[0]);

  // Descriptors computed by a table are keyed by their content.
  const std::vector<Mat> locals = base.load();
  CHECK(local_set_of(locals).keys == local_set_of(base.load()).keys);
  std::vector<Mat> nudged = locals;
  nudged[3](0, 0) = std::nextafter(nudged[3](0, 0), 1e300);
  const LocalSet nudged_set = local_set_of(nudged);
  CHECK(nudged_set.keys[3] != local_set_of(locals).keys[3]);
  CHECK(nudged_set.keys[2] == local_set_of(locals).keys[2]);

  // The cached run gives exactly what fitting and encoding directly gives.
  AggregationProtocol fair;
  fair.pca_dimensions = 4;
  const RetrievalRun cached = run_retrieval(workspace, dataset, base, fair);
  const FittedEncoder direct = fit_encoder(locals, {}, fair);
  const Mat codes = direct.encode(locals);
  CHECK(cached.codes == codes);
  CHECK(cached.scores.map == evaluate_retrieval(cosine_distance_matrix(codes), dataset.label_indices()).map);
  const RetrievalRun again = run_retrieval(workspace, dataset, base, fair);
  CHECK(again.codes == cached.codes);
  CHECK(workspace.cache().stats()["retrieval"].computed == 1);
  CHECK(workspace.cache().stats()["codebook"].computed == 1);
}

TEST_CASE(
    "perturbed descriptor keys: the identity severity is the clean descriptor, every severity its own") {
  const fs::path root = scratch("experiments-cache-perturbed");
  WorkspaceOptions options;
  options.cache_root = root / "cache";
  options.data_root = root / "data";
  write_ellipsoid_dataset(options.data_root);
  Workspace workspace(options);
  const Manifest& dataset = workspace.dataset("ellipsoids");
  const DescriptorSpec hks = spec_from_yaml("family: hks\nnormalization: per_shape\n");
  const Perturbation identity{PerturbationKind::noise, identity_severity(PerturbationKind::noise), 13};
  CHECK(workspace.perturbed_descriptor_keys(dataset, hks, identity) ==
        workspace.descriptor_keys(dataset, hks));
  const Perturbation noise{PerturbationKind::noise, 0.01, 13};
  const auto keys = workspace.perturbed_descriptor_keys(dataset, hks, noise);
  CHECK(keys[0] != workspace.descriptor_key(dataset, 0, hks));
  CHECK(workspace.perturbed_descriptor_keys(dataset, hks,
                                            Perturbation{PerturbationKind::noise, 0.02, 13})[0] != keys[0]);
  CHECK(workspace.perturbed_descriptor_keys(dataset, hks,
                                            Perturbation{PerturbationKind::noise, 0.01, 14})[0] != keys[0]);
  CHECK(workspace.perturbed_descriptor_keys(
            dataset, hks, Perturbation{PerturbationKind::decimation, 0.01, 13})[0] != keys[0]);
  CHECK(workspace.perturbed_descriptor_keys(dataset, spec_from_yaml("family: wks\n"), noise)[0] != keys[0]);
  ThreadCount threads(1);
  CHECK(workspace.perturbed_descriptor_keys(dataset, hks, noise) == keys);
}

TEST_CASE(
    "extraction timings are measured once, reused with their host and date, and measured again with retime") {
  const fs::path root = scratch("experiments-cache-timing");
  WorkspaceOptions options;
  options.cache_root = root / "cache";
  options.data_root = root / "data";
  write_ellipsoid_dataset(options.data_root);
  ExtractionTiming first;
  const DescriptorSpec hks = spec_from_yaml("family: hks\n");
  {
    ThreadCount threads(2);
    Workspace workspace(options);
    const Manifest& dataset = workspace.dataset("ellipsoids");
    first = workspace.extraction_timing(dataset, 1, hks);
    CHECK(!first.reused);
    CHECK(first.seconds > 0);
    CHECK(!first.host.empty());
    CHECK(first.measured_utc.size() == 20);  // 2026-01-01T00:00:00Z
  }
  {
    ThreadCount threads(1);  // another thread count reuses the measurement (and says how it was made)
    Workspace workspace(options);
    const Manifest& dataset = workspace.dataset("ellipsoids");
    const ExtractionTiming reused = workspace.extraction_timing(dataset, 1, hks);
    CHECK(reused.reused);
    CHECK(reused.seconds == first.seconds);
    CHECK(reused.measured_utc == first.measured_utc);
    CHECK(reused.threads == first.threads);
    CHECK(workspace.cache().stats()["extraction-timing"].computed == 0);
    // Another shape or another descriptor is another measurement.
    CHECK(!workspace.extraction_timing(dataset, 2, hks).reused);
    CHECK(!workspace.extraction_timing(dataset, 1, spec_from_yaml("family: hks\ncount: 40\n")).reused);
  }
  options.retime = true;
  Workspace workspace(options);
  const Manifest& dataset = workspace.dataset("ellipsoids");
  const ExtractionTiming measured = workspace.extraction_timing(dataset, 1, hks);
  CHECK(!measured.reused);
  options.retime = false;
  Workspace after(options);
  const ExtractionTiming stored = after.extraction_timing(after.dataset("ellipsoids"), 1, hks);
  CHECK(stored.reused);
  CHECK(stored.seconds == measured.seconds);  // the new measurement replaced the old one
}

TEST_CASE(
    "functional-map and evaluation keys follow the descriptors, the protocol and the map, not the threads") {
  const fs::path root = scratch("experiments-cache-fmap");
  const RunOptions options = small_options(root);
  Workspace workspace(options.workspace);
  const Manifest& dataset = workspace.dataset("synth_faust_reg");
  const ConfigNode matching = ConfigNode::parse(
      "spectrum: {count: 24, shift: -0.01}\nmass: barycentric\n"
      "fit: {k: 12, w_descriptor: 1.0, w_laplacian: 1.0e-2, w_dcomm: 1.0e-1, w_orient: 0, "
      "descriptor_subsample: 1, "
      "normalize_descriptors: true, init: zeros}\nzoomout: {iterations: 4, step: 2}\n",
      "matching.yaml");
  const ConfigNode evaluation =
      ConfigNode::parse("samples: 100\nhit_fraction: 0.1\nseed: 13\n", "evaluation.yaml");
  const experiments::FmapProtocol protocol = experiments::read_fmap_protocol(matching, evaluation);
  const std::vector<experiments::ShapePair> pairs = experiments::same_label_pairs(dataset, 2);
  const std::vector<experiments::PairData> data =
      experiments::load_pairs(workspace, dataset, pairs, protocol);
  const DescriptorSpec dgm = library_spec("dgm");
  const Mat source = experiments::matching_descriptor(workspace, dataset, pairs[0].source, dgm);
  const Mat target = experiments::matching_descriptor(workspace, dataset, pairs[0].target, dgm);
  const std::string key = experiments::functional_map_key(data[0], source, target, protocol, 12);
  {
    ThreadCount threads(1);
    CHECK(experiments::functional_map_key(data[0], source, target, protocol, 12) == key);
  }
  Mat nudged = target;
  nudged(5, 3) += 1e-12;
  CHECK(experiments::functional_map_key(data[0], source, nudged, protocol, 12) != key);
  CHECK(experiments::functional_map_key(data[0], target, source, protocol, 12) != key);
  CHECK(experiments::functional_map_key(data[1], source, target, protocol, 12) != key);  // other spectra
  CHECK(experiments::functional_map_key(data[0], source, target, protocol, 10) != key);
  for (int change = 0; change < 6; ++change) {
    CAPTURE(change);
    experiments::FmapProtocol p = protocol;
    if (change == 0) p.fit.w_dcomm = 0.2;
    if (change == 1) p.fit.w_laplacian = 0.1;
    if (change == 2) p.zoomout_iterations = 3;
    if (change == 3) p.fit.init = FunctionalMapInit::identity;
    if (change == 4) p.fit.max_iterations = 100;
    if (change == 5) p.spectrum.count = 30;
    if (change == 5) {  // another spectrum is another upstream key
      CHECK(experiments::load_pairs(workspace, dataset, pairs, p)[0].source_spectrum_key !=
            data[0].source_spectrum_key);
      continue;
    }
    CHECK(experiments::functional_map_key(data[0], source, target, p, 12) != key);
  }
  experiments::FmapProtocol rescored = protocol;  // scoring is its own stage
  rescored.evaluation.max_samples = 50;
  CHECK(experiments::functional_map_key(data[0], source, target, rescored, 12) == key);
  const std::vector<experiments::PairData> rescored_pairs =
      experiments::load_pairs(workspace, dataset, pairs, rescored);
  std::vector<int> map(source.rows());
  for (std::size_t i = 0; i < map.size(); ++i) map[i] = static_cast<int>(i);
  const std::string evaluation_key = experiments::map_evaluation_key(data[0], map);
  CHECK(experiments::map_evaluation_key(rescored_pairs[0], map) != evaluation_key);
  std::vector<int> other_map = map;
  std::swap(other_map[0], other_map[1]);
  CHECK(experiments::map_evaluation_key(data[0], other_map) != evaluation_key);

  // The cached fit is the fit: a second call computes nothing and returns the same map.
  const experiments::PyfmResult fit = experiments::run_pyfm(data[0], source, target, protocol, 12);
  const experiments::MapQuality quality = experiments::evaluate_map(data[0], fit.point_map);
  const auto before = workspace.cache().stats();
  const experiments::PyfmResult again = experiments::run_pyfm(data[0], source, target, protocol, 12);
  CHECK(again.point_map == fit.point_map);
  CHECK(again.seconds == fit.seconds);
  CHECK(experiments::evaluate_map(data[0], again.point_map).error == quality.error);
  CHECK(workspace.cache().stats()["functional-map"].computed == before.at("functional-map").computed);
  CHECK(workspace.cache().stats()["map-evaluation"].computed == before.at("map-evaluation").computed);
}

TEST_CASE("CSAS and side-classifier keys follow every input and option, not the threads") {
  Mat source = Mat::Random(40, 3), target = Mat::Random(40, 3);
  std::vector<int> correspondence(40);
  for (int i = 0; i < 40; ++i) correspondence[static_cast<std::size_t>(i)] = (i * 7) % 40;
  const CsasOptions csas_options;
  const std::string key = experiments::csas_key(source, target, correspondence, csas_options);
  {
    ThreadCount threads(1);
    CHECK(experiments::csas_key(source, target, correspondence, csas_options) == key);
  }
  CHECK(experiments::csas_key(target, source, correspondence, csas_options) != key);
  std::vector<int> other = correspondence;
  other[0] = -1;
  CHECK(experiments::csas_key(source, target, other, csas_options) != key);
  for (int change = 0; change < 4; ++change) {
    CAPTURE(change);
    CsasOptions o = csas_options;
    if (change == 0) o.lambda = 1e-2;
    if (change == 1) o.train_fraction = 0.6;
    if (change == 2) o.seed = 14;
    if (change == 3) o.ridge.relative_tolerance = 1e-10;
    CHECK(experiments::csas_key(source, target, correspondence, o) != key);
  }

  const std::vector<Mat> descriptors = {Mat::Random(30, 4), Mat::Random(30, 4)};
  const std::vector<std::vector<int>> labels = {std::vector<int>(30, 1), std::vector<int>(30, -1)};
  const SideOptions side_options;
  const std::string side = experiments::side_classifier_key(descriptors, labels, side_options);
  {
    ThreadCount threads(1);
    CHECK(experiments::side_classifier_key(descriptors, labels, side_options) == side);
  }
  std::vector<Mat> changed = descriptors;
  changed[1](2, 2) += 1e-9;
  CHECK(experiments::side_classifier_key(changed, labels, side_options) != side);
  std::vector<std::vector<int>> relabelled = labels;
  relabelled[0][4] = 0;
  CHECK(experiments::side_classifier_key(descriptors, relabelled, side_options) != side);
  for (int change = 0; change < 5; ++change) {
    CAPTURE(change);
    SideOptions o = side_options;
    if (change == 0) o.logistic.lambda = 1e-2;
    if (change == 1) o.logistic.balance_classes = false;
    if (change == 2) o.folds = 2;
    if (change == 3) o.seed = 14;
    if (change == 4) o.max_train_rows_per_shape = 10;
    CHECK(experiments::side_classifier_key(descriptors, labels, o) != side);
  }
}

TEST_CASE("fig:dimensionality fits one codebook per dataset and method and one projection per PCA target") {
  register_paper_experiments();
  const fs::path root = scratch("experiments-cache-dimensionality");
  const RunOptions options = small_options(root);
  Workspace workspace(options.workspace);
  const std::string yaml = read_text(default_experiments_dir() / "fig_dimensionality.yaml");
  const TableRun run = run_table("fig:dimensionality", options, workspace, std::nullopt);
  const ConfigNode config = ConfigNode::parse(yaml, "fig_dimensionality.yaml");
  const std::size_t dimensions = config["dimensions"].as_doubles().size();
  const ConfigNode fair =
      ConfigNode::load_file(default_experiments_dir() / config["protocol_from"].as_string());
  const std::size_t methods = fair["methods"].size();
  REQUIRE(dimensions > 1);
  CHECK(computed(run.record, "codebook") == static_cast<int>(2 * methods));
  CHECK(computed(run.record, "pca-basis") == static_cast<int>(2 * methods * dimensions));
}

TEST_CASE("warm rerun: retrieval, timing and robustness tables are byte-identical and compute nothing") {
  check_warm_rerun(
      "retrieval",
      {
          {"tab:fair-vlad", std::nullopt},
          {"tab:vlad-repeat", std::nullopt},
          {"tab:efficiency", replace_all(read_text(default_experiments_dir() / "tab_efficiency.yaml"),
                                         "shapes: 20", "shapes: 2")},
          {"tab:heat-steps", with_two_timed_shapes("tab_heat_steps")},
          {"tab:robustness-fixed", with_perturbations("tab_robustness_fixed",
                                                      "perturbations:\n  - {kind: noise, severity: 0.005}\n"
                                                      "  - {kind: partial, severity: 0.8}\n")},
      });
}

TEST_CASE("warm rerun: the functional-map tables are byte-identical and compute nothing") {
  const auto quick = [](const std::string& module, const std::string& fit_k, const std::string& small_k) {
    std::string yaml = read_text(default_experiments_dir() / (module + ".yaml"));
    yaml = replace_all(yaml, "pairs: 20", "pairs: 2");
    const auto at = yaml.find("spectrum: {count: ");
    REQUIRE(at != std::string::npos);
    yaml.replace(at, yaml.find(',', at) - at, "spectrum: {count: 24");
    yaml = replace_all(yaml, fit_k, small_k);
    yaml = replace_all(yaml, "zoomout: {iterations: 15, step: 1}", "zoomout: {iterations: 4, step: 2}");
    return replace_all(yaml, "samples: 500", "samples: 100");
  };
  check_warm_rerun("matching",
                   {
                       {"tab:pyfm-correspondence", quick("tab_pyfm_correspondence", "k: 35 ", "k: 12 ")},
                       {"tab:pyfm-bandwidth",
                        replace_all(quick("tab_pyfm_bandwidth", "bases: [32, 64, 96, 128]", "bases: [8, 16]"),
                                    "k: 32 ", "k: 8 ")},
                       {"tab:synchronized-seed-dgm", quick("tab_synchronized_seed_dgm", "k: 128 ", "k: 12 ")},
                   });
}

TEST_CASE("warm rerun: the diagnostic tables are byte-identical and compute nothing") {
  check_warm_rerun("diagnostics", {
                                      {"tab:symmetry-side", std::nullopt},
                                      {"tab:csas-extended", std::nullopt},
                                      {"tab:spectral-compressibility", std::nullopt},
                                      {"tab:information-compression", std::nullopt},
                                      {"tab:seed-permutation", std::nullopt},
                                      {"tab:followup-design-probes", std::nullopt},
                                  });
}
