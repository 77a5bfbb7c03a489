// tab:efficiency: measured extraction seconds per shape, rows = datasets, columns = methods.
#include "common.h"
#include "core/progress.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_efficiency(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const ConfigNode timing = config["timing"];
  const int max_shapes = static_cast<int>(timing.get_int("shapes", 20));
  const int decimals = static_cast<int>(timing.get_int("decimals", 3));
  timing.reject_unknown();
  config.allow({"caption", "published"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  output.header_lines.push_back("runtimes measured on this machine; they vary between runs and machines");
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
      for (std::size_t m = 0; m < methods.size(); ++m) row.cells.push_back(Cell::text("n/a"));
      table.rows.push_back(row);
      continue;
    }
    const int n = static_cast<int>(column.manifest->shapes.size());
    const int count = max_shapes <= 0 ? n : std::min(n, max_shapes);
    std::vector<std::size_t> indices;
    for (int i = 0; i < count; ++i) indices.push_back(static_cast<std::size_t>(static_cast<long>(i) * n / count));
    Progress progress("timing " + column.name, indices.size() * methods.size(), "extractions");
    for (const auto& method : methods) {
      double total = 0;
      for (std::size_t index : indices) {
        total += context.workspace.time_extraction(*column.manifest, index, method.spec);
        progress.tick();
      }
      const double mean = total / static_cast<double>(indices.size());
      Cell cell = Cell::number(mean, decimals);
      row.cells.push_back(cell);
      record_value(output, published, column, method.name, {{"seconds_per_shape", mean}, {"shapes_timed", count}});
    }
    table.rows.push_back(row);
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
