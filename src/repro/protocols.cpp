#include "repro/protocols.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/sha256.h"
#include "repro/record.h"
#include "repro/stages.h"

namespace pr {
namespace {

void merge_into(nlohmann::json& base, const nlohmann::json& overlay) {
  if (!base.is_object() || !overlay.is_object()) {
    base = overlay;
    return;
  }
  for (auto it = overlay.begin(); it != overlay.end(); ++it) merge_into(base[it.key()], it.value());
}

ConfigNode descriptor_library(ExperimentContext& context) {
  return ConfigNode::load_file(context.experiments_dir / "descriptors.yaml", context.descriptor_overrides,
                               ConfigOverride::File::descriptors);
}

}  // namespace

DescriptorSpec named_descriptor(ExperimentContext& context, const std::string& name) {
  const ConfigNode library = descriptor_library(context);
  if (!library.has(name)) {
    std::string message = "unknown descriptor '" + name + "'";
    const auto hints = close_matches(name, library.keys());
    if (!hints.empty()) message += " (did you mean '" + hints.front() + "'?)";
    library.fail(message);
  }
  return parse_descriptor_spec(library[name]);
}

nlohmann::json merged_descriptor_settings(const std::filesystem::path& library_file, const std::string& name,
                                          const nlohmann::json& overrides) {
  const ConfigNode library = ConfigNode::load_file(library_file);
  if (!library.has(name)) {
    std::string message = "unknown descriptor '" + name + "'";
    const auto hints = close_matches(name, library.keys());
    if (!hints.empty()) message += " (did you mean '" + hints.front() + "'?)";
    library.fail(message);
  }
  if (!overrides.is_null() && !overrides.is_object())
    throw InvalidInputError("descriptor overrides must be a mapping of keys, got " + overrides.dump());
  nlohmann::json merged = library[name].to_json();
  if (!overrides.is_null()) merge_into(merged, overrides);
  return merged;
}

DescriptorSpec resolve_descriptor(const std::filesystem::path& library_file, const std::string& name,
                                  const nlohmann::json& overrides, const std::string& where) {
  const nlohmann::json merged = merged_descriptor_settings(library_file, name, overrides);
  if (overrides.is_null() || overrides.empty())
    return parse_descriptor_spec(ConfigNode::load_file(library_file)[name]);
  return parse_descriptor_spec(
      ConfigNode::parse(merged.dump(), library_file.string() + ": " + name + " with " + where));
}

DescriptorSpec descriptor_from_method(ExperimentContext& context, const ConfigNode& method) {
  const std::string name = method["descriptor"].as_string();
  if (!method.has("with")) return named_descriptor(context, name);
  const ConfigNode library = descriptor_library(context);
  if (!library.has(name)) method.fail("unknown descriptor '" + name + "' (see descriptors.yaml)");
  nlohmann::json merged = library[name].to_json();
  merge_into(merged, method["with"].to_json());
  const ConfigNode node = ConfigNode::parse(
      merged.dump(), method.source() + ": " + method.path() + " (" + name + " with overrides)");
  return parse_descriptor_spec(node);
}

AggregationProtocol parse_aggregation(const ConfigNode& node) {
  AggregationProtocol p;
  p.kind = node.get_choice("kind", {"pooling", "vlad"}, "vlad") == "vlad" ? AggregationKind::vlad
                                                                          : AggregationKind::pooling;
  p.kmeans.clusters = static_cast<int>(node.get_int("clusters", p.kmeans.clusters));
  p.kmeans.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<std::int64_t>(p.kmeans.seed)));
  p.kmeans.max_iterations = static_cast<int>(node.get_int("max_iterations", p.kmeans.max_iterations));
  p.kmeans.restarts = static_cast<int>(node.get_int("restarts", p.kmeans.restarts));
  p.samples_per_shape = static_cast<int>(node.get_int("samples_per_shape", p.samples_per_shape));
  p.sample_seed =
      static_cast<std::uint64_t>(node.get_int("sample_seed", static_cast<std::int64_t>(p.sample_seed)));
  if (node.has("normalization")) {
    const auto steps = node["normalization"].as_strings();
    p.vlad.signed_sqrt = p.vlad.intra_l2 = p.vlad.global_l2 = false;
    for (const auto& s : steps) {
      if (s == "signed_sqrt")
        p.vlad.signed_sqrt = true;
      else if (s == "intra_l2")
        p.vlad.intra_l2 = true;
      else if (s == "l2")
        p.vlad.global_l2 = true;
      else
        node["normalization"].fail("unknown VLAD normalisation step '" + s + "' (signed_sqrt, intra_l2, l2)");
    }
  }
  p.pca_dimensions = static_cast<int>(node.get_int("pca_dimensions", p.pca_dimensions));
  p.pca_whiten = node.get_bool("pca_whiten", p.pca_whiten);
  if (p.kmeans.clusters < 1) node.fail("clusters must be positive");
  node.reject_unknown();
  return p;
}

nlohmann::json to_json(const AggregationProtocol& p) {
  std::vector<std::string> norm;
  if (p.vlad.signed_sqrt) norm.push_back("signed_sqrt");
  if (p.vlad.intra_l2) norm.push_back("intra_l2");
  if (p.vlad.global_l2) norm.push_back("l2");
  nlohmann::json j = {
      {"kind", to_string(p.kind)}, {"pca_dimensions", p.pca_dimensions}, {"pca_whiten", p.pca_whiten}};
  if (p.kind == AggregationKind::vlad) {
    j["clusters"] = p.kmeans.clusters;
    j["seed"] = p.kmeans.seed;
    j["max_iterations"] = p.kmeans.max_iterations;
    j["restarts"] = p.kmeans.restarts;
    j["samples_per_shape"] = p.samples_per_shape;
    j["sample_seed"] = p.sample_seed;
    j["normalization"] = norm;
  }
  return j;
}

std::string display_name(const std::string& name) {
  static const std::map<std::string, std::string> names = {
      {"faust_reg", "FAUST-Reg"},    {"tosca", "TOSCA"}, {"kids", "Kids"},
      {"shrec20b", "SHREC20B"},      {"scape", "SCAPE"}, {"synth_faust_reg", "Synth-FAUST-Reg"},
      {"synth_tosca", "Synth-TOSCA"}};
  auto it = names.find(name);
  return it == names.end() ? name : it->second;
}

std::vector<DatasetColumn> read_dataset_columns(ExperimentContext& context, const ConfigNode& list) {
  std::vector<DatasetColumn> columns;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    DatasetColumn column;
    column.role = item["role"].as_string();
    column.name = item["name"].as_string();
    item.reject_unknown();
    columns.push_back(column);
  }
  if (!context.dataset_override.empty()) {
    // --datasets replaces the column list. Each entry takes a role (the paper's column): `role=name`
    // names it; a name equal to a configured role takes that role (`--datasets faust_reg,tosca` on a
    // table with faust_reg/kids/tosca columns fills faust_reg and tosca); any other name takes the
    // role of the configured column at its position (extra names are their own role).
    std::vector<DatasetColumn> replaced;
    for (std::size_t i = 0; i < context.dataset_override.size(); ++i) {
      const std::string& entry = context.dataset_override[i];
      DatasetColumn column;
      const auto equals = entry.find('=');
      const bool names_a_role = std::any_of(columns.begin(), columns.end(),
                                            [&](const DatasetColumn& c) { return c.role == entry; });
      if (equals != std::string::npos) {
        column.role = entry.substr(0, equals);
        column.name = entry.substr(equals + 1);
        if (column.role.empty() || column.name.empty())
          throw ConfigError("--datasets", "entry '" + entry + "': expected role=name");
      } else {
        column.name = entry;
        column.role = names_a_role ? entry : i < columns.size() ? columns[i].role : entry;
      }
      column.requested = true;
      replaced.push_back(column);
    }
    columns = std::move(replaced);
  }
  for (auto& column : columns) column.display = display_name(column.name);
  return columns;
}

void open_datasets(ExperimentContext& context, std::vector<DatasetColumn>& columns) {
  for (auto& column : columns) {
    ExperimentContext::OpenedColumn opened{column.role, column.name, column.display, {}};
    column.manifest = nullptr;
    if (const auto failed = context.failed_columns.find(column.name);
        failed != context.failed_columns.end()) {
      // In an earlier attempt (registry.h).
      column.unavailable = (failed->second.not_applicable ? "n/a: " : "failed: ") + failed->second.reason;
    } else {
      column.unavailable = context.workspace.unavailable_reason(column.name);
      // A dataset named by --datasets must exist; one that exists but is unusable fails its column.
      if (!column.unavailable.empty() && column.requested)
        throw RequestedDatasetError("--datasets " + column.name + ": " + column.unavailable);
      if (column.unavailable.empty()) {
        try {
          column.manifest = &context.workspace.dataset(column.name);
          opened.folder = column.manifest->folder;
        } catch (const DatasetError& error) {
          // Present but unusable (e.g. a manifest listing missing files): this column fails, the others run.
          context.failed_columns[column.name] = {error.what(), false};
          column.unavailable = "failed: " + std::string(error.what());
        }
      }
    }
    auto& seen = context.opened_columns;
    if (std::none_of(seen.begin(), seen.end(), [&](const auto& c) { return c.name == column.name; }))
      seen.push_back(std::move(opened));
  }
}

namespace {

// Bump when the payload or the arithmetic of a stage changes.
constexpr int kLocalSetVersion = 1;
constexpr int kCodebookStageVersion = 1;
constexpr int kProjectionStageVersion = 1;
constexpr int kRetrievalStageVersion = 1;

Vec column_or_empty(const Mat& m) { return m.size() == 0 ? Vec() : Vec(m.col(0)); }

std::string serialize_pca(const PcaModel& pca) {
  return PayloadWriter().add(Mat(pca.mean)).add(pca.components).add(Mat(pca.variances)).bytes();
}

PcaModel deserialize_pca(const std::string& blob, bool whiten) {
  PayloadReader in(blob);
  PcaModel pca;
  pca.mean = column_or_empty(in.matrix());
  pca.components = in.matrix();
  pca.variances = column_or_empty(in.matrix());
  pca.whiten = whiten;
  return pca;
}

// Codes, (map, top1) and the per-query average precisions (NaN for a query without relevant shapes).
std::string serialize_retrieval(const Mat& codes, const RetrievalScores& scores) {
  Mat summary(2, 1);
  summary << scores.map, scores.top1;
  const Mat precision = Eigen::Map<const Vec>(scores.average_precision.data(),
                                              static_cast<Eigen::Index>(scores.average_precision.size()));
  return PayloadWriter().add(codes).add(summary).add(precision).bytes();
}

void deserialize_retrieval(const std::string& blob, RetrievalRun& run) {
  PayloadReader in(blob);
  run.codes = in.matrix();
  const Mat summary = in.matrix();
  const Mat precision = in.matrix();
  if (summary.size() != 2) throw CacheCorruptionError("retrieval entry: bad score summary");
  run.scores.map = summary(0, 0);
  run.scores.top1 = summary(1, 0);
  run.scores.average_precision.assign(precision.data(), precision.data() + precision.size());
}

bool fitted_scope(NormalizationScope scope) {
  return scope != NormalizationScope::none && scope != NormalizationScope::per_shape;
}

nlohmann::json kmeans_json(const AggregationProtocol& p) {
  return {{"clusters", p.kmeans.clusters},
          {"seed", p.kmeans.seed},
          {"max_iterations", p.kmeans.max_iterations},
          {"tolerance", p.kmeans.tolerance},
          {"restarts", p.kmeans.restarts},
          {"samples_per_shape", p.samples_per_shape},
          {"sample_seed", p.sample_seed}};
}

nlohmann::json code_json(const AggregationProtocol& p) {
  nlohmann::json j = {{"kind", to_string(p.kind)}};
  if (p.kind == AggregationKind::vlad)
    j["vlad"] = {
        {"signed_sqrt", p.vlad.signed_sqrt}, {"intra_l2", p.vlad.intra_l2}, {"global_l2", p.vlad.global_l2}};
  return j;
}

}  // namespace

LocalSet local_set(Workspace& workspace, const Manifest& dataset, const DescriptorSpec& spec,
                   const std::vector<int>& fit) {
  const std::vector<std::string> raw = workspace.descriptor_keys(dataset, spec);
  LocalSet set;
  const bool fitted = fitted_scope(spec.normalization);
  const nlohmann::json config = {{"normalization", to_string(spec.normalization)},
                                 {"fit", fitted ? fit : std::vector<int>{}}};
  for (const std::string& key : raw) {
    std::vector<std::string> upstream = {key};
    if (fitted) upstream.insert(upstream.end(), raw.begin(), raw.end());  // statistics of the fitting shapes
    set.keys.push_back(cache_key(stages::kLocalDescriptor, kLocalSetVersion, config, upstream));
  }
  set.load = [&workspace, &dataset, spec, fit] { return workspace.local_descriptors(dataset, spec, fit); };
  return set;
}

LocalSet local_set_of(std::vector<Mat> locals) {
  LocalSet set;
  for (const Mat& local : locals) set.keys.push_back(matrix_content_hash(local));
  auto shared = std::make_shared<std::vector<Mat>>(std::move(locals));
  set.load = [shared] { return *shared; };
  return set;
}

RetrievalKeys retrieval_keys(const std::vector<std::string>& local_keys, const std::vector<int>& labels,
                             const AggregationProtocol& protocol, const std::vector<int>& fit) {
  std::vector<std::string> fit_keys;
  if (fit.empty())
    fit_keys = local_keys;
  else
    for (int i : fit) fit_keys.push_back(local_keys.at(static_cast<std::size_t>(i)));
  RetrievalKeys keys;
  std::vector<std::string> code_upstream;  // what a shape's code depends on besides its own descriptor
  if (protocol.kind == AggregationKind::vlad) {
    keys.codebook = cache_key(stages::kCodebook, kCodebookStageVersion,
                              {{"kmeans", kmeans_json(protocol)}, {"fit", fit}}, fit_keys);
    code_upstream.push_back(keys.codebook);
  }
  if (protocol.pca_dimensions > 0) {
    std::vector<std::string> upstream = code_upstream;
    upstream.insert(upstream.end(), fit_keys.begin(), fit_keys.end());
    keys.projection = cache_key(stages::kPcaBasis, kProjectionStageVersion,
                                {{"codes", code_json(protocol)},
                                 {"dimensions", protocol.pca_dimensions},
                                 {"whiten", protocol.pca_whiten},
                                 {"fit", fit}},
                                upstream);
    code_upstream.push_back(keys.projection);
  }
  std::vector<std::string> upstream = code_upstream;
  upstream.insert(upstream.end(), local_keys.begin(), local_keys.end());
  keys.retrieval = cache_key(
      stages::kRetrieval, kRetrievalStageVersion,
      {{"codes", code_json(protocol)}, {"pca", protocol.pca_dimensions > 0}, {"labels", labels}}, upstream);
  return keys;
}

RetrievalRun run_retrieval(Workspace& workspace, const Manifest& dataset, const LocalSet& set,
                           const AggregationProtocol& protocol, const std::vector<int>& fit) {
  std::shared_ptr<const std::vector<Mat>> loaded;
  const auto locals = [&]() -> const std::vector<Mat>& {
    if (!loaded) {
      Sha256 identity;
      for (const std::string& key : set.keys) identity.update(key);
      loaded = workspace.recent_locals(identity.hex_digest(), set.load);
    }
    return *loaded;
  };
  std::optional<StageTimer> timer;
  if (workspace.record())
    timer.emplace(*workspace.record(), "aggregate+retrieval:" + to_string(protocol.kind));
  const std::vector<int> labels = dataset.label_indices();
  const RetrievalKeys keys = retrieval_keys(set.keys, labels, protocol, fit);
  Cache& cache = workspace.cache();
  RetrievalRun run;
  run.encoder.protocol = protocol;
  if (!keys.codebook.empty()) {
    run.encoder.codebook = KMeansModel{};
    run.encoder.codebook->centroids = cache.matrix(
        stages::kCodebook, keys.codebook, [&] { return fit_codebook(locals(), fit, protocol)->centroids; });
  }
  if (!keys.projection.empty()) {
    const std::string blob = cache.blob(stages::kPcaBasis, keys.projection, [&] {
      return serialize_pca(*fit_projection(run.encoder, locals(), fit));
    });
    run.encoder.pca = deserialize_pca(blob, protocol.pca_whiten);
  }
  const std::string blob = cache.blob(stages::kRetrieval, keys.retrieval, [&] {
    const Mat codes = run.encoder.encode(locals());
    return serialize_retrieval(codes, evaluate_retrieval(cosine_distance_matrix(codes), labels));
  });
  deserialize_retrieval(blob, run);
  return run;
}

RetrievalRun run_retrieval(Workspace& workspace, const Manifest& dataset, const DescriptorSpec& spec,
                           const AggregationProtocol& protocol, const std::vector<int>& fit) {
  return run_retrieval(workspace, dataset, local_set(workspace, dataset, spec, fit), protocol, fit);
}

nlohmann::json heat_resonance_report(Workspace& workspace, const Manifest& dataset,
                                     const DescriptorSpec& spec) {
  const std::vector<double>& scales = spec.dgm().heat.scales;
  const std::size_t n = dataset.shapes.size();
  std::vector<std::vector<double>> distance(scales.size(), std::vector<double>(n));
  std::vector<int> beyond(scales.size(), 0);  // 1/t above the largest computed eigenvalue
  std::vector<std::vector<char>> above(scales.size(), std::vector<char>(n, 0));
  parallel_for(n, [&](std::size_t i) {
    const Vec values = workspace.eigenvalues(dataset, i, SpectrumOptions{}, spec.mass);
    for (std::size_t j = 0; j < scales.size(); ++j) {
      const double inverse = 1.0 / scales[j];
      distance[j][i] = (values.array() - inverse).abs().minCoeff();
      above[j][i] = inverse > values.maxCoeff();
    }
  });
  nlohmann::json report = {{"system", to_string(spec.dgm().heat.system)},
                           {"eigenpairs", SpectrumOptions{}.count},
                           {"scales", nlohmann::json::array()}};
  for (std::size_t j = 0; j < scales.size(); ++j) {
    std::vector<double> d = distance[j];
    std::sort(d.begin(), d.end());
    for (char a : above[j]) beyond[j] += a;
    const double inverse = 1.0 / scales[j];
    report["scales"].push_back({{"t", scales[j]},
                                {"inverse_t", inverse},
                                {"min_distance", d.front()},
                                {"median_distance", d[d.size() / 2]},
                                {"max_distance", d.back()},
                                {"min_relative_distance", d.front() / inverse},
                                {"shapes_with_inverse_t_beyond_spectrum", beyond[j]}});
  }
  return report;
}

void describe_datasets(ExperimentContext& context, const std::vector<DatasetColumn>& columns,
                       ExperimentOutput& output) {
  nlohmann::json datasets = nlohmann::json::array();
  for (const auto& column : columns) {
    nlohmann::json d = {{"role", column.role}, {"name", column.name}};
    if (!column.manifest) {
      d["available"] = false;
      d["reason"] = column.unavailable;
      output.header_lines.push_back(column.name +
                                    ": not available, column left empty: " + column.unavailable);
    } else {
      const Manifest& m = *column.manifest;
      d["available"] = true;
      d["synthetic"] = m.synthetic;
      d["paper_dataset"] = m.paper_dataset;
      d["shapes"] = m.shapes.size();
      d["classes"] = m.num_classes();
      d["manifest_sha256"] = sha256_file(m.folder / "manifest.yaml");
      if (!m.skipped.empty()) {
        d["skipped_shapes"] = m.skipped;  // --skip-bad
        output.header_lines.push_back(column.name + ": " + std::to_string(m.skipped.size()) +
                                      " unusable shapes left out by --skip-bad (listed in the run record)");
      }
      d["generator"] = m.generator;
      if (const auto summary = context.workspace.synthetic_summary(column.name))
        d["synthetic_summary"] = {{"shapes", summary->shapes},
                                  {"classes", summary->classes},
                                  {"mean_vertices", summary->mean_vertices},
                                  {"mean_edge_length_distortion", summary->mean_edge_length_distortion}};
      if (m.synthetic)
        output.header_lines.push_back(column.name + ": built-in synthetic stand-in for " + column.role +
                                      " -- not the real dataset; no published value is compared");
      else
        output.header_lines.push_back(column.name + ": prepared dataset, manifest sha256 " +
                                      d["manifest_sha256"].get<std::string>());
    }
    datasets.push_back(d);
  }
  context.record.set("datasets", datasets);
}

nlohmann::json published_values(ExperimentContext& context) {
  if (!context.config.has("published")) return nlohmann::json::object();
  return context.config["published"].to_json();
}

const std::vector<CascadeStage>& protocol_cascade() {
  static const std::vector<CascadeStage> cascade = {
      {"field",
       {"field", "heat", "seeds"},
       {},
       "src/fields",
       {descriptor_stage(DescriptorFamily::dgm), stages::kDgmDetails}},
      {"local descriptor",
       {"family", "moments"},
       {},
       "src/descriptors",
       {stages::kSpectrum, stages::kEigenvalues, std::string(stages::kDescriptorPrefix) + "<family>"}},
      {"normalisation", {"normalization"}, {}, "src/descriptors/normalization.h", {}},
      {"aggregation",
       {},
       {"kind", "normalization", "pca_dimensions"},
       "src/aggregate",
       {stages::kPcaBasis, stages::kRetrieval}},
      {"codebook",
       {},
       {"clusters", "seed", "restarts", "samples_per_shape", "sample_seed"},
       "src/aggregate/kmeans.h",
       {stages::kCodebook}},
      {"metric", {}, {}, "src/retrieval", {}},
      {"solver interface", {}, {}, "src/matching", {}},
  };
  return cascade;
}

}  // namespace pr
