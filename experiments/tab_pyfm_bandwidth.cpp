// tab:pyfm-bandwidth: DGM restricted to the first k Laplacian modes (spectral NN, spectral CSAS)
// and pyFM fit + ZoomOut at basis size k, on same-subject pairs (paper "Descriptor–Solver
// Compatibility"; docs/methods.md#functional-maps).
#include <algorithm>

#include <fmt/format.h>

#include "common.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "correspondence_common.h"
#include "diagnostics/csas.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_pyfm_bandwidth(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const DescriptorSpec spec = descriptor_from_method(context, config["descriptor"]);
  config["descriptor"].reject_unknown();
  std::vector<int> bases;
  for (double k : config["bases"].as_doubles()) bases.push_back(static_cast<int>(k));
  const int pair_count = static_cast<int>(config["pairs"].as_int());
  const FmapProtocol protocol = read_fmap_protocol(config["matching"], config["evaluation"]);
  const CsasOptions csas_options = read_csas_options(config["csas"]);
  for (int k : bases)
    if (k < 2 || required_eigenpairs(protocol, k) > protocol.spectrum.count)
      config["bases"].fail(
          fmt::format("k = {} needs 2 ≤ k and k + zoomout growth ≤ matching.spectrum.count = {}", k,
                      protocol.spectrum.count));
  ExperimentOutput output = open_table_run(context, columns);
  output.header_lines.push_back("matching protocol (fit.k replaced by each row's k): " +
                                to_json(protocol).dump());
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column::math_label("k"),
                   Column::metric("spec. NN err.", Direction::lower),
                   Column::metric("spec. NN hit@10%", Direction::higher),
                   Column::metric("spec. CSAS", Direction::higher),
                   Column::metric("pyFM err.", Direction::lower),
                   Column::metric("pyFM hit@10%", Direction::higher)};
  for (const DatasetColumn& column : columns) {
    const std::string prefix = columns.size() > 1 ? column.display + " " : "";
    if (!column.manifest) {
      for (int k : bases) {
        Row row;
        row.rank_group = column.role;
        row.cells = {Cell::text(prefix + std::to_string(k))};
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
    std::vector<Mat> source_desc(pairs.size()), target_desc(pairs.size());
    std::vector<double> nn_error(pairs.size()), nn_hit(pairs.size());
    Progress descriptors("descriptors + NN maps " + spec.family_name() + " " + dataset.name, pairs.size(),
                         "pairs");
    parallel_for(pairs.size(), [&](std::size_t i) {
      source_desc[i] = matching_descriptor(context.workspace, dataset, pairs[i].source, spec);
      target_desc[i] = matching_descriptor(context.workspace, dataset, pairs[i].target, spec);
      const MapQuality nn = evaluate_nn_map(data[i], source_desc[i], target_desc[i]);
      nn_error[i] = nn.error;
      nn_hit[i] = nn.hit;
      descriptors.tick();
    });
    // The unprojected baseline the caption quotes (0.782 / 0.450 on FAUST-Reg).
    record_value(output, published, column, "unprojected",
                 {{"nn_error", mean_spread(nn_error).mean}, {"nn_hit", mean_spread(nn_hit).mean}});
    table.notes.push_back(fmt::format("{}: unprojected DGM NN {:.3f} err / {:.3f} hit@10% over {} pairs",
                                      column.name, mean_spread(nn_error).mean, mean_spread(nn_hit).mean,
                                      pairs.size()));
    for (int k : bases) {
      std::vector<double> spec_error(pairs.size()), spec_hit(pairs.size()), spec_csas(pairs.size()),
          fm_error(pairs.size()), fm_hit(pairs.size()), seconds(pairs.size());
      PyfmProgress progress(fmt::format("spectral NN, CSAS, functional maps k={} {}", k, dataset.name),
                            pairs.size(), protocol);
      parallel_for(pairs.size(), [&](std::size_t i) {
        const PairData& pair = data[i];
        const Mat low_s =
            spectral_lowpass(*pair.source_spectrum, pair.source->mass(protocol.mass), source_desc[i], k);
        const Mat low_t =
            spectral_lowpass(*pair.target_spectrum, pair.target->mass(protocol.mass), target_desc[i], k);
        const MapQuality spectral = evaluate_nn_map(pair, low_s, low_t);
        spec_error[i] = spectral.error;
        spec_hit[i] = spectral.hit;
        spec_csas[i] =
            cached_csas(context.workspace, low_s, low_t, pair.truth.source_to_target, csas_options).csas_r2;
        // pyFM receives the descriptors as they are: its descriptor term projects them onto the k
        // modes anyway (A = Φᵀ M D); the commutativity operators use the full functions.
        const PyfmResult fm =
            run_pyfm(pair, source_desc[i], target_desc[i], protocol, k, progress.on_zoomout_iteration());
        const MapQuality refined = evaluate_map(pair, fm.point_map);
        fm_error[i] = refined.error;
        fm_hit[i] = refined.hit;
        seconds[i] = fm.seconds;
        progress.fit_done();
      });
      const MeanSpread a = mean_spread(spec_error), b = mean_spread(spec_hit), c = mean_spread(spec_csas),
                       d = mean_spread(fm_error), e = mean_spread(fm_hit);
      Row row;
      row.rank_group = column.role;
      row.cells = {Cell::text(prefix + std::to_string(k)),
                   Cell::number(a.mean),
                   Cell::number(b.mean),
                   Cell::number(c.mean),
                   Cell::number(d.mean),
                   Cell::number(e.mean)};
      table.rows.push_back(std::move(row));
      record_value(output, published, column, fmt::format("k{}", k),
                   {{"spec_nn_error", a.mean},
                    {"spec_nn_hit", b.mean},
                    {"spec_csas", c.mean},
                    {"pyfm_error", d.mean},
                    {"pyfm_hit", e.mean},
                    {"spread",
                     {{"spec_nn_error", a.std},
                      {"spec_nn_hit", b.std},
                      {"spec_csas", c.std},
                      {"pyfm_error", d.std},
                      {"pyfm_hit", e.std}}},
                    {"pairs", pairs.size()},
                    {"zoomout_final_k", required_eigenpairs(protocol, k)},
                    {"fit_zoomout_seconds_mean", mean_spread(seconds).mean}});
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
