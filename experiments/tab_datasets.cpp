// tab:datasets: counts from the manifests, roles from the config.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_datasets(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const ConfigNode roles = config["roles"];
  config.allow({"caption", "published"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  const nlohmann::json published = published_values(context);

  Table table;
  table.label = "tab:datasets";
  table.caption = config["caption"].as_string();
  table.columns = {Column::paragraph("dataset", 0.12), Column::paragraph("task", 0.30),
                   Column::centered("shapes"), Column::paragraph("ids/classes", 0.12),
                   Column::paragraph("protocol", 0.26)};
  table.flush_sides = true;
  for (const auto& column : columns) {
    const ConfigNode role = roles[column.role];
    const std::string task = role["task"].as_string();
    const std::string protocol = role["protocol"].as_string();
    role.reject_unknown();
    Row row;
    row.cells.push_back(Cell::text(column.name));
    row.cells.push_back(Cell::text(task));
    if (column.manifest) {
      const int shapes = static_cast<int>(column.manifest->shapes.size());
      const int classes = column.manifest->num_classes();
      row.cells.push_back(Cell::number(shapes, 0));
      row.cells.push_back(Cell::number(classes, 0));
      record_value(output, published, column, "counts", {{"shapes", shapes}, {"classes", classes}});
    } else {
      row.cells.push_back(Cell::text("n/a"));
      row.cells.push_back(Cell::text("n/a"));
    }
    row.cells.push_back(Cell::text(protocol));
    table.rows.push_back(row);
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
