// tab:ph-diagnostic: mean total 0-D persistence of the DGM mean and variance channels used as
// vertex filtrations on the edge graph, at two scales, over a few shapes per dataset.
#include <fmt/format.h>
#include <algorithm>

#include "common.h"
#include "core/errors.h"
#include "diagnostics/persistence.h"
#include "experiments.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr::experiments {

ExperimentOutput run_tab_ph_diagnostic(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const DescriptorSpec spec = descriptor_from_method(context, config["descriptor"]);
  config["descriptor"].reject_unknown();
  if (spec.family() != DescriptorFamily::dgm || spec.dgm().scales_from_spectrum ||
      spec.dgm().moments != kAllMoments)
    config["descriptor"].fail("needs a DGM descriptor with fixed scales and all six moments");
  const std::vector<double> scales = config["scales"].as_doubles();
  std::vector<Eigen::Index> scale_index;
  for (double t : scales) {
    const auto at = std::find(spec.dgm().heat.scales.begin(), spec.dgm().heat.scales.end(), t);
    if (at == spec.dgm().heat.scales.end())
      config["scales"].fail(fmt::format("{:g} is not a scale of the descriptor", t));
    scale_index.push_back(at - spec.dgm().heat.scales.begin());
  }
  const int shapes = static_cast<int>(config.get_int("shapes", 8));
  std::map<std::string, std::vector<std::string>> class_filter;
  if (config.has("class_filter"))
    for (const std::string& role : config["class_filter"].keys())
      class_filter[role] = config["class_filter"][role].as_strings();
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  const auto all = static_cast<Eigen::Index>(kAllMoments.size());
  const std::vector<std::pair<std::string, Moment>> channels = {{"mean", Moment::mean},
                                                                {"var", Moment::variance}};

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}};
  for (const auto& [name, moment] : channels)
    for (double t : scales)
      table.columns.push_back(
          Column{fmt::format("{} $t={}$", name, fmt::format("{:g}", t).substr(1)), {}, "c", false});
  for (const auto& column : columns) {
    Row row;
    row.cells.push_back(
        Cell::text(column.role == column.name ? column.name : column.role + " (" + column.name + ")"));
    if (!column.manifest) {
      pad_with_not_available(row, table);
      table.rows.push_back(std::move(row));
      continue;
    }
    const Manifest& dataset = *column.manifest;
    // The shapes of the role's classes (all if unfiltered), then `shapes` of them spread evenly.
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < dataset.shapes.size(); ++i) {
      const auto filter = class_filter.find(column.role);
      if (filter == class_filter.end() || std::find(filter->second.begin(), filter->second.end(),
                                                    dataset.shapes[i].label) != filter->second.end())
        members.push_back(i);
    }
    if (members.empty())
      throw ConfigError(context.config_path.string(),
                        "class_filter for " + column.role + " selects no shape of " + dataset.name);
    std::vector<std::size_t> chosen;
    for (std::size_t k : spread_indices(members.size(), shapes)) chosen.push_back(members[k]);
    nlohmann::json reproduced = {{"shapes", chosen.size()}};
    for (const auto& [name, moment] : channels) {
      const auto position = std::find(kAllMoments.begin(), kAllMoments.end(), moment) - kAllMoments.begin();
      for (std::size_t s = 0; s < scales.size(); ++s) {
        double total = 0;
        for (const std::size_t index : chosen) {
          // Cached per shape and channel, keyed by the descriptor it filters by.
          const Eigen::Index column_index = scale_index[s] * all + position;
          const std::string key = cache_key(stages::kTotalPersistence, 1, {{"column", column_index}},
                                            {context.workspace.descriptor_key(dataset, index, spec)});
          total += context.workspace.cache().matrix(stages::kTotalPersistence, key, [&] {
            const Mat raw = context.workspace.raw_local_descriptor(dataset, index, spec);
            const Vec channel = raw.col(column_index);
            return Mat::Constant(1, 1,
                                 total_persistence(zero_dimensional_persistence(
                                     context.workspace.geometry(dataset, index).graph, channel)));
          })(0, 0);
        }
        const double mean = total / static_cast<double>(chosen.size());
        row.cells.push_back(Cell::number(mean));
        reproduced[fmt::format("{}_t{:g}", name, scales[s])] = mean;
      }
    }
    record_value(output, published, column, "total_persistence", reproduced);
    table.rows.push_back(std::move(row));
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
