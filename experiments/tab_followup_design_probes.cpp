// tab:followup-design-probes: three follow-up probes on DGM's retrieval shortfall under the fair
// VLAD + PCA-96 protocol: (a) Gaussian noise on the raw implicit response before clipping / Eq. 2,
// (b) one shared VLAD codebook over concatenated local descriptors (spectral pair with and without
// DGM), (c) late fusion of per-method cosine distances with a DGM weight grid.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"
#include "retrieval/metrics.h"

namespace pr::experiments {

namespace {


// "0.361 clean; \best{0.377} best": the larger displayed value is bold (both on a tie), as in the paper.
Cell pair_cell(double first, const std::string& first_label, double second, const std::string& second_label) {
  const std::string a = format_number(first), b = format_number(second);
  const double shown_a = std::stod(a), shown_b = std::stod(b);
  const auto mark = [](const std::string& text, bool best) { return best ? "\\best{" + text + "}" : text; };
  return Cell::text(mark(a, shown_a >= shown_b) + " " + first_label + "; " + mark(b, shown_b >= shown_a) + " " + second_label);
}

enum class BlockScaling { none, unit_rms };

// Column-wise concatenation of per-method local descriptors (each as its spec normalises it). With
// unit_rms, each block is scaled by one dataset-wide factor so its mean squared row norm is 1: no
// block dominates the k-means distances merely by its magnitude.
std::vector<Mat> concatenate_locals(const std::vector<std::vector<Mat>>& blocks, BlockScaling scaling) {
  const std::size_t shapes = blocks.front().size();
  std::vector<double> factor(blocks.size(), 1.0);
  if (scaling == BlockScaling::unit_rms)
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      double sum = 0, rows = 0;
      for (const Mat& local : blocks[b]) {
        sum += local.squaredNorm();
        rows += static_cast<double>(local.rows());
      }
      if (!(sum > 0)) throw NumericalError("local concatenation: block " + std::to_string(b) + " is all zero");
      factor[b] = 1.0 / std::sqrt(sum / rows);
    }
  std::vector<Mat> out(shapes);
  for (std::size_t s = 0; s < shapes; ++s) {
    Eigen::Index width = 0;
    for (const auto& block : blocks) width += block[s].cols();
    out[s].resize(blocks.front()[s].rows(), width);
    Eigen::Index at = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const Mat& local = blocks[b][s];
      if (local.rows() != out[s].rows()) throw InvalidInputError("local concatenation: row counts differ on shape " + std::to_string(s));
      out[s].middleCols(at, local.cols()) = scaling == BlockScaling::none ? local : Mat(factor[b] * local);
      at += local.cols();
    }
  }
  return out;
}

// One codebook over the concatenated locals (cached by their content hashes).
RetrievalScores shared_codebook_scores(Workspace& workspace, std::vector<Mat> locals, const Manifest& dataset,
                                       const AggregationProtocol& protocol) {
  return run_retrieval(workspace, dataset, local_set_of(std::move(locals)), protocol).scores;
}

}  // namespace

ExperimentOutput run_tab_followup_design_probes(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);

  const ConfigNode noise_node = config["noise"];
  const DescriptorSpec noisy_base = descriptor_from_method(context, noise_node["method"]);
  noise_node["method"].reject_unknown();
  if (noisy_base.family != DescriptorFamily::dgm || noisy_base.dgm.field != DgmField::implicit_heat)
    noise_node["method"].fail("needs a DGM descriptor with the implicit heat field (the raw response is perturbed)");
  const std::vector<double> sigmas = noise_node["sigmas"].as_doubles();
  const auto noise_seed = static_cast<std::uint64_t>(noise_node.get_int("seed", 13));
  if (sigmas.empty()) noise_node["sigmas"].fail("needs at least one sigma");
  for (double s : sigmas)
    if (!(s >= 0)) noise_node["sigmas"].fail("every sigma must be >= 0");
  noise_node.reject_unknown();

  const ConfigNode concat_node = config["concatenation"];
  const auto spectral = read_methods(context, concat_node["spectral"]);
  const auto added = read_methods(context, concat_node["added"]);
  const BlockScaling scaling =
      concat_node.get_choice("block_scaling", {"none", "unit_rms"}, "unit_rms") == "none" ? BlockScaling::none : BlockScaling::unit_rms;
  if (spectral.empty()) concat_node["spectral"].fail("needs at least one method");
  concat_node.reject_unknown();

  const ConfigNode fusion_node = config["fusion"];
  const auto base_methods = read_methods(context, fusion_node["base"]);
  const auto auxiliary = read_methods(context, fusion_node["auxiliary"]);
  const std::vector<double> weights = fusion_node["weights"].as_doubles();
  if (base_methods.empty()) fusion_node["base"].fail("needs at least one method");
  if (auxiliary.size() != 1) fusion_node["auxiliary"].fail("needs exactly one method (the DGM distance)");
  if (weights.empty()) fusion_node["weights"].fail("needs at least one weight");
  for (double w : weights)
    if (!(w >= 0)) fusion_node["weights"].fail("every weight must be >= 0");
  fusion_node.reject_unknown();

  const double small_gain = config.get_double("small_gain", 0.03);
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set("aggregation", to_json(protocol));

  Table table = paper_table(context);
  table.columns.push_back(Column{"probe", {}, "p{0.24\\linewidth}", false});
  for (const auto& column : columns)
    table.columns.push_back(Column{column.display, {{"mAP", Direction::higher}}, "p{0.20\\linewidth}", false});
  table.columns.push_back(Column{"interpretation", {}, "p{0.25\\linewidth}", false});

  std::vector<Row> rows(3);
  rows[0].cells.push_back(Cell::text("Raw-response DGM noise, VLAD"));
  std::string concat_name = "Local ";
  for (std::size_t i = 0; i < added.size(); ++i) concat_name += added[i].name + "+";
  for (std::size_t i = 0; i < spectral.size(); ++i) concat_name += (i ? "+" : "") + spectral[i].name;
  rows[1].cells.push_back(Cell::text(concat_name + ", VLAD"));
  rows[2].cells.push_back(Cell::text("Late distance fusion with " + auxiliary.front().name));

  // Per available dataset: the differences the interpretation column quotes.
  struct Effects {
    std::string display;
    double noise_gain = 0, concat_change = 0, fusion_gain = 0, fusion_largest_weight_change = 0;
  };
  std::vector<Effects> effects;
  const auto spec_list_json = [](const std::vector<NamedMethod>& methods) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& m : methods) j.push_back({{"name", m.name}, {"descriptor", m.spec.to_json()}});
    return j;
  };
  context.record.set("methods", {{"noise", noisy_base.to_json()},
                                 {"spectral", spec_list_json(spectral)},
                                 {"added", spec_list_json(added)},
                                 {"fusion_base", spec_list_json(base_methods)},
                                 {"fusion_auxiliary", spec_list_json(auxiliary)}});

  for (const auto& column : columns) {
    if (!column.manifest) {
      for (auto& row : rows) row.cells.push_back(Cell::text("n/a"));
      continue;
    }
    const Manifest& dataset = *column.manifest;
    Effects effect;
    effect.display = column.display;

    // (a) Noise on the raw implicit response (DgmOptions::noise_sigma), one full DGM pass per sigma.
    const double clean = run_retrieval(context.workspace, dataset, noisy_base, protocol).scores.map;
    nlohmann::json per_sigma = nlohmann::json::object();
    double best = -1, best_sigma = 0;
    for (double sigma : sigmas) {
      DescriptorSpec spec = noisy_base;
      spec.dgm.noise_sigma = sigma;
      spec.dgm.noise_seed = noise_seed;
      const double map = run_retrieval(context.workspace, dataset, spec, protocol).scores.map;
      per_sigma[fmt::format("{:g}", sigma)] = map;
      if (map > best) best = map, best_sigma = sigma;
    }
    rows[0].cells.push_back(pair_cell(clean, "clean", best, "best"));
    effect.noise_gain = best - clean;
    record_value(output, published, column, "raw_response_noise",
                 {{"clean", clean}, {"best", best}, {"best_sigma", best_sigma}, {"gain", effect.noise_gain},
                  {"map_by_sigma", per_sigma}});

    // (b) One shared codebook over the concatenated local descriptors.
    std::vector<std::vector<Mat>> blocks;
    for (const auto& m : spectral) blocks.push_back(context.workspace.local_descriptors(dataset, m.spec));
    const double spectral_map =
        shared_codebook_scores(context.workspace, concatenate_locals(blocks, scaling), dataset, protocol).map;
    std::vector<std::vector<Mat>> with_added;
    for (const auto& m : added) with_added.push_back(context.workspace.local_descriptors(dataset, m.spec));
    with_added.insert(with_added.end(), blocks.begin(), blocks.end());
    const double with_map =
        shared_codebook_scores(context.workspace, concatenate_locals(with_added, scaling), dataset, protocol)
            .map;
    rows[1].cells.push_back(pair_cell(spectral_map, "spectral", with_map, "with " + added.front().name));
    effect.concat_change = with_map - spectral_map;
    record_value(output, published, column, "local_concatenation",
                 {{"spectral", spectral_map}, {"with_dgm", with_map}, {"change", effect.concat_change}});

    // (c) Late fusion: Σ D_m / median(D_m) over the base methods + w · D_aux / median(D_aux).
    std::vector<Mat> distances;
    for (const auto& m : base_methods)
      distances.push_back(cosine_distance_matrix(run_retrieval(context.workspace, dataset, m.spec, protocol).codes));
    distances.push_back(cosine_distance_matrix(run_retrieval(context.workspace, dataset, auxiliary.front().spec, protocol).codes));
    const auto labels = dataset.label_indices();
    std::vector<double> fusion_weights(distances.size(), 1.0);
    fusion_weights.back() = 0.0;
    const double base = evaluate_retrieval(fuse_distances(distances, fusion_weights), labels).map;
    nlohmann::json per_weight = nlohmann::json::object();
    double fused_best = -1, best_weight = 0, largest_weight_map = base;
    for (double w : weights) {
      fusion_weights.back() = w;
      const double map = evaluate_retrieval(fuse_distances(distances, fusion_weights), labels).map;
      per_weight[fmt::format("{:g}", w)] = map;
      if (map > fused_best) fused_best = map, best_weight = w;
      if (w == *std::max_element(weights.begin(), weights.end())) largest_weight_map = map;
    }
    rows[2].cells.push_back(pair_cell(base, "base", fused_best, "best"));
    effect.fusion_gain = fused_best - base;
    effect.fusion_largest_weight_change = largest_weight_map - base;
    record_value(output, published, column, "late_fusion",
                 {{"base", base}, {"best", fused_best}, {"best_weight", best_weight}, {"gain", effect.fusion_gain},
                  {"largest_weight_change", effect.fusion_largest_weight_change}, {"map_by_weight", per_weight}});
    effects.push_back(effect);
  }

  // Interpretations: the paper's reading where the computed effects support it, the contrary one
  // where they do not; every number quoted is a recorded difference.
  const auto quote = [&](double Effects::*field) {
    std::string s;
    for (std::size_t i = 0; i < effects.size(); ++i)
      s += (i ? ", " : "") + format_number(effects[i].*field, 3, true) + " on " + effects[i].display;
    return s;
  };
  const auto all_of = [&](const std::function<bool(const Effects&)>& test) {
    return !effects.empty() && std::all_of(effects.begin(), effects.end(), test);
  };
  if (effects.empty()) {
    for (auto& row : rows) row.cells.push_back(Cell::text("no dataset available"));
  } else {
    const std::string noise_effect = "best-$\\sigma$ change " + quote(&Effects::noise_gain);
    rows[0].cells.push_back(Cell::text(
        all_of([&](const Effects& e) { return e.noise_gain < small_gain; })
            ? "Small gains only (" + noise_effect + "); random noise is not the main source of useful roughness."
            : "Noise helps noticeably here (" + noise_effect + "); random roughness carries part of the useful signal."));
    const std::string concat_effect = "change " + quote(&Effects::concat_change);
    rows[1].cells.push_back(Cell::text(
        all_of([](const Effects& e) { return e.concat_change < 0; })
            ? "Naive local concatenation lets weaker high-dimensional channels dilute the shared codebook (" + concat_effect + ")."
            : "Concatenation does not uniformly hurt the shared codebook here (" + concat_effect + ")."));
    const std::string fusion_effect = "best-weight gain " + quote(&Effects::fusion_gain) + "; largest weight " +
                                      quote(&Effects::fusion_largest_weight_change);
    rows[2].cells.push_back(Cell::text(
        all_of([](const Effects& e) { return e.fusion_gain > 0; })
            ? auxiliary.front().name + " is more useful as weak auxiliary evidence than as an equal local codebook input (" + fusion_effect + ")."
            : "Fusion with " + auxiliary.front().name + " does not improve the base ensemble here (" + fusion_effect + ")."));
  }
  table.rows = std::move(rows);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
