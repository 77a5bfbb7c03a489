// fig:dimensionality: retrieval mAP versus the PCA target dimension of the fair VLAD protocol, one
// line per method and dataset (paper, "Field and Moment Ablations": "absolute retrieval scores can
// move with the dimensionality cap even when descriptor families and metrics are fixed").
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"
#include "figures/figure.h"

namespace pr::experiments {

ExperimentOutput run_fig_dimensionality(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  // Methods and aggregation come from the fair table's own YAML, so the figure's protocol is that
  // table's protocol with only pca_dimensions varied.
  const std::string protocol_file = config["protocol_from"].as_string();
  const ConfigNode source = ConfigNode::load_file(context.experiments_dir / protocol_file);
  const auto methods = read_methods(context, source["methods"]);
  const AggregationProtocol fair = parse_aggregation(source["aggregation"]);
  std::vector<int> dimensions;
  for (const double d : config["dimensions"].as_doubles()) {
    if (d < 1 || d != std::floor(d)) config["dimensions"].fail("PCA dimensions must be positive integers");
    dimensions.push_back(static_cast<int>(d));
  }
  if (dimensions.empty()) config["dimensions"].fail("needs at least one dimension");
  const bool log_x = config.get_bool("log_x", true);
  config.allow({"caption"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  context.record.set("protocol_from", (context.experiments_dir / protocol_file).string());
  context.record.set("aggregation", to_json(fair));
  context.record.set("methods", [&] {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& m : methods) j.push_back({{"name", m.name}, {"descriptor", m.spec.to_json()}});
    return j;
  }());

  PlotSpec plot;
  plot.title = "fair VLAD retrieval vs PCA target dimension";
  plot.x_label = "PCA target dimension (capped at #shapes - 1)";
  plot.y_label = "mAP";
  plot.log_x = log_x;
  plot.width = 720;
  for (const auto& column : columns) {
    if (!column.manifest) continue;  // a figure has no "n/a" cell: the dataset's lines are left out
    for (const auto& method : methods) {
      PlotSeries line{column.display + " " + method.name, {}, {}};
      nlohmann::json points = nlohmann::json::array();
      for (const int d : dimensions) {
        AggregationProtocol protocol = fair;
        protocol.pca_dimensions = d;
        const RetrievalRun run = run_retrieval(context.workspace, *column.manifest, method.spec, protocol);
        // PCA keeps min(d, n-1, code dimension, rank) components: record what was actually used.
        const long effective = run.encoder.pca ? static_cast<long>(run.encoder.pca->components.cols()) : 0;
        line.x.push_back(d);
        line.y.push_back(run.scores.map);
        points.push_back({{"pca_dimensions", d},
                          {"effective_dimension", effective},
                          {"map", run.scores.map},
                          {"top1", run.scores.top1}});
      }
      output.values[column.role][method.name] = {{"dataset", column.name}, {"reproduced", points}};
      plot.series.push_back(std::move(line));
    }
  }
  if (plot.series.empty()) throw DatasetError(context.label + ": none of the datasets is available");

  std::filesystem::create_directories(context.output_dir);  // gnuplot's script is written there first
  const std::filesystem::path base = context.output_dir / "fig_dimensionality";
  write_line_plot(base, plot);
  output.files = {base.string() + ".pdf", base.string() + ".png", base.string() + ".csv"};
  context.record.set("caption", config["caption"].as_string());
  return output;
}

}  // namespace pr::experiments
