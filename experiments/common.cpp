#include "common.h"

namespace pr::experiments {

std::vector<NamedMethod> read_methods(ExperimentContext& context, const ConfigNode& list,
                                     const std::vector<std::string>& extra_keys) {
  std::vector<NamedMethod> methods;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    NamedMethod method{item["name"].as_string(), descriptor_from_method(context, item)};
    item.allow(extra_keys);
    item.reject_unknown();
    methods.push_back(std::move(method));
  }
  return methods;
}

ScoreGrid retrieval_grid(ExperimentContext& context, const std::vector<DatasetColumn>& columns,
                         const std::vector<NamedMethod>& methods,
                         const std::function<const AggregationProtocol&(std::size_t method)>& protocol_of,
                         ExperimentOutput& output) {
  const nlohmann::json published = published_values(context);
  ScoreGrid grid(columns.size(), std::vector<std::optional<RetrievalScores>>(methods.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const DatasetColumn& column = columns[c];
    if (!column.manifest) continue;
    record_heat_resonance(context, column, methods);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const RetrievalRun run = run_retrieval(context.workspace, *column.manifest, methods[m].spec, protocol_of(m));
      grid[c][m] = run.scores;
      record_value(output, published, column, methods[m].name, {{"map", run.scores.map}, {"top1", run.scores.top1}});
    }
  }
  return grid;
}

Cell map_top1_cell(const RetrievalScores* scores) {
  Cell cell;
  if (!scores) {
    CellValue na;
    na.text = "n/a";
    cell.parts = {na, na};
    return cell;
  }
  CellValue map, top1;
  map.value = scores->map;
  top1.value = scores->top1;
  cell.parts = {map, top1};
  return cell;
}

Column dataset_metric_column(const DatasetColumn& column, std::vector<std::pair<std::string, Direction>> metrics) {
  Column c;
  c.prefix = column.display;
  c.metrics = std::move(metrics);
  return c;
}

void record_heat_resonance(ExperimentContext& context, const DatasetColumn& column,
                           const std::vector<NamedMethod>& methods) {
  for (const auto& method : methods) {
    if (method.spec.family != DescriptorFamily::dgm) continue;
    context.record.at("heat_resonance")[column.name][method.name] =
        heat_resonance_report(context.workspace, *column.manifest, method.spec);
  }
}

void record_value(ExperimentOutput& output, const nlohmann::json& published, const DatasetColumn& column,
                  const std::string& row, const nlohmann::json& reproduced) {
  nlohmann::json entry = {{"dataset", column.name}, {"reproduced", reproduced}};
  if (column.synthetic()) {
    entry["published"] = "synthetic: no published value";
  } else if (published.contains(column.role) && published[column.role].contains(row)) {
    entry["published"] = published[column.role][row];
  }
  output.values[column.role][row] = entry;
}

}  // namespace pr::experiments
