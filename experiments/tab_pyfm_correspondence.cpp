// tab:pyfm-correspondence: descriptor nearest-neighbour maps vs pyFM fit + ZoomOut on same-subject
// pairs, for WKS, HKS and DGM (paper "Descriptor–Solver Compatibility"; docs/methods.md#functional-maps).
#include <fmt/format.h>

#include "common.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "correspondence_common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_pyfm_correspondence(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const std::vector<NamedMethod> methods = read_methods(context, config["methods"]);
  const int pair_count = static_cast<int>(config["pairs"].as_int());
  const FmapProtocol protocol = read_fmap_protocol(config["matching"], config["evaluation"]);
  ExperimentOutput output = open_table_run(context, columns);
  output.header_lines.push_back("matching protocol: " + to_json(protocol).dump());
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column::label("method"), Column::metric("NN geo. err.", Direction::lower),
                   Column::metric("NN hit@10%", Direction::higher),
                   Column::metric("pyFM geo. err.", Direction::lower),
                   Column::metric("pyFM hit@10%", Direction::higher)};
  for (const DatasetColumn& column : columns) {
    const std::string prefix = columns.size() > 1 ? column.display + " " : "";
    if (!column.manifest) {
      for (const NamedMethod& method : methods) {
        Row row;
        row.rank_group = column.role;
        row.cells = {Cell::text(prefix + method.name)};
        pad_with_not_available(row, table);
        table.rows.push_back(std::move(row));
      }
      continue;
    }
    const Manifest& dataset = *column.manifest;
    const std::vector<ShapePair> pairs = orient_pairs(ground_truth_pairs(dataset, pair_count), protocol);
    const std::vector<PairData> data = load_pairs(context.workspace, dataset, pairs, protocol);
    std::vector<double> evaluated;  // target vertices with a ground-truth image, per pair
    for (const PairData& pair : data) evaluated.push_back(mapped_fraction(pair.truth.target_to_source));
    report_ground_truth(context, table, dataset, evaluated);
    for (const NamedMethod& method : methods) {
      std::vector<double> nn_error(pairs.size()), nn_hit(pairs.size()), fm_error(pairs.size()),
          fm_hit(pairs.size()), seconds(pairs.size()), iterations(pairs.size());
      PyfmProgress progress("functional maps " + method.name + " " + dataset.name, pairs.size(), protocol);
      parallel_for(pairs.size(), [&](std::size_t i) {
        const Mat source = matching_descriptor(context.workspace, dataset, pairs[i].source, method.spec);
        const Mat target = matching_descriptor(context.workspace, dataset, pairs[i].target, method.spec);
        const MapQuality nn = evaluate_nn_map(data[i], source, target);
        const PyfmResult fm = run_pyfm(data[i], source, target, protocol, protocol.fit.k_source,
                                       progress.on_zoomout_iteration());
        const MapQuality refined = evaluate_map(data[i], fm.point_map);
        nn_error[i] = nn.error;
        nn_hit[i] = nn.hit;
        fm_error[i] = refined.error;
        fm_hit[i] = refined.hit;
        seconds[i] = fm.seconds;
        iterations[i] = fm.fit.iterations;
        progress.fit_done();
      });
      const MeanSpread a = mean_spread(nn_error), b = mean_spread(nn_hit), c = mean_spread(fm_error),
                       d = mean_spread(fm_hit);
      Row row;
      row.rank_group = column.role;
      row.cells = {Cell::text(prefix + method.name), Cell::number(a.mean), Cell::number(b.mean),
                   Cell::number(c.mean), Cell::number(d.mean)};
      table.rows.push_back(std::move(row));
      record_value(
          output, published, column, method.name,
          {{"nn_error", a.mean},
           {"nn_hit", b.mean},
           {"pyfm_error", c.mean},
           {"pyfm_hit", d.mean},
           {"spread", {{"nn_error", a.std}, {"nn_hit", b.std}, {"pyfm_error", c.std}, {"pyfm_hit", d.std}}},
           {"pairs", pairs.size()},
           {"fit_iterations_mean", mean_spread(iterations).mean},
           {"fit_zoomout_seconds_mean", mean_spread(seconds).mean}});
    }
    table.notes.push_back(fmt::format("{}: {} same-subject pairs; pyFM = fit at k = {} + ZoomOut {} -> {}",
                                      column.name, pairs.size(), protocol.fit.k_source, protocol.fit.k_source,
                                      required_eigenpairs(protocol, protocol.fit.k_source)));
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
