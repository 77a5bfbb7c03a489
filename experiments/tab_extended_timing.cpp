// tab:extended-timing: local descriptor dimension and measured extraction seconds per shape of the
// extended baselines; rows = methods, columns = local dim + one runtime column per dataset.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_extended_timing(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const TimingOptions timing = read_timing(config["timing"]);
  ExperimentOutput output = open_table_run(context, columns);
  TimingProvenance provenance;
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns.push_back(Column{"method", {}, "l", false});
  table.columns.push_back(Column{"local dim", {}, "c", false});
  for (const auto& column : columns)
    table.columns.push_back(Column{column.display, {{"sec./shape", Direction::lower}}, "c", true});

  for (const auto& method : methods) {
    Row row;
    row.cells.push_back(Cell::text(method.name));
    // The dimension is read off a computed descriptor, so it cannot drift from the implementation.
    std::optional<double> dimension;
    for (const auto& column : columns)
      if (column.manifest && !dimension)
        dimension = static_cast<double>(
            context.workspace.raw_local_descriptor(*column.manifest, 0, method.spec).cols());
    row.cells.push_back(number_or_na(dimension, 0));
    for (const auto& column : columns) {
      if (!column.manifest) {
        row.cells.push_back(Cell::text("n/a"));
        continue;
      }
      const double seconds =
          mean_extraction_seconds(context, *column.manifest, method.spec, timing, method.name, &provenance);
      row.cells.push_back(Cell::number(seconds, timing.decimals));
      record_value(output, published, column, method.name,
                   {{"seconds_per_shape", seconds},
                    {"local_dim", dimension ? *dimension : 0.0},
                    {"shapes_timed", spread_indices(column.manifest->shapes.size(), timing.shapes).size()}});
    }
    table.rows.push_back(std::move(row));
  }
  add_timing_provenance(context, output, provenance);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
