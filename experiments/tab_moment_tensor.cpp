// tab:moment-tensor: moment-set ablation (VLAD and pooled mAP per subset of the six moments) and the
// tensor-branch delta (pooled mAP with the extrinsic tensor invariants minus without).
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_moment_tensor(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto variants = read_variants(context, config["variants"], {"moments"});
  for (std::size_t i = 0; i < variants.size(); ++i)
    if (variants[i].spec.family() != DescriptorFamily::dgm || variants[i].spec.dgm().tensor_branch)
      config["variants"].at(i).fail("every variant must be a DGM descriptor without the tensor branch");
  const AggregationProtocol vlad = parse_aggregation(config["vlad"]);
  const AggregationProtocol pooled = parse_aggregation(config["pooled"]);
  const ConfigNode tensor = config["tensor_branch"];
  const double temperature = tensor.get_double("temperature", kDefaultTensorTemperature);
  if (!(temperature > 0)) tensor.fail("temperature must be positive");
  tensor.reject_unknown();
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregations", {{"vlad", to_json(vlad)}, {"pooled", to_json(pooled)}});
  context.record.set("tensor_temperature", temperature);
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"moments", {}, "l", false},
                   Column{"", {{"VLAD mAP", Direction::higher}}, "c", true},
                   Column{"", {{"pooled mAP", Direction::higher}}, "c", true},
                   Column{"", {{"tensor delta", Direction::higher}}, "c", true}};
  for (const auto& column : columns) {
    for (const auto& variant : variants) {
      Row row;
      row.rank_group = column.name;
      row.cells = {Cell::text(column.name), Cell::text(variant.labels[0])};
      if (!column.manifest) {
        pad_with_not_available(row, table);
        table.rows.push_back(std::move(row));
        continue;
      }
      DescriptorSpec with_tensor = variant.spec;
      with_tensor.dgm().tensor_branch = true;
      with_tensor.dgm().tensor_temperature = temperature;
      const Manifest& dataset = *column.manifest;
      const double vlad_map = run_retrieval(context.workspace, dataset, variant.spec, vlad).scores.map;
      const double pooled_map = run_retrieval(context.workspace, dataset, variant.spec, pooled).scores.map;
      const double tensor_map = run_retrieval(context.workspace, dataset, with_tensor, pooled).scores.map;
      const double delta = tensor_map - pooled_map;
      row.cells.push_back(Cell::number(vlad_map));
      row.cells.push_back(Cell::number(pooled_map));
      Cell delta_cell = Cell::number(delta);
      delta_cell.parts[0].show_sign = true;
      row.cells.push_back(delta_cell);
      record_value(output, published, column, variant.key,
                   {{"vlad_map", vlad_map},
                    {"pooled_map", pooled_map},
                    {"pooled_map_with_tensor", tensor_map},
                    {"tensor_delta", delta}});
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
