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
  for (const std::string& key : aggregation_node.keys()) aggregations[key] = parse_aggregation(aggregation_node[key]);
  std::vector<std::string> method_aggregation;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const ConfigNode item = config["methods"].at(i);
    const std::string name = item["aggregation"].as_string();
    if (!aggregations.count(name)) item.fail("aggregation '" + name + "' is not defined under 'aggregations'");
    method_aggregation.push_back(name);
  }
  config.allow({"caption", "published", "tolerance"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  nlohmann::json aggregation_json;
  for (const auto& [name, protocol] : aggregations) aggregation_json[name] = to_json(protocol);
  context.record.set("aggregations", aggregation_json);
  const nlohmann::json published = published_values(context);

  Table table;
  table.label = "tab:native";
  table.caption = config["caption"].as_string();
  table.columns.push_back(Column{"method", {}, "l", false});
  for (const auto& column : columns) table.columns.push_back(dataset_metric_column(column, {{"mAP", Direction::higher}}));
  std::vector<Row> rows(methods.size());
  for (std::size_t m = 0; m < methods.size(); ++m) rows[m].cells.push_back(Cell::text(methods[m].name));
  for (const auto& column : columns) {
    if (column.manifest) record_heat_resonance(context, column, methods);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (!column.manifest) {
        rows[m].cells.push_back(Cell::text("n/a"));
        continue;
      }
      const RetrievalRun run = run_retrieval(context.workspace, *column.manifest, methods[m].spec,
                                             aggregations.at(method_aggregation[m]));
      rows[m].cells.push_back(Cell::number(run.scores.map));
      record_value(output, published, column, methods[m].name, {{"map", run.scores.map}, {"top1", run.scores.top1}});
    }
  }
  table.rows = std::move(rows);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
