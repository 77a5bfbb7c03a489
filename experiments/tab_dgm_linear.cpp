// tab:dgm-linear: DGM's hand-designed nonlinear local normalisation (z-score + signed log) versus a
// learned linear substitute (PCA whitening of the raw moment channels), pooled and VLAD.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_dgm_linear(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto variants = read_variants(context, config["variants"], {"variant"});
  for (std::size_t i = 0; i < variants.size(); ++i)
    if (variants[i].spec.family() != DescriptorFamily::dgm)
      config["variants"].at(i).fail("every variant must be a DGM descriptor");
  const auto aggregations = read_aggregations(config["aggregations"]);
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregations", to_json(aggregations));
  context.record.set("variants", [&] {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& v : variants) j[v.key] = v.spec.to_json();
    return j;
  }());
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"variant", {}, "l", false}};
  for (const auto& aggregation : aggregations) {
    table.columns.push_back(Column{"", {{aggregation.name + " mAP", Direction::higher}}, "c", true});
    table.columns.push_back(Column{"", {{aggregation.name + " top-1", Direction::higher}}, "c", true});
  }
  for (const auto& column : columns) {
    for (const auto& variant : variants) {
      Row row;
      row.rank_group = column.name;
      row.cells = {Cell::text(column.name), Cell::text(variant.labels[0])};
      nlohmann::json reproduced = nlohmann::json::object();
      for (const auto& aggregation : aggregations) {
        if (!column.manifest) {
          row.cells.push_back(Cell::text("n/a"));
          row.cells.push_back(Cell::text("n/a"));
          continue;
        }
        const RetrievalRun run =
            run_retrieval(context.workspace, *column.manifest, variant.spec, aggregation.protocol);
        row.cells.push_back(Cell::number(run.scores.map));
        row.cells.push_back(Cell::number(run.scores.top1));
        reproduced[aggregation.name] = {{"map", run.scores.map}, {"top1", run.scores.top1}};
      }
      if (column.manifest) record_value(output, published, column, variant.key, reproduced);
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
