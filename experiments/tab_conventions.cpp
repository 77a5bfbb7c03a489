// tab:conventions (not in the paper): each open convention of docs/conventions.md swapped one at a time
// under the fair VLAD protocol; rows = conventions, cells = mAP used / alternative / Δ per dataset.
#include <fmt/format.h>

#include "common.h"
#include "core/log.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_conventions(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const AggregationProtocol fair = parse_aggregation(config["aggregation"]);
  struct Convention {
    std::string key, convention, method, used_text, alternative_text;
    DescriptorSpec used, alternative;
    AggregationProtocol alternative_protocol;
  };
  std::vector<Convention> conventions;
  const ConfigNode list = config["conventions"];
  if (!list.is_sequence() || list.size() == 0) list.fail("needs a list of conventions");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode node = list.at(i);
    Convention c;
    c.key = node["key"].as_string();
    c.convention = node["convention"].as_string();
    c.method = node["method"].as_string();
    c.used_text = node["used_text"].as_string();
    c.alternative_text = node["alternative_text"].as_string();
    c.used = descriptor_from_method(context, node["used"]);
    c.alternative = descriptor_from_method(context, node["alternative"]);
    c.alternative_protocol =
        node.has("alternative_aggregation") ? parse_aggregation(node["alternative_aggregation"]) : fair;
    const bool same_protocol = to_json(c.alternative_protocol) == to_json(fair);
    if (c.used.to_json() == c.alternative.to_json() && same_protocol)
      node.fail("the alternative is identical to the used configuration");
    node.reject_unknown();
    conventions.push_back(std::move(c));
  }
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregation", to_json(fair));

  Table table = paper_table(context);
  table.columns = {Column{"convention", {}, "l", false}, Column{"method", {}, "l", false},
                   Column{"paper configs", {}, "l", false}, Column{"alternative", {}, "l", false}};
  for (const auto& column : columns) {
    Column c = dataset_metric_column(
        column, {{"used", Direction::none}, {"alt.", Direction::none}, {"$\\Delta$", Direction::none}});
    c.ranked = false;
    table.columns.push_back(c);
  }
  const nlohmann::json published = published_values(context);
  std::vector<Row> rows(conventions.size());
  for (std::size_t i = 0; i < conventions.size(); ++i)
    for (const std::string& text : {conventions[i].convention, conventions[i].method,
                                    conventions[i].used_text, conventions[i].alternative_text})
      rows[i].cells.push_back(Cell::text(text));
  for (const auto& column : columns) {
    for (std::size_t i = 0; i < conventions.size(); ++i) {
      const Convention& c = conventions[i];
      if (!column.manifest) {
        rows[i].cells.push_back(Cell::text("n/a: " + column.unavailable));
        continue;
      }
      log_info(fmt::format("[tab:conventions] {} on {}: {} ({} of {})", c.key, column.name, c.method, i + 1,
                           conventions.size()));
      const RetrievalScores used = run_retrieval(context.workspace, *column.manifest, c.used, fair).scores;
      const RetrievalScores alternative =
          run_retrieval(context.workspace, *column.manifest, c.alternative, c.alternative_protocol).scores;
      Cell cell;
      CellValue u, a, d;
      u.value = used.map;
      a.value = alternative.map;
      d.value = alternative.map - used.map;
      d.show_sign = true;
      cell.parts = {u, a, d};
      rows[i].cells.push_back(cell);
      record_value(output, published, column, c.key,
                   {{"method", c.method},
                    {"used", {{"map", used.map}, {"top1", used.top1}, {"setting", c.used_text}}},
                    {"alternative",
                     {{"map", alternative.map}, {"top1", alternative.top1}, {"setting", c.alternative_text}}},
                    {"delta_map", alternative.map - used.map}});
    }
  }
  table.rows = std::move(rows);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
