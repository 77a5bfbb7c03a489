// tab:seed-stability: DGM-VLAD mAP per dataset × seed mode × seed count k (paper, "Seed stability
// protocol"). Deterministic modes run once; euclidean_random runs once per configured random seed
// and is reported as mean ± std over those runs.
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

struct Sweep {
  std::vector<int> counts;                 // seed counts k, in row order
  std::vector<std::int64_t> random_seeds;  // one euclidean_random run per entry
};

const std::vector<std::string> kSeedModes = {"euclidean_deterministic", "euclidean_random",
                                             "geodesic_deterministic"};

std::map<std::string, Sweep> read_sweeps(const ConfigNode& node) {
  std::map<std::string, Sweep> sweeps;
  for (const std::string& role : node.keys()) {
    const ConfigNode item = node[role];
    Sweep sweep;
    for (const double k : item["counts"].as_doubles()) {
      if (k < 1 || k != std::floor(k)) item["counts"].fail("seed counts must be positive integers");
      sweep.counts.push_back(static_cast<int>(k));
    }
    for (const double s : item["random_seeds"].as_doubles()) {
      if (s < 0 || s != std::floor(s))
        item["random_seeds"].fail("random seeds must be non-negative integers");
      sweep.random_seeds.push_back(static_cast<std::int64_t>(s));
    }
    if (sweep.counts.empty()) item["counts"].fail("needs at least one seed count");
    if (sweep.random_seeds.empty()) item["random_seeds"].fail("needs at least one random seed");
    item.reject_unknown();
    sweeps[role] = std::move(sweep);
  }
  return sweeps;
}

// The base method (`descriptor:` + optional `with:`) with seeds.count/mode (and random_seed for the
// random mode) overridden: the same deep merge as any `with:` entry, so a deterministic k=24 row is
// exactly descriptors.yaml's `dgm` (same cache entries, same scores as tab:fair-vlad).
DescriptorSpec seeded_spec(ExperimentContext& context, const ConfigNode& base, int count,
                           const std::string& mode, const std::int64_t* random_seed) {
  nlohmann::json method = base.to_json();
  nlohmann::json& seeds = method["with"]["seeds"];
  seeds["count"] = count;
  seeds["mode"] = mode;
  if (random_seed) seeds["random_seed"] = *random_seed;
  const ConfigNode node = ConfigNode::parse(
      method.dump(), base.source() + ": " + base.path() + " (k=" + std::to_string(count) + ", " + mode + ")");
  return descriptor_from_method(context, node);
}

double mean_of(const std::vector<double>& xs) {
  double sum = 0;
  for (double x : xs) sum += x;
  return sum / static_cast<double>(xs.size());
}

// ddof 0 (population, numpy's np.std default) or 1 (sample); a single run has spread 0.
double std_of(const std::vector<double>& xs, int ddof) {
  if (xs.size() <= static_cast<std::size_t>(ddof)) return 0.0;
  const double mean = mean_of(xs);
  double sum = 0;
  for (double x : xs) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / static_cast<double>(xs.size() - static_cast<std::size_t>(ddof)));
}

}  // namespace

ExperimentOutput run_tab_seed_stability(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const ConfigNode base = config["descriptor"];
  const DescriptorSpec base_spec = descriptor_from_method(context, base);
  base.allow({"with"});
  base.reject_unknown();
  if (base_spec.family() != DescriptorFamily::dgm) base.fail("must be a DGM descriptor");
  const std::map<std::string, Sweep> sweeps = read_sweeps(config["sweeps"]);
  for (const auto& column : columns)
    if (!sweeps.count(column.role))
      config["sweeps"].fail("has no entry for dataset role '" + column.role + "'");
  const std::vector<std::string> modes = config["modes"].as_strings();
  for (const auto& mode : modes) {
    bool known = false;
    for (const auto& m : kSeedModes) known = known || m == mode;
    if (!known)
      config["modes"].fail("unknown seed mode '" + mode +
                           "' (euclidean_deterministic, euclidean_random, geodesic_deterministic)");
  }
  if (modes.empty()) config["modes"].fail("needs at least one seed mode");
  const std::string spread = config.get_choice("spread", {"population", "sample"}, "population");
  const int ddof = spread == "sample" ? 1 : 0;
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregation", to_json(protocol));
  context.record.set("base_descriptor", base_spec.to_json());
  context.record.set("spread", spread + " standard deviation over the euclidean_random runs");
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"seed mode", {}, "l", false},
                   Column{"k", {}, "l", false}, Column{"runs", {}, "c", false},
                   Column{"", {{"mAP", Direction::higher}}, "c", true}};
  for (const auto& column : columns) {
    const Sweep& sweep = sweeps.at(column.role);
    for (const int k : sweep.counts) {
      for (const auto& mode : modes) {
        const bool random = mode == "euclidean_random";
        std::vector<DescriptorSpec> specs;
        if (random)
          for (const std::int64_t& seed : sweep.random_seeds)
            specs.push_back(seeded_spec(context, base, k, mode, &seed));
        else
          specs.push_back(seeded_spec(context, base, k, mode, nullptr));
        Row row;
        row.rank_group = column.name;  // the paper marks best/second per dataset
        row.cells = {Cell::text(column.name), Cell::text(mode), Cell::text(std::to_string(k)),
                     Cell::text(std::to_string(specs.size()))};
        if (!column.manifest) {
          row.cells.push_back(Cell::text("n/a"));
          table.rows.push_back(std::move(row));
          continue;
        }
        std::vector<double> maps, top1s;
        for (const auto& spec : specs) {
          const RetrievalRun run = run_retrieval(context.workspace, *column.manifest, spec, protocol);
          maps.push_back(run.scores.map);
          top1s.push_back(run.scores.top1);
        }
        Cell cell = Cell::number(mean_of(maps));
        nlohmann::json reproduced = {
            {"map", mean_of(maps)}, {"top1", mean_of(top1s)}, {"runs", specs.size()}};
        if (random) {
          cell.parts[0].spread = std_of(maps, ddof);
          reproduced["std"] = std_of(maps, ddof);
          reproduced["std_population"] = std_of(maps, 0);
          reproduced["std_sample"] = std_of(maps, 1);
          reproduced["run_maps"] = maps;
          reproduced["run_top1"] = top1s;
          reproduced["random_seeds"] = sweep.random_seeds;
        }
        row.cells.push_back(cell);
        record_value(output, published, column, mode + " / " + std::to_string(k), reproduced);
        table.rows.push_back(std::move(row));
      }
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
