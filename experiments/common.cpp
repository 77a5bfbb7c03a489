#include "common.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/errors.h"
#include "core/log.h"
#include "core/progress.h"
#include "descriptors/normalization.h"
#include "repro/stages.h"

namespace pr::experiments {

std::vector<NamedMethod> read_methods(ExperimentContext& context, const ConfigNode& list,
                                      const std::vector<std::string>& extra_keys) {
  std::vector<NamedMethod> methods;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    NamedMethod method{item["name"].as_string(), descriptor_from_method(context, item)};
    item.allow(extra_keys);
    item.reject_unknown();
    methods.push_back(std::move(method));
  }
  return methods;
}

std::vector<Variant> read_variants(ExperimentContext& context, const ConfigNode& list,
                                   const std::vector<std::string>& label_keys,
                                   const std::vector<std::string>& extra_keys) {
  std::vector<Variant> variants;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    Variant variant;
    for (const auto& key : label_keys) {
      variant.labels.push_back(item[key].as_string());
      variant.key += (variant.key.empty() ? "" : " / ") + variant.labels.back();
    }
    variant.spec = descriptor_from_method(context, item);
    item.allow(extra_keys);
    item.reject_unknown();
    for (const auto& other : variants)
      if (other.key == variant.key) item.fail("duplicate variant '" + variant.key + "'");
    variants.push_back(std::move(variant));
  }
  if (variants.empty()) list.fail("needs at least one entry");
  return variants;
}

ScoreGrid retrieval_grid(ExperimentContext& context, const std::vector<DatasetColumn>& columns,
                         const std::vector<NamedMethod>& methods,
                         const std::function<const AggregationProtocol&(std::size_t method)>& protocol_of,
                         ExperimentOutput& output) {
  const nlohmann::json published = published_values(context);
  ScoreGrid grid(columns.size(), std::vector<std::optional<RetrievalScores>>(methods.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const DatasetColumn& column = columns[c];
    if (!column.manifest) continue;
    record_heat_resonance(context, column, methods);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const RetrievalRun run =
          run_retrieval(context.workspace, *column.manifest, methods[m].spec, protocol_of(m));
      grid[c][m] = run.scores;
      record_value(output, published, column, methods[m].name,
                   {{"map", run.scores.map}, {"top1", run.scores.top1}});
    }
  }
  return grid;
}

Cell map_top1_cell(const RetrievalScores* scores) {
  Cell cell;
  if (!scores) {
    CellValue na;
    na.text = "n/a";
    cell.parts = {na, na};
    return cell;
  }
  CellValue map, top1;
  map.value = scores->map;
  top1.value = scores->top1;
  cell.parts = {map, top1};
  return cell;
}

Column dataset_metric_column(const DatasetColumn& column,
                             std::vector<std::pair<std::string, Direction>> metrics) {
  Column c;
  c.prefix = column.display;
  c.metrics = std::move(metrics);
  return c;
}

void record_heat_resonance(ExperimentContext& context, const DatasetColumn& column,
                           const std::vector<NamedMethod>& methods) {
  for (const auto& method : methods) {
    if (method.spec.family() != DescriptorFamily::dgm) continue;
    context.record.at("heat_resonance")[column.name][method.name] =
        heat_resonance_report(context.workspace, *column.manifest, method.spec);
  }
}

void record_value(ExperimentOutput& output, const nlohmann::json& published, const DatasetColumn& column,
                  const std::string& row, const nlohmann::json& reproduced) {
  nlohmann::json entry = {{"dataset", column.name}, {"reproduced", reproduced}};
  if (column.synthetic()) {
    entry["published"] = "synthetic: no published value";
  } else if (published.contains(column.role) && published[column.role].contains(row)) {
    entry["published"] = published[column.role][row];
  }
  output.values[column.role][row] = entry;
}

std::vector<NamedAggregation> read_aggregations(const ConfigNode& node) {
  std::vector<NamedAggregation> aggregations;
  for (const std::string& key : node.keys()) aggregations.push_back({key, parse_aggregation(node[key])});
  if (aggregations.empty()) node.fail("needs at least one aggregation");
  return aggregations;
}

nlohmann::json to_json(const std::vector<NamedAggregation>& aggregations) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, protocol] : aggregations) j[name] = to_json(protocol);
  return j;
}

TimingOptions read_timing(const ConfigNode& node) {
  TimingOptions timing;
  timing.shapes = static_cast<int>(node.get_int("shapes", timing.shapes));
  timing.decimals = static_cast<int>(node.get_int("decimals", timing.decimals));
  if (timing.shapes < 0) node.fail("shapes must be >= 0 (0 = all)");
  if (timing.decimals < 0 || timing.decimals > 6) node.fail("decimals must be in 0..6");
  node.reject_unknown();
  return timing;
}

std::vector<std::size_t> spread_indices(std::size_t n, int count) {
  const std::size_t k = count <= 0 ? n : std::min(n, static_cast<std::size_t>(count));
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < k; ++i) indices.push_back(i * n / k);
  return indices;
}

void TimingProvenance::add(const ExtractionTiming& timing) {
  if (timing.measured_utc.empty()) return;  // a shard's stand-in for a shape it does not own
  hosts.insert(timing.host);
  threads.insert(timing.threads);
  if (earliest.empty() || timing.measured_utc < earliest) earliest = timing.measured_utc;
  if (latest.empty() || timing.measured_utc > latest) latest = timing.measured_utc;
  ++(timing.reused ? reused : measured);
}

double mean_extraction_seconds(ExperimentContext& context, const Manifest& dataset,
                               const DescriptorSpec& spec, const TimingOptions& timing,
                               const std::string& label, TimingProvenance* provenance) {
  const auto indices = spread_indices(dataset.shapes.size(), timing.shapes);
  Progress progress("timing " + label + " on " + dataset.name, indices.size(), "extractions");
  double total = 0;
  for (std::size_t index : indices) {
    const ExtractionTiming measurement = context.workspace.extraction_timing(dataset, index, spec);
    total += measurement.seconds;
    if (provenance) provenance->add(measurement);
    progress.tick();
  }
  return indices.empty() ? 0.0 : total / static_cast<double>(indices.size());
}

void add_timing_provenance(ExperimentContext& context, ExperimentOutput& output,
                           const TimingProvenance& provenance) {
  const auto joined = [](const auto& items) {
    std::string text;
    for (const auto& item : items) text += (text.empty() ? "" : ", ") + fmt::format("{}", item);
    return text;
  };
  if (provenance.hosts.empty()) {
    output.header_lines.push_back("runtimes: none measured (no dataset available)");
  } else {
    output.header_lines.push_back(fmt::format(
        "runtimes measured on {} with {} worker thread(s), {} to {} (UTC); recorded in the cache and "
        "reused by later runs, `--retime` measures again; they vary between runs and machines",
        joined(provenance.hosts), joined(provenance.threads), provenance.earliest, provenance.latest));
  }
  context.record.set("timing_provenance", {{"hosts", provenance.hosts},
                                           {"threads", provenance.threads},
                                           {"earliest_utc", provenance.earliest},
                                           {"latest_utc", provenance.latest},
                                           {"measured_by_this_run", provenance.measured},
                                           {"reused_from_cache", provenance.reused},
                                           {"retime", context.workspace.options().retime}});
}

RobustnessRetrieval robustness_retrieval_from_config(const ConfigNode& config) {
  return config.get_choice("retrieval", {"perturbed_set", "perturbed_queries_clean_gallery"},
                           "perturbed_set") == "perturbed_set"
             ? RobustnessRetrieval::perturbed_set
             : RobustnessRetrieval::perturbed_queries_clean_gallery;
}

PerturbedNormalization perturbed_normalization_from_config(const ConfigNode& config) {
  const std::string value =
      config.get_choice("perturbed_normalization", {"own", "clean_shape", "skipped"}, "own");
  return value == "clean_shape" ? PerturbedNormalization::clean_shape
         : value == "skipped"   ? PerturbedNormalization::skipped
                                : PerturbedNormalization::own;
}

RobustnessResult frozen_codebook_drop(ExperimentContext& context, const Manifest& dataset,
                                      const DescriptorSpec& spec, const AggregationProtocol& protocol,
                                      const Perturbation& perturbation, RobustnessRetrieval retrieval,
                                      PerturbedNormalization normalization) {
  Workspace& workspace = context.workspace;
  const LocalSet clean_set = local_set(workspace, dataset, spec);
  const RetrievalRun clean = run_retrieval(workspace, dataset, clean_set, protocol);
  // Other than `own`, the perturbed descriptors are extracted raw and normalised here (clean_shape:
  // with the statistics of the clean shape; skipped: not at all).
  const bool own =
      normalization == PerturbedNormalization::own || spec.normalization == NormalizationScope::none;
  if (!own && normalization == PerturbedNormalization::clean_shape &&
      spec.normalization != NormalizationScope::per_shape)
    throw InvalidInputError("perturbed_normalization clean_shape needs a per_shape normalisation, not " +
                            to_string(spec.normalization));
  DescriptorSpec perturbed_spec = spec;
  if (!own) perturbed_spec.normalization = NormalizationScope::none;
  // Keyed by the clean retrieval (encoder + codes) and the perturbed descriptors' identities, so a
  // rerun neither perturbs nor extracts nor encodes anything.
  std::vector<std::string> upstream = {
      retrieval_keys(clean_set.keys, dataset.label_indices(), protocol).retrieval};
  const std::vector<std::string> perturbed_keys =
      workspace.perturbed_descriptor_keys(dataset, perturbed_spec, perturbation);
  upstream.insert(upstream.end(), perturbed_keys.begin(), perturbed_keys.end());
  nlohmann::json config = {
      {"normalization", to_string(spec.normalization)},
      {"retrieval",
       retrieval == RobustnessRetrieval::perturbed_set ? "perturbed_set" : "perturbed_queries_clean_gallery"},
      {"vertex_counts", [&] {
         std::vector<int> counts;
         for (const auto& shape : dataset.shapes) counts.push_back(shape.vertices);
         return counts;
       }()}};
  if (!own)  // absent by default: keys unchanged
    config["perturbed_normalization"] =
        normalization == PerturbedNormalization::clean_shape ? "clean_shape" : "skipped";
  const std::string key = cache_key(stages::kRobustnessDrop, 1, config, upstream);
  const Mat values = workspace.cache().matrix(stages::kRobustnessDrop, key, [&] {
    std::vector<Mat> perturbed = workspace.perturbed_local_descriptors(dataset, perturbed_spec, perturbation);
    if (!own && normalization == PerturbedNormalization::clean_shape)
      for (std::size_t i = 0; i < perturbed.size(); ++i) {
        const FeatureStandardizer clean_statistics =
            FeatureStandardizer::fit(workspace.raw_local_descriptor(dataset, i, spec));
        perturbed[i] = signed_log(clean_statistics.apply(perturbed[i]));
      }
    const Mat codes = clean.encoder.encode(perturbed);  // frozen: nothing is refitted
    const Mat distances = retrieval == RobustnessRetrieval::perturbed_set
                              ? cosine_distance_matrix(codes)
                              : cosine_distance_matrix(codes, clean.codes);
    const RetrievalScores scores = evaluate_retrieval(distances, dataset.label_indices());
    double ratio = 0;
    for (std::size_t i = 0; i < perturbed.size(); ++i)
      ratio += static_cast<double>(perturbed[i].rows()) / dataset.shapes[i].vertices;
    ratio /= static_cast<double>(perturbed.size());
    Mat packed(4, 1);
    packed << scores.map, scores.top1, clean.scores.map - scores.map, ratio;
    return packed;
  });
  RobustnessResult result;
  result.clean_map = clean.scores.map;
  result.perturbed_map = values(0, 0);
  result.perturbed_top1 = values(1, 0);
  result.drop = values(2, 0);
  result.mean_vertex_ratio = values(3, 0);
  return result;
}

std::vector<Perturbation> read_perturbations(const ConfigNode& list, std::uint64_t seed) {
  std::vector<Perturbation> perturbations;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    PerturbationKind kind;
    try {
      kind = perturbation_kind_from_string(item["kind"].as_string());
    } catch (const InvalidInputError& error) {
      item["kind"].fail(error.what());
    }
    std::vector<double> severities;
    if (item.has("severities"))
      severities = item["severities"].as_doubles();
    else
      severities = {item["severity"].as_double()};
    item.reject_unknown();
    for (double severity : severities) {
      Perturbation p{kind, severity, seed};
      // Validates the severity now, so a config error surfaces before any mesh is touched.
      if (!(severity >= 0) || ((kind == PerturbationKind::partial || kind == PerturbationKind::decimation) &&
                               !(severity > 0 && severity <= 1)))
        item.fail("severity " + std::to_string(severity) +
                  " is outside the valid range: " + severity_meaning(kind));
      perturbations.push_back(p);
    }
  }
  if (perturbations.empty()) list.fail("needs at least one perturbation");
  return perturbations;
}

ExperimentOutput open_table_run(ExperimentContext& context, std::vector<DatasetColumn>& columns) {
  context.config.allow({"caption", "published", "tolerance"});
  context.config.reject_unknown();
  open_datasets(context, columns);
  ExperimentOutput output;
  describe_datasets(context, columns, output);
  return output;
}

Table paper_table(ExperimentContext& context) {
  Table table;
  table.label = context.label;
  table.caption = context.config["caption"].as_string();
  return table;
}

Cell number_or_na(const std::optional<double>& value, int decimals) {
  return value ? Cell::number(*value, decimals) : Cell::text("n/a");
}

void pad_with_not_available(Row& row, const Table& table) {
  while (row.cells.size() < table.columns.size()) row.cells.push_back(Cell::text("n/a"));
}

namespace {

std::vector<ShapePair> pairs_among(const Manifest& dataset, int count,
                                   const std::vector<std::size_t>& eligible) {
  if (count < 1) throw InvalidInputError("same_label_pairs: count must be ≥ 1");
  std::map<std::string, std::vector<std::size_t>> members;  // sorted labels
  for (std::size_t i : eligible) members[dataset.shapes[i].label].push_back(i);
  std::vector<const std::vector<std::size_t>*> labels;
  for (const auto& [label, shapes] : members)
    if (shapes.size() >= 2) labels.push_back(&shapes);
  if (labels.empty()) throw DatasetError(dataset.name + ": no label has two shapes to pair");
  std::vector<ShapePair> pairs;
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for (int j = 0; j < count; ++j) {
    const auto& shapes = *labels[static_cast<std::size_t>(j) % labels.size()];
    const std::size_t round = static_cast<std::size_t>(j) / labels.size();
    const std::size_t m = shapes.size();
    const ShapePair pair{shapes[(2 * round) % m], shapes[(2 * round + 1) % m]};
    if (pair.source == pair.target || !seen.insert({pair.source, pair.target}).second) {
      // A small dataset (the small benchmark) runs on the pairs it has; the record counts them.
      log_warning(fmt::format(
          "{}: only {} distinct same-label pairs of the {} asked for ({} labels with >= 2 shapes)",
          dataset.name, pairs.size(), count, labels.size()));
      break;
    }
    pairs.push_back(pair);
  }
  return pairs;
}

}  // namespace

std::vector<ShapePair> same_label_pairs(const Manifest& dataset, int count) {
  std::vector<std::size_t> all(dataset.shapes.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return pairs_among(dataset, count, all);
}

bool has_ground_truth(const Manifest& dataset, std::size_t index) {
  const ShapeEntry& shape = dataset.shapes.at(index);
  return !shape.correspondence_file.empty() ||
         (!dataset.reference_id.empty() && shape.id == dataset.reference_id);
}

std::vector<std::size_t> shapes_with_ground_truth(const Manifest& dataset) {
  std::vector<std::size_t> shapes;
  for (std::size_t i = 0; i < dataset.shapes.size(); ++i)
    if (has_ground_truth(dataset, i)) shapes.push_back(i);
  return shapes;
}

std::vector<ShapePair> ground_truth_pairs(const Manifest& dataset, int count) {
  const std::vector<std::size_t> eligible = shapes_with_ground_truth(dataset);
  try {
    return pairs_among(dataset, count, eligible);
  } catch (const DatasetError&) {
    throw NotApplicableError(
        fmt::format("{}: no ground truth to evaluate on: {} of {} shapes have a correspondence "
                    "file (gt/) and no label has two of them",
                    dataset.name, eligible.size(), dataset.shapes.size()));
  }
}

double mapped_fraction(const std::vector<int>& map) {
  if (map.empty()) return 0.0;
  std::size_t mapped = 0;
  for (int v : map) mapped += v >= 0 ? 1 : 0;
  return static_cast<double>(mapped) / static_cast<double>(map.size());
}

void report_ground_truth(ExperimentContext& context, Table& table, const Manifest& dataset,
                         const std::vector<double>& vertices_with_image,
                         const std::vector<double>& seeds_moved) {
  const std::size_t with = shapes_with_ground_truth(dataset).size(), total = dataset.shapes.size();
  const double vertices = mean_spread(vertices_with_image).mean;
  nlohmann::json entry = {
      {"shapes_with_ground_truth", with},
      {"shapes", total},
      {"pairs", vertices_with_image.size()},
      {"evaluated_vertex_fraction", vertices},
      {"rule",
       "pairs among shapes with ground truth; only vertices with a ground-truth image are "
       "evaluated; seeds without an image move to the nearest vertex with one"}};
  bool partial = with < total || vertices < 1.0;
  if (!seeds_moved.empty()) {
    entry["seeds_moved_fraction"] = mean_spread(seeds_moved).mean;
    partial = partial || mean_spread(seeds_moved).mean > 0.0;
  }
  context.record.at("ground_truth")[dataset.name] = entry;
  if (!partial) return;
  std::string note = fmt::format(
      "{}: partial ground truth: {} of {} shapes have it (pairs drawn among them); {:.1f}% of "
      "the vertices have a ground-truth image, and only those are evaluated",
      dataset.name, with, total, 100.0 * vertices);
  if (!seeds_moved.empty())
    note += fmt::format("; {:.1f}% of the seeds had none and were moved to the nearest vertex with one",
                        100.0 * mean_spread(seeds_moved).mean);
  table.notes.push_back(note);
}

MeanSpread mean_spread(const std::vector<double>& values) {
  if (values.empty()) return {std::nan(""), std::nan("")};
  double sum = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  double sq = 0.0;
  for (double v : values) sq += (v - mean) * (v - mean);
  return {mean, std::sqrt(sq / static_cast<double>(values.size()))};
}

CsasOptions read_csas_options(const ConfigNode& node) {
  CsasOptions options;
  options.lambda = node.get_double("lambda", options.lambda);
  options.train_fraction = node.get_double("train_fraction", options.train_fraction);
  options.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<std::int64_t>(options.seed)));
  node.reject_unknown();
  if (!(options.lambda > 0)) node.fail("lambda must be > 0");
  if (!(options.train_fraction > 0 && options.train_fraction < 1))
    node.fail("train_fraction must lie in (0, 1)");
  return options;
}

namespace {

constexpr int kCsasStageVersion = 1;            // bump when diagnostics/csas or ridge change their output
constexpr int kSideClassifierStageVersion = 1;  // bump when diagnostics/side_classifier changes

nlohmann::json ridge_json(const RidgeOptions& ridge) {
  return {{"max_iterations", ridge.max_iterations},
          {"relative_tolerance", ridge.relative_tolerance},
          {"max_refinements", ridge.max_refinements}};
}

Mat vector_column(const Vec& v) { return Mat(v); }
Vec column_vector(const Mat& m) { return m.size() == 0 ? Vec() : Vec(m.col(0)); }

}  // namespace

std::string csas_key(const Mat& source, const Mat& target, const std::vector<int>& correspondence,
                     const CsasOptions& options) {
  return cache_key(
      stages::kCsas, kCsasStageVersion,
      {{"lambda", options.lambda},
       {"train_fraction", options.train_fraction},
       {"seed", options.seed},
       {"ridge", ridge_json(options.ridge)}},
      {matrix_content_hash(source), matrix_content_hash(target), ints_content_hash(correspondence)});
}

CsasResult cached_csas(Workspace& workspace, const Mat& source, const Mat& target,
                       const std::vector<int>& correspondence, const CsasOptions& options) {
  const Mat packed =
      workspace.cache().matrix(stages::kCsas, csas_key(source, target, correspondence, options), [&] {
        const CsasResult r = csas(source, target, correspondence, options);
        Mat out(8, 1);
        out << r.direct_cosine, r.csas_r2, r.relative_residual, r.nn_accuracy, r.train_r2, r.train_pairs,
            r.test_pairs, r.ridge_iterations;
        return out;
      });
  CsasResult r;
  r.direct_cosine = packed(0, 0);
  r.csas_r2 = packed(1, 0);
  r.relative_residual = packed(2, 0);
  r.nn_accuracy = packed(3, 0);
  r.train_r2 = packed(4, 0);
  r.train_pairs = static_cast<int>(packed(5, 0));
  r.test_pairs = static_cast<int>(packed(6, 0));
  r.ridge_iterations = static_cast<int>(packed(7, 0));
  return r;
}

std::string side_classifier_key(const std::vector<Mat>& descriptors,
                                const std::vector<std::vector<int>>& labels, const SideOptions& options) {
  std::vector<std::string> upstream;
  for (const Mat& d : descriptors) upstream.push_back(matrix_content_hash(d));
  for (const auto& l : labels) upstream.push_back(ints_content_hash(l));
  const LogisticOptions& logistic = options.logistic;
  return cache_key(stages::kSideClassifier, kSideClassifierStageVersion,
                   {{"lambda", logistic.lambda},
                    {"balance_classes", logistic.balance_classes},
                    {"max_iterations", logistic.max_iterations},
                    {"gradient_tolerance", logistic.gradient_tolerance},
                    {"folds", options.folds},
                    {"seed", options.seed},
                    {"max_train_rows_per_shape", options.max_train_rows_per_shape},
                    {"shapes", descriptors.size()}},
                   upstream);
}

SideResult cached_side_classifier(Workspace& workspace, const std::vector<Mat>& descriptors,
                                  const std::vector<std::vector<int>>& labels, const SideOptions& options) {
  const std::string blob =
      workspace.cache().blob(stages::kSideClassifier, side_classifier_key(descriptors, labels, options), [&] {
        const SideResult r = side_classifier(descriptors, labels, options);
        Mat summary(4, 1);
        summary << r.balanced_accuracy_mean, r.balanced_accuracy_std, r.auc_mean, r.auc_std;
        return PayloadWriter()
            .add(vector_column(r.balanced_accuracy))
            .add(vector_column(r.auc))
            .add(summary)
            .add(r.fold_of_shape)
            .add(r.test_vertices)
            .bytes();
      });
  PayloadReader in(blob);
  SideResult r;
  r.balanced_accuracy = column_vector(in.matrix());
  r.auc = column_vector(in.matrix());
  const Mat summary = in.matrix();
  r.balanced_accuracy_mean = summary(0, 0);
  r.balanced_accuracy_std = summary(1, 0);
  r.auc_mean = summary(2, 0);
  r.auc_std = summary(3, 0);
  r.fold_of_shape = in.ints();
  r.test_vertices = in.ints();
  return r;
}

namespace {

// `text` with each {name} replaced by fill(name).
std::string fill_placeholders(const std::string& text,
                              const std::function<std::string(const std::string&)>& fill) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t open; (open = text.find('{', at)) != std::string::npos;) {
    const std::size_t close = text.find('}', open);
    if (close == std::string::npos) break;  // an unclosed brace is text
    out += text.substr(at, open - at) + fill(text.substr(open + 1, close - open - 1));
    at = close + 1;
  }
  return out + text.substr(at);
}

}  // namespace

std::string Interpretation::say(bool holds, const std::map<std::string, std::string>& fields) const {
  return fill_placeholders(holds ? supported : contrary,
                           [&](const std::string& name) { return fields.at(name); });
}

Interpretation read_interpretation(const ConfigNode& node, const std::vector<std::string>& fields) {
  const auto sentence = [&](const std::string& key) {
    const ConfigNode child = node[key];
    const std::string text = child.as_string();
    fill_placeholders(text, [&](const std::string& name) {
      if (std::find(fields.begin(), fields.end(), name) == fields.end()) {
        std::string known;
        for (const std::string& field : fields) known += (known.empty() ? "{" : ", {") + field + "}";
        child.fail("unknown placeholder {" + name + "} (known: " + (known.empty() ? "none" : known) + ")");
      }
      return std::string();
    });
    return text;
  };
  Interpretation interpretation{sentence("supported"), sentence("contrary")};
  node.reject_unknown();
  return interpretation;
}

}  // namespace pr::experiments
