// tab:robustness-full-grid: frozen-codebook mAP drop per (dataset, perturbation, severity) and method.
// run_robustness_table also serves tab:robustness-fixed (one severity per perturbation).
#include <fmt/format.h>

#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_robustness_table(ExperimentContext& context, bool severity_column) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  const auto seed = static_cast<std::uint64_t>(config.get_int("seed", 13));
  auto perturbations = read_perturbations(config["perturbations"], seed);
  const RobustnessRetrieval retrieval = robustness_retrieval_from_config(config);
  // Open conventions of the perturbation path (common.h PerturbedNormalization; defaults = as stated).
  const bool rescale =
      config.get_choice("perturbed_scale", {"unit_area", "none"}, "unit_area") == "unit_area";
  for (Perturbation& p : perturbations) p.rescale_to_unit_area = rescale;
  const PerturbedNormalization perturbed_normalization = perturbed_normalization_from_config(config);
  const bool mark_best = config.get_bool("mark_best", true);
  config.allow({"caption", "published", "tolerance", "severity_meanings"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  context.record.set("aggregation", to_json(protocol));
  context.record.set("retrieval", retrieval == RobustnessRetrieval::perturbed_set
                                      ? "perturbed_set"
                                      : "perturbed_queries_clean_gallery");
  context.record.set("severity_meanings", [&] {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& p : perturbations) j[to_string(p.kind)] = severity_meaning(p.kind);
    return j;
  }());
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.rank_across_rows = true;  // the paper marks the most robust method of each row
  table.columns = {Column{"dataset", {}, "l", false}, Column{"perturb.", {}, "l", false}};
  if (severity_column) table.columns.push_back(Column{"severity", {}, "c", false});
  for (const auto& method : methods)
    table.columns.push_back(Column{"", {{method.name + " drop", Direction::lower}}, "c", mark_best});
  for (const auto& column : columns) {
    for (const auto& perturbation : perturbations) {
      Row row;
      row.cells = {Cell::text(column.name), Cell::text(to_string(perturbation.kind))};
      if (severity_column) row.cells.push_back(Cell::number(perturbation.severity, 3));
      const std::string key =
          severity_column ? fmt::format("{} / {:.3f}", to_string(perturbation.kind), perturbation.severity)
                          : to_string(perturbation.kind);
      nlohmann::json reproduced = nlohmann::json::object();
      for (const auto& method : methods) {
        if (!column.manifest) {
          row.cells.push_back(Cell::text("n/a"));
          continue;
        }
        const RobustnessResult r = frozen_codebook_drop(context, *column.manifest, method.spec, protocol,
                                                        perturbation, retrieval, perturbed_normalization);
        row.cells.push_back(Cell::number(r.drop));
        reproduced[method.name] =
            RobustnessCell{r.drop,           r.clean_map,         r.perturbed_map,
                           r.perturbed_top1, r.mean_vertex_ratio, perturbation.severity};
      }
      if (column.manifest) record_value(output, published, column, key, reproduced);
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

ExperimentOutput run_tab_robustness_full_grid(ExperimentContext& context) {
  return run_robustness_table(context, true);
}

}  // namespace pr::experiments
