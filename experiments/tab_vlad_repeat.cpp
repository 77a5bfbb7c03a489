// tab:vlad-repeat: the VLAD codebook refitted with several k-means initialisation seeds, all else
// fixed; rows = dataset × method, cells = mean ± std of mAP and top-1 over the seeds.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "common.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

struct MeanStd {
  double mean = 0, std = 0;
};
// Population standard deviation (ddof 0, numpy's default).
MeanStd mean_std(const std::vector<double>& values) {
  MeanStd m;
  for (double v : values) m.mean += v;
  m.mean /= static_cast<double>(values.size());
  for (double v : values) m.std += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(m.std / static_cast<double>(values.size()));
  return m;
}

CellValue mean_std_value(const MeanStd& m) {
  CellValue value;
  value.value = m.mean;
  value.spread = m.std;
  return value;
}

}  // namespace

ExperimentOutput run_tab_vlad_repeat(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const AggregationProtocol base = parse_aggregation(config["aggregation"]);
  if (base.kind != AggregationKind::vlad)
    config["aggregation"].fail("kind must be vlad (this table refits the codebook)");
  std::vector<std::int64_t> seeds;
  for (double s : config["codebook_seeds"].as_doubles()) seeds.push_back(static_cast<std::int64_t>(s));
  if (seeds.size() < 2) config["codebook_seeds"].fail("needs at least two seeds");
  const std::string order = config.get_choice("row_order", {"config", "map_descending"}, "config");
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregation", to_json(base));
  context.record.set("codebook_seeds", seeds);
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"method", {}, "l", false},
                   Column{"repeats", {}, "c", false}, Column{"", {{"mAP", Direction::higher}}, "c", true},
                   Column{"", {{"top-1", Direction::higher}}, "c", true}};
  for (const auto& column : columns) {
    struct Result {
      std::size_t method;
      MeanStd map, top1;
    };
    std::vector<Result> results;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (!column.manifest) {
        results.push_back({m, {NAN, NAN}, {NAN, NAN}});
        continue;
      }
      std::vector<double> maps, top1s;
      for (const std::int64_t seed : seeds) {
        AggregationProtocol protocol = base;
        protocol.kmeans.seed = static_cast<std::uint64_t>(seed);  // only the initialisation changes
        const RetrievalRun run =
            run_retrieval(context.workspace, *column.manifest, methods[m].spec, protocol);
        maps.push_back(run.scores.map);
        top1s.push_back(run.scores.top1);
      }
      Result result{m, mean_std(maps), mean_std(top1s)};
      results.push_back(result);
      record_value(output, published, column, methods[m].name,
                   {{"map", result.map.mean},
                    {"map_std", result.map.std},
                    {"top1", result.top1.mean},
                    {"top1_std", result.top1.std},
                    {"map_per_seed", maps},
                    {"top1_per_seed", top1s}});
    }
    if (order == "map_descending" && column.manifest)
      std::stable_sort(results.begin(), results.end(),
                       [](const Result& a, const Result& b) { return a.map.mean > b.map.mean; });
    for (const Result& result : results) {
      Row row;
      row.rank_group = column.name;
      row.cells = {Cell::text(column.name), Cell::text(methods[result.method].name),
                   Cell::number(static_cast<double>(seeds.size()), 0)};
      if (!column.manifest) {
        row.cells.push_back(Cell::text("n/a"));
        row.cells.push_back(Cell::text("n/a"));
      } else {
        row.cells.push_back(Cell{{mean_std_value(result.map)}});
        row.cells.push_back(Cell{{mean_std_value(result.top1)}});
      }
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
