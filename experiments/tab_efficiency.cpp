// tab:efficiency: measured extraction seconds per shape, rows = datasets, columns = methods.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_efficiency(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const TimingOptions timing = read_timing(config["timing"]);
  config.allow({"caption", "published"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  TimingProvenance provenance;
  const nlohmann::json published = published_values(context);

  Table table;
  table.label = "tab:efficiency";
  table.rank_across_rows = true;  // the paper marks the fastest method of each dataset
  table.caption = config["caption"].as_string();
  table.columns.push_back(Column{"dataset", {}, "l", false});
  for (const auto& method : methods)
    table.columns.push_back(Column{method.name, {{"sec./shape", Direction::lower}}, "c", true});

  for (const auto& column : columns) {
    Row row;
    row.cells.push_back(Cell::text(column.name));
    if (!column.manifest) {
      pad_with_not_available(row, table);
      table.rows.push_back(row);
      continue;
    }
    const int count = static_cast<int>(spread_indices(column.manifest->shapes.size(), timing.shapes).size());
    for (const auto& method : methods) {
      const double mean =
          mean_extraction_seconds(context, *column.manifest, method.spec, timing, method.name, &provenance);
      row.cells.push_back(Cell::number(mean, timing.decimals));
      record_value(output, published, column, method.name,
                   {{"seconds_per_shape", mean}, {"shapes_timed", count}});
    }
    table.rows.push_back(row);
  }
  add_timing_provenance(context, output, provenance);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
