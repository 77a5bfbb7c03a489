// tab:field-time: the seed field (implicit heat, graph geodesic, heat-method geodesic) and the time
// scales (fixed, adaptive from the spectrum) of DGM under one aggregation; rows = dataset × variant.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_field_time(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto variants = read_variants(context, config["variants"], {"field", "time_scales"});
  for (const auto& variant : variants)
    if (variant.spec.family() != DescriptorFamily::dgm)
      config["variants"].fail("every variant must be a DGM descriptor");
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregation", to_json(protocol));
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"field", {}, "l", false},
                   Column{"time scales", {}, "l", false},
                   Column{"", {{"mAP", Direction::higher}}, "c", true}};
  for (const auto& column : columns) {
    for (const auto& variant : variants) {
      Row row;
      row.rank_group = column.name;  // the best field is dataset-dependent: rank within each dataset
      row.cells = {Cell::text(column.name), Cell::text(variant.labels[0]), Cell::text(variant.labels[1])};
      if (!column.manifest) {
        row.cells.push_back(Cell::text("n/a"));
      } else {
        const RetrievalRun run = run_retrieval(context.workspace, *column.manifest, variant.spec, protocol);
        row.cells.push_back(Cell::number(run.scores.map));
        nlohmann::json reproduced = {{"map", run.scores.map}, {"top1", run.scores.top1}};
        // The scales actually used (adaptive ones differ per shape): those of the first shape.
        reproduced["scales_first_shape"] =
            context.workspace.dgm_details(*column.manifest, 0, variant.spec).scales;
        record_value(output, published, column, variant.key, reproduced);
      }
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
