// tab:fair-vlad and tab:extended-baselines: every descriptor through the same VLAD (16 clusters)
// + PCA-96 + cosine protocol; rows = methods, columns = datasets, cells = mAP / top-1.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_method_grid(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  config.get_choice("fit", {"all"}, "all");
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("methods", [&] {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& m : methods) j.push_back({{"name", m.name}, {"descriptor", m.spec.to_json()}});
    return j;
  }());
  context.record.set("aggregation", to_json(protocol));

  Table table = paper_table(context);
  table.columns.push_back(Column{"method", {}, "l", false});
  for (const auto& column : columns)
    table.columns.push_back(
        dataset_metric_column(column, {{"mAP", Direction::higher}, {"top-1", Direction::higher}}));

  const ScoreGrid scores = retrieval_grid(
      context, columns, methods, [&](std::size_t) -> const AggregationProtocol& { return protocol; }, output);
  std::vector<Row> rows(methods.size());
  for (std::size_t m = 0; m < methods.size(); ++m) {
    rows[m].cells.push_back(Cell::text(methods[m].name));
    for (std::size_t c = 0; c < columns.size(); ++c)
      rows[m].cells.push_back(map_top1_cell(scores[c][m] ? &*scores[c][m] : nullptr));
  }
  table.rows = std::move(rows);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments

namespace pr::experiments {
ExperimentOutput run_tab_fair_vlad(ExperimentContext& context) { return run_method_grid(context); }
ExperimentOutput run_tab_extended_baselines(ExperimentContext& context) { return run_method_grid(context); }
}  // namespace pr::experiments
