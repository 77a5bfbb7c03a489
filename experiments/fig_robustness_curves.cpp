// fig:robustness-curves: frozen-codebook mAP drop against severity, one panel per dataset and
// perturbation, one line per method; the numbers are tab:robustness-full-grid's (run first if needed),
// plus the identity severity at drop 0.
#include <algorithm>
#include <map>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"
#include "figures/figure.h"

namespace pr::experiments {

ExperimentOutput run_fig_robustness_curves(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  std::vector<PerturbationKind> kinds;
  for (const std::string& name : config["perturbations"].as_strings()) {
    try {
      kinds.push_back(perturbation_kind_from_string(name));
    } catch (const InvalidInputError& error) {
      config["perturbations"].fail(error.what());
    }
  }
  const std::vector<std::string> methods = config["methods"].as_strings();
  const int panel_columns = static_cast<int>(config.get_int("columns", 2));
  const int width = static_cast<int>(config.get_int("width", 1000)),
            height = static_cast<int>(config.get_int("height", 760));
  config.allow({"caption"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  const RecordView grid(context.dependency_values("tab:robustness-full-grid"));

  std::vector<PlotSpec> panels;
  for (const auto& column : columns) {
    if (!grid.has(column.role)) continue;
    for (const PerturbationKind kind : kinds) {
      PlotSpec panel;
      panel.title = column.display + ": " + to_string(kind);
      panel.x_label = severity_meaning(kind).substr(0, severity_meaning(kind).find(';'));
      panel.y_label = "mAP drop (clean - perturbed)";
      for (const auto& method : methods) {
        std::vector<std::pair<double, double>> points = {{identity_severity(kind), 0.0}};
        for (const std::string& row : grid.rows(column.role)) {
          if (row.rfind(to_string(kind) + " / ", 0) != 0) continue;
          if (const auto cell = grid.robustness(column.role, row, method))
            points.emplace_back(cell->severity, cell->drop);
        }
        std::sort(points.begin(), points.end());
        PlotSeries series{method, {}, {}};
        for (const auto& [x, y] : points) {
          series.x.push_back(x);
          series.y.push_back(y);
        }
        if (series.x.size() > 1) panel.series.push_back(std::move(series));
      }
      if (!panel.series.empty()) panels.push_back(std::move(panel));
    }
  }
  if (panels.empty()) throw DatasetError(context.label + ": no dataset of the robustness grid is available");
  const std::filesystem::path base = context.output_dir / "fig_robustness_curves";
  write_line_plot_grid(base, panels, panel_columns, width, height);
  output.files = {base.string() + ".pdf", base.string() + ".png", base.string() + ".csv"};
  for (const auto& panel : panels)
    for (const auto& series : panel.series)
      output.values[panel.title][series.name] = {{"severity", series.x}, {"drop", series.y}};
  return output;
}

}  // namespace pr::experiments
