// tab:followup-design-probes: three follow-up probes on DGM's retrieval shortfall under the fair
// VLAD + PCA-96 protocol: (a) Gaussian noise on the raw implicit response before clipping / Eq. 2,
// (b) one shared VLAD codebook over concatenated local descriptors (spectral pair with and without
// DGM), (c) late fusion of per-method cosine distances with a DGM weight grid.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"
#include "retrieval/metrics.h"

namespace pr::experiments {

namespace {

// "0.361 clean; 0.377 best" with the larger displayed value marked best (both on a tie), as in the paper.
Cell pair_cell(double first, const std::string& first_label, double second, const std::string& second_label) {
  Cell cell = Cell::labelled({{first, first_label}, {second, second_label}}, "; ");
  const double shown_first = std::stod(format_number(first)), shown_second = std::stod(format_number(second));
  if (shown_first >= shown_second) cell.parts[0].mark = Mark::best;
  if (shown_second >= shown_first) cell.parts[1].mark = Mark::best;
  return cell;
}

enum class BlockScaling { none, unit_rms };

struct FollowupSetup {
  AggregationProtocol protocol;
  DescriptorSpec noisy_base;  // implicit-heat DGM whose raw response gets noise
  std::vector<double> sigmas;
  std::uint64_t noise_seed = 13;
  std::vector<NamedMethod> spectral, added;  // concatenation: the spectral stack, the methods put in front
  BlockScaling scaling = BlockScaling::unit_rms;
  std::vector<NamedMethod> fusion_base, auxiliary;  // late fusion: weight-1 methods, the weighted one
  std::vector<double> weights;
  double small_gain = 0.03;
  Interpretation noise_reading, concat_reading, fusion_reading;
};

FollowupSetup read_setup(ExperimentContext& context, const ConfigNode& config) {
  FollowupSetup setup;
  setup.protocol = parse_aggregation(config["aggregation"]);

  const ConfigNode noise = config["noise"];
  setup.noisy_base = descriptor_from_method(context, noise["method"]);
  noise["method"].reject_unknown();
  if (setup.noisy_base.family() != DescriptorFamily::dgm ||
      setup.noisy_base.dgm().field != DgmField::implicit_heat)
    noise["method"].fail(
        "needs a DGM descriptor with the implicit heat field (the raw response is perturbed)");
  setup.sigmas = noise["sigmas"].as_doubles();
  setup.noise_seed = static_cast<std::uint64_t>(noise.get_int("seed", 13));
  if (setup.sigmas.empty()) noise["sigmas"].fail("needs at least one sigma");
  for (double s : setup.sigmas)
    if (!(s >= 0)) noise["sigmas"].fail("every sigma must be >= 0");
  noise.reject_unknown();

  const ConfigNode concat = config["concatenation"];
  setup.spectral = read_methods(context, concat["spectral"]);
  setup.added = read_methods(context, concat["added"]);
  setup.scaling = concat.get_choice("block_scaling", {"none", "unit_rms"}, "unit_rms") == "none"
                      ? BlockScaling::none
                      : BlockScaling::unit_rms;
  if (setup.spectral.empty()) concat["spectral"].fail("needs at least one method");
  if (setup.added.empty()) concat["added"].fail("needs at least one method");
  concat.reject_unknown();

  const ConfigNode fusion = config["fusion"];
  setup.fusion_base = read_methods(context, fusion["base"]);
  setup.auxiliary = read_methods(context, fusion["auxiliary"]);
  setup.weights = fusion["weights"].as_doubles();
  if (setup.fusion_base.empty()) fusion["base"].fail("needs at least one method");
  if (setup.auxiliary.size() != 1) fusion["auxiliary"].fail("needs exactly one method (the DGM distance)");
  if (setup.weights.empty()) fusion["weights"].fail("needs at least one weight");
  for (double w : setup.weights)
    if (!(w >= 0)) fusion["weights"].fail("every weight must be >= 0");
  fusion.reject_unknown();

  setup.small_gain = config.get_double("small_gain", 0.03);
  const ConfigNode readings = config["interpretations"];
  setup.noise_reading = read_interpretation(readings["raw_response_noise"], {"effect"});
  setup.concat_reading = read_interpretation(readings["local_concatenation"], {"effect"});
  setup.fusion_reading = read_interpretation(readings["late_fusion"], {"effect", "auxiliary"});
  readings.reject_unknown();
  return setup;
}

// (a) Noise on the raw implicit response (DgmOptions::noise_sigma), one full DGM pass per sigma.
struct NoiseProbe {
  double clean = 0, best = -1, best_sigma = 0;
  nlohmann::json map_by_sigma = nlohmann::json::object();
};
NoiseProbe noise_probe(Workspace& workspace, const Manifest& dataset, const FollowupSetup& setup) {
  NoiseProbe probe;
  probe.clean = run_retrieval(workspace, dataset, setup.noisy_base, setup.protocol).scores.map;
  for (double sigma : setup.sigmas) {
    DescriptorSpec spec = setup.noisy_base;
    spec.dgm().noise_sigma = sigma;
    spec.dgm().noise_seed = setup.noise_seed;
    const double map = run_retrieval(workspace, dataset, spec, setup.protocol).scores.map;
    probe.map_by_sigma[fmt::format("{:g}", sigma)] = map;
    if (map > probe.best) probe.best = map, probe.best_sigma = sigma;
  }
  return probe;
}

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
      if (!(sum > 0))
        throw NumericalError("local concatenation: block " + std::to_string(b) + " is all zero");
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
      if (local.rows() != out[s].rows())
        throw InvalidInputError("local concatenation: row counts differ on shape " + std::to_string(s));
      out[s].middleCols(at, local.cols()) = scaling == BlockScaling::none ? local : Mat(factor[b] * local);
      at += local.cols();
    }
  }
  return out;
}

// mAP of one shared codebook over the concatenated local descriptors of `methods` (cached by their
// content hashes).
double shared_codebook_map(Workspace& workspace, const Manifest& dataset,
                           const std::vector<NamedMethod>& methods, const FollowupSetup& setup) {
  std::vector<std::vector<Mat>> blocks;
  for (const auto& m : methods) blocks.push_back(workspace.local_descriptors(dataset, m.spec));
  return run_retrieval(workspace, dataset, local_set_of(concatenate_locals(blocks, setup.scaling)),
                       setup.protocol)
      .scores.map;
}

// (b) The spectral stack alone and with the added methods in front.
struct ConcatenationProbe {
  double spectral = 0, with_added = 0;
};
ConcatenationProbe concatenation_probe(Workspace& workspace, const Manifest& dataset,
                                       const FollowupSetup& setup) {
  std::vector<NamedMethod> stacked = setup.added;
  stacked.insert(stacked.end(), setup.spectral.begin(), setup.spectral.end());
  return {shared_codebook_map(workspace, dataset, setup.spectral, setup),
          shared_codebook_map(workspace, dataset, stacked, setup)};
}

// (c) Late fusion: Σ D_m / median(D_m) over the base methods + w · D_aux / median(D_aux).
struct FusionProbe {
  double base = 0, best = -1, best_weight = 0, largest_weight_map = 0;
  nlohmann::json map_by_weight = nlohmann::json::object();
};
FusionProbe fusion_probe(Workspace& workspace, const Manifest& dataset, const FollowupSetup& setup) {
  std::vector<Mat> distances;
  for (const auto& m : setup.fusion_base)
    distances.push_back(
        cosine_distance_matrix(run_retrieval(workspace, dataset, m.spec, setup.protocol).codes));
  distances.push_back(cosine_distance_matrix(
      run_retrieval(workspace, dataset, setup.auxiliary.front().spec, setup.protocol).codes));
  const auto labels = dataset.label_indices();
  std::vector<double> weights(distances.size(), 1.0);
  weights.back() = 0.0;
  FusionProbe probe;
  probe.base = evaluate_retrieval(fuse_distances(distances, weights), labels).map;
  probe.largest_weight_map = probe.base;
  const double largest = *std::max_element(setup.weights.begin(), setup.weights.end());
  for (double w : setup.weights) {
    weights.back() = w;
    const double map = evaluate_retrieval(fuse_distances(distances, weights), labels).map;
    probe.map_by_weight[fmt::format("{:g}", w)] = map;
    if (map > probe.best) probe.best = map, probe.best_weight = w;
    if (w == largest) probe.largest_weight_map = map;
  }
  return probe;
}

// Per available dataset: the differences the interpretation column quotes.
struct Effects {
  std::string display;
  double noise_gain = 0, concat_change = 0, fusion_gain = 0, fusion_largest_weight_change = 0;
};

// The interpretation cells: the paper's reading where the computed effects support it on every
// dataset, the contrary one where they do not; every number quoted is a recorded difference.
std::vector<std::string> interpretations(const std::vector<Effects>& effects, const FollowupSetup& setup) {
  if (effects.empty()) return std::vector<std::string>(3, "no dataset available");
  const auto quote = [&](double Effects::*field) {
    std::string s;
    for (std::size_t i = 0; i < effects.size(); ++i)
      s += (i ? ", " : "") + format_number(effects[i].*field, 3, true) + " on " + effects[i].display;
    return s;
  };
  const auto all_of = [&](const std::function<bool(const Effects&)>& test) {
    return std::all_of(effects.begin(), effects.end(), test);
  };
  return {setup.noise_reading.say(
              all_of([&](const Effects& e) { return e.noise_gain < setup.small_gain; }),
              {{"effect", "best-" + inline_math("\\sigma") + " change " + quote(&Effects::noise_gain)}}),
          setup.concat_reading.say(all_of([](const Effects& e) { return e.concat_change < 0; }),
                                   {{"effect", "change " + quote(&Effects::concat_change)}}),
          setup.fusion_reading.say(
              all_of([](const Effects& e) { return e.fusion_gain > 0; }),
              {{"effect", "best-weight gain " + quote(&Effects::fusion_gain) + "; largest weight " +
                              quote(&Effects::fusion_largest_weight_change)},
               {"auxiliary", setup.auxiliary.front().name}})};
}

nlohmann::json methods_json(const std::vector<NamedMethod>& methods) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& m : methods) j.push_back({{"name", m.name}, {"descriptor", m.spec.to_json()}});
  return j;
}

}  // namespace

ExperimentOutput run_tab_followup_design_probes(ExperimentContext& context) {
  auto columns = read_dataset_columns(context, context.config["datasets"]);
  const FollowupSetup setup = read_setup(context, context.config);
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set("aggregation", to_json(setup.protocol));
  context.record.set("methods", {{"noise", setup.noisy_base.to_json()},
                                 {"spectral", methods_json(setup.spectral)},
                                 {"added", methods_json(setup.added)},
                                 {"fusion_base", methods_json(setup.fusion_base)},
                                 {"fusion_auxiliary", methods_json(setup.auxiliary)}});

  Table table = paper_table(context);
  table.columns.push_back(Column::paragraph("probe", 0.24));
  for (const auto& column : columns) {
    Column values = Column::paragraph(column.display, 0.20);  // two labelled values each, marked by hand
    values.metrics = {{"mAP", Direction::higher}};
    table.columns.push_back(std::move(values));
  }
  table.columns.push_back(Column::paragraph("interpretation", 0.25));

  std::vector<Row> rows(3);
  rows[0].cells.push_back(Cell::text("Raw-response DGM noise, VLAD"));
  std::string concat_name = "Local ";
  for (const auto& m : setup.added) concat_name += m.name + "+";
  for (std::size_t i = 0; i < setup.spectral.size(); ++i)
    concat_name += (i ? "+" : "") + setup.spectral[i].name;
  rows[1].cells.push_back(Cell::text(concat_name + ", VLAD"));
  rows[2].cells.push_back(Cell::text("Late distance fusion with " + setup.auxiliary.front().name));

  std::vector<Effects> effects;
  for (const auto& column : columns) {
    if (!column.manifest) {
      for (auto& row : rows) row.cells.push_back(Cell::text("n/a"));
      continue;
    }
    const Manifest& dataset = *column.manifest;
    Effects effect;
    effect.display = column.display;

    const NoiseProbe noise = noise_probe(context.workspace, dataset, setup);
    rows[0].cells.push_back(pair_cell(noise.clean, "clean", noise.best, "best"));
    effect.noise_gain = noise.best - noise.clean;
    record_value(output, published, column, "raw_response_noise",
                 {{"clean", noise.clean},
                  {"best", noise.best},
                  {"best_sigma", noise.best_sigma},
                  {"gain", effect.noise_gain},
                  {"map_by_sigma", noise.map_by_sigma}});

    const ConcatenationProbe concat = concatenation_probe(context.workspace, dataset, setup);
    rows[1].cells.push_back(
        pair_cell(concat.spectral, "spectral", concat.with_added, "with " + setup.added.front().name));
    effect.concat_change = concat.with_added - concat.spectral;
    record_value(
        output, published, column, "local_concatenation",
        {{"spectral", concat.spectral}, {"with_dgm", concat.with_added}, {"change", effect.concat_change}});

    const FusionProbe fusion = fusion_probe(context.workspace, dataset, setup);
    rows[2].cells.push_back(pair_cell(fusion.base, "base", fusion.best, "best"));
    effect.fusion_gain = fusion.best - fusion.base;
    effect.fusion_largest_weight_change = fusion.largest_weight_map - fusion.base;
    record_value(output, published, column, "late_fusion",
                 {{"base", fusion.base},
                  {"best", fusion.best},
                  {"best_weight", fusion.best_weight},
                  {"gain", effect.fusion_gain},
                  {"largest_weight_change", effect.fusion_largest_weight_change},
                  {"map_by_weight", fusion.map_by_weight}});
    effects.push_back(effect);
  }
  const std::vector<std::string> readings = interpretations(effects, setup);
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r].cells.push_back(Cell::text(readings[r]));
  table.rows = std::move(rows);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
