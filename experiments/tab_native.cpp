// tab:native: each descriptor in its native aggregation path (pooling, or VLAD for DGM-VLAD).
#include <map>

#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_native(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"], {"aggregation"});
  std::map<std::string, AggregationProtocol> aggregations;
  const ConfigNode aggregation_node = config["aggregations"];
  for (const std::string& key : aggregation_node.keys())
    aggregations[key] = parse_aggregation(aggregation_node[key]);
  std::vector<std::string> method_aggregation;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const ConfigNode item = config["methods"].at(i);
    const std::string name = item["aggregation"].as_string();
    if (!aggregations.count(name))
      item.fail("aggregation '" + name + "' is not defined under 'aggregations'");
    method_aggregation.push_back(name);
  }
  ExperimentOutput output = open_table_run(context, columns);
  nlohmann::json aggregation_json;
  for (const auto& [name, protocol] : aggregations) aggregation_json[name] = to_json(protocol);
  context.record.set("aggregations", aggregation_json);

  Table table;
  table.label = "tab:native";
  table.caption = config["caption"].as_string();
  table.columns.push_back(Column{"method", {}, "l", false});
  for (const auto& column : columns)
    table.columns.push_back(dataset_metric_column(column, {{"mAP", Direction::higher}}));
  const ScoreGrid scores = retrieval_grid(
      context, columns, methods,
      [&](std::size_t m) -> const AggregationProtocol& { return aggregations.at(method_aggregation[m]); },
      output);
  std::vector<Row> rows(methods.size());
  for (std::size_t m = 0; m < methods.size(); ++m) {
    rows[m].cells.push_back(Cell::text(methods[m].name));
    for (std::size_t c = 0; c < columns.size(); ++c)
      rows[m].cells.push_back(scores[c][m] ? Cell::number(scores[c][m]->map) : Cell::text("n/a"));
  }
  table.rows = std::move(rows);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
