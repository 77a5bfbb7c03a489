// tab:csas-extended: Cross-Shape Alignment Score on same-subject pairs with ground-truth
// correspondence — direct cosine, held-out linear (ridge) R², relative residual and exact
// ground-truth nearest-neighbour accuracy of the mapped descriptors, averaged over pairs.
// Rows whose descriptor is optional (lifted image features) print "not available: needs …" when
// this build or machine cannot compute them.
#include <fmt/format.h>
#include <cmath>
#include <string>

#include "common.h"
#include "contract_common.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "diagnostics/csas.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

struct CsasMetric {
  const char* key;
  double CsasResult::*field;
};
constexpr CsasMetric kMetrics[] = {{"direct_cosine", &CsasResult::direct_cosine},
                                   {"csas_r2", &CsasResult::csas_r2},
                                   {"relative_residual", &CsasResult::relative_residual},
                                   {"nn_accuracy", &CsasResult::nn_accuracy},
                                   {"train_r2", &CsasResult::train_r2}};
constexpr std::size_t kPrintedMetrics = 4;  // train_r2 is recorded only (overfitting check)

}  // namespace

ExperimentOutput run_tab_csas_extended(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const std::vector<contract::ContractMethod> methods =
      contract::read_contract_methods(context, config["methods"]);
  const int pair_count = static_cast<int>(config.get_int("pairs", 20));
  const CsasOptions options = read_csas_options(config["csas"]);
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set(
      "csas",
      {{"lambda", options.lambda}, {"train_fraction", options.train_fraction}, {"seed", options.seed}});

  Table table = paper_table(context);
  const bool dataset_column = columns.size() > 1;
  if (dataset_column) table.columns.push_back(Column{"dataset", {}, "l", false});
  table.columns.push_back(Column{"descriptor", {}, "l", false});
  table.columns.push_back(Column{"", {{"direct cosine", Direction::higher}}, "c", true});
  table.columns.push_back(Column{"", {{"linear CSAS $R^2$", Direction::higher}}, "c", true});
  table.columns.push_back(Column{"", {{"rel. residual", Direction::lower}}, "c", true});
  table.columns.push_back(Column{"", {{"GT nearest-neighbor acc.", Direction::higher}}, "c", true});

  for (const auto& column : columns) {
    std::vector<ShapePair> pairs;
    std::vector<std::vector<int>> correspondences;
    std::vector<std::size_t> shapes;
    if (column.manifest) {
      pairs = ground_truth_pairs(*column.manifest, pair_count);
      std::vector<double> evaluated;  // source vertices with a ground-truth image, per pair
      for (const ShapePair& pair : pairs) {
        correspondences.push_back(contract::pair_correspondence(*column.manifest, pair.source, pair.target));
        evaluated.push_back(mapped_fraction(correspondences.back()));
        shapes.push_back(pair.source);
        shapes.push_back(pair.target);
      }
      report_ground_truth(context, table, *column.manifest, evaluated);
      nlohmann::json listed = nlohmann::json::array();
      for (const ShapePair& pair : pairs)
        listed.push_back({column.manifest->shapes[pair.source].id, column.manifest->shapes[pair.target].id});
      context.record.set("pairs_" + column.role, listed);
    }
    for (const auto& method : methods) {
      Row row;
      row.rank_group = column.name;
      if (dataset_column) row.cells.push_back(Cell::text(column.display));
      row.cells.push_back(Cell::text(method.name));
      const auto unavailable_row = [&](const std::string& text, const std::string& reason) {
        for (std::size_t c = 0; c < kPrintedMetrics; ++c) row.cells.push_back(Cell::text(text));
        if (column.manifest)
          record_value(output, published, column, method.name,
                       {{"available", false}, {"text", text}, {"reason", reason}});
        table.rows.push_back(std::move(row));
      };
      const contract::RowDescriptors computed =
          contract::row_descriptors(context.workspace, column, method, shapes);
      if (!computed.available()) {
        unavailable_row(computed.unavailable_text, computed.reason);
        continue;
      }
      const std::map<std::size_t, Mat>& descriptors = computed.by_shape;
      std::vector<CsasResult> results(pairs.size());
      {
        Progress progress("csas " + method.name + " " + column.name, pairs.size(), "pairs");
        parallel_for(pairs.size(), [&](std::size_t p) {
          results[p] = cached_csas(context.workspace, descriptors.at(pairs[p].source),
                                   descriptors.at(pairs[p].target), correspondences[p], options);
          progress.tick();
        });
      }
      nlohmann::json reproduced = {{"available", true}, {"pairs", pairs.size()}};
      for (std::size_t m = 0; m < std::size(kMetrics); ++m) {
        std::vector<double> values;
        for (const CsasResult& r : results) values.push_back(r.*kMetrics[m].field);
        const double mean = mean_spread(values).mean;
        reproduced[kMetrics[m].key] = mean;
        reproduced[std::string(kMetrics[m].key) + "_std"] = mean_spread(values).std;
        if (m < kPrintedMetrics)
          row.cells.push_back(number_or_na(std::isfinite(mean) ? std::optional<double>(mean) : std::nullopt));
      }
      int test_pairs = 0;
      for (const CsasResult& r : results) test_pairs += r.test_pairs;
      reproduced["held_out_vertices_per_pair"] =
          static_cast<double>(test_pairs) / static_cast<double>(results.size());
      record_value(output, published, column, method.name, reproduced);
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
