// fig:native-fair: native versus aggregation-matched retrieval mAP as grouped bars, one panel per
// dataset, one group per method (paper, "Retrieval": "Figure fig:native-fair visualizes this gap
// between native and fair protocol readings"). The bars are the run-record values of the tables
// themselves (tab:native, tab:fair-vlad), so the figure cannot disagree with them.
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.h"
#include "core/errors.h"
#include "core/log.h"
#include "experiments.h"
#include "figures/figure.h"

namespace pr::experiments {

namespace {

struct Series {
  std::string key;         // how categories refer to it
  std::string legend;      // the bar legend
  std::string experiment;  // the table whose values it shows
};

struct Category {
  std::string name;                         // x tick, e.g. DGM
  std::map<std::string, std::string> rows;  // series key → row name in that table
};

}  // namespace

ExperimentOutput run_fig_native_fair(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  const std::vector<std::string> roles = config["panels"].as_strings();
  if (roles.empty()) config["panels"].fail("needs at least one dataset role");
  std::vector<Series> series;
  const ConfigNode series_node = config["series"];
  for (std::size_t i = 0; i < series_node.size(); ++i) {
    const ConfigNode item = series_node.at(i);
    series.push_back({item["key"].as_string(), item["legend"].as_string(), item["experiment"].as_string()});
    item.reject_unknown();
    catalogue_entry(series.back().experiment, "table");  // unknown labels fail before any work
  }
  if (series.empty()) series_node.fail("needs at least one series");
  std::vector<Category> categories;
  const ConfigNode category_node = config["categories"];
  for (std::size_t i = 0; i < category_node.size(); ++i) {
    const ConfigNode item = category_node.at(i);
    Category category{item["name"].as_string(), {}};
    for (const auto& s : series) category.rows[s.key] = item[s.key].as_string();
    item.reject_unknown();
    categories.push_back(std::move(category));
  }
  if (categories.empty()) category_node.fail("needs at least one category");
  const std::string metric = config.get_choice("metric", {"map", "top1"}, "map");
  const std::string y_label = config["y_label"].as_string();
  config.allow({"caption", "published", "tolerance"});
  config.reject_unknown();
  if (!context.dependency_values)
    throw std::logic_error(context.label + ": run through run_experiment (needs dependency values)");

  // Each table runs with its own YAML, the same --datasets and output folder (or is reused if it
  // already ran in this process), and writes its own .tex/.json as if run by hand.
  std::vector<RecordView> tables;
  for (const auto& s : series) tables.emplace_back(context.dependency_values(s.experiment));

  ExperimentOutput output;
  const nlohmann::json published = published_values(context);
  BarPlotSpec plot;
  plot.title = "native vs aggregation-matched retrieval";
  plot.y_label = y_label;
  plot.y_min = 0.0;
  std::vector<DatasetColumn> drawn;
  for (const std::string& role : roles) {
    // The dataset behind a role is whatever the tables used for it (their config, or --datasets).
    std::string dataset_name;
    for (const RecordView& values : tables)
      for (const std::string& row : values.rows(role))
        if (dataset_name.empty()) dataset_name = values.dataset(role, row);
    if (dataset_name.empty()) {
      log_warning(context.label + ": no table has values for dataset role '" + role + "'; panel left out");
      continue;
    }
    std::vector<DatasetColumn> column(1);
    column[0].name = dataset_name;
    column[0].role = role;
    column[0].display = display_name(dataset_name);
    open_datasets(context, column);
    drawn.push_back(column[0]);
    BarPanel panel;
    panel.title = column[0].display;
    for (const auto& c : categories) panel.categories.push_back(c.name);
    for (std::size_t s = 0; s < series.size(); ++s) {
      panel.series.push_back(series[s].legend);
      std::vector<double> bars;
      for (const auto& category : categories) {
        const std::string& row = category.rows.at(series[s].key);
        const RecordView& values = tables[s];
        double value = NAN;
        if (values.has(role, row)) {
          if (values.dataset(role, row) != dataset_name)
            throw std::logic_error(context.label + ": " + series[s].experiment + " used " +
                                   values.dataset(role, row) + " for role " + role + ", another table used " +
                                   dataset_name);
          const std::optional<RetrievalCell> cell = values.retrieval(role, row);
          if (!cell)
            throw DatasetError(context.label + ": " + series[s].experiment + " row '" + row + "' for " +
                               role + " holds no mAP/top-1 cell");
          value = metric == "top1" ? cell->top1 : cell->map;
        } else {
          log_warning(context.label + ": " + series[s].experiment + " has no row '" + row + "' for " + role);
        }
        bars.push_back(value);
      }
      panel.values.push_back(std::move(bars));
    }
    for (std::size_t c = 0; c < categories.size(); ++c) {
      nlohmann::json reproduced = nlohmann::json::object();
      for (std::size_t s = 0; s < series.size(); ++s) {
        const double v = panel.values[s][c];
        reproduced[series[s].key] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
        reproduced[series[s].key + "_source"] =
            series[s].experiment + " / " + categories[c].rows.at(series[s].key);
      }
      record_value(output, published, column[0], categories[c].name, reproduced);
    }
    plot.panels.push_back(std::move(panel));
  }
  if (plot.panels.empty()) throw DatasetError(context.label + ": none of the panels' datasets has values");

  std::filesystem::create_directories(context.output_dir);  // gnuplot's script is written there first
  const std::filesystem::path base = context.output_dir / "fig_native_fair";
  write_bar_plot(base, plot);
  output.files = {base.string() + ".pdf", base.string() + ".png", base.string() + ".csv"};
  describe_datasets(context, drawn, output);
  context.record.set("metric", metric);
  context.record.set("caption", config["caption"].as_string());
  return output;
}

}  // namespace pr::experiments
