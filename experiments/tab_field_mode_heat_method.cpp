// tab:field-mode-heat-method: DGM with the heat-method geodesic field under pooling and VLAD, with
// the extraction time; rows = dataset × field mode × aggregation.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_field_mode_heat_method(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto variants = read_variants(context, config["variants"], {"field_mode"});
  for (const auto& variant : variants)
    if (variant.spec.family() != DescriptorFamily::dgm)
      config["variants"].fail("every variant must be a DGM descriptor");
  const auto aggregations = read_aggregations(config["aggregations"]);
  const TimingOptions timing = read_timing(config["timing"]);
  ExperimentOutput output = open_table_run(context, columns);
  TimingProvenance provenance;
  context.record.set("aggregations", to_json(aggregations));
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false},
                   Column{"field mode", {}, "l", false},
                   Column{"aggregation", {}, "l", false},
                   Column{"", {{"mAP", Direction::higher}}, "c", true},
                   Column{"", {{"top-1", Direction::higher}}, "c", true},
                   Column{"", {{"sec./shape", Direction::lower}}, "c", false}};
  for (const auto& column : columns) {
    for (const auto& variant : variants) {
      // One extraction serves every aggregation, so the runtime is measured once per variant.
      std::optional<double> seconds;
      if (column.manifest)
        seconds = mean_extraction_seconds(context, *column.manifest, variant.spec, timing, variant.key,
                                          &provenance);
      for (const auto& aggregation : aggregations) {
        Row row;
        row.rank_group = column.name + "/" + variant.key;
        row.cells = {Cell::text(column.name), Cell::text(variant.labels[0]), Cell::text(aggregation.name)};
        if (!column.manifest) {
          pad_with_not_available(row, table);
        } else {
          const RetrievalRun run =
              run_retrieval(context.workspace, *column.manifest, variant.spec, aggregation.protocol);
          row.cells.push_back(Cell::number(run.scores.map));
          row.cells.push_back(Cell::number(run.scores.top1));
          row.cells.push_back(Cell::number(*seconds, timing.decimals));
          record_value(output, published, column, variant.key + " / " + aggregation.name,
                       {{"map", run.scores.map}, {"top1", run.scores.top1}, {"seconds_per_shape", *seconds}});
        }
        table.rows.push_back(std::move(row));
      }
    }
  }
  add_timing_provenance(context, output, provenance);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
