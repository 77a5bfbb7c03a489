// tab:heat-response-diagnostics: sign statistics of the raw Eq. 1 responses for both signs of L.
#include <algorithm>
#include <limits>

#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_heat_response_diagnostics(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto systems = read_methods(context, config["systems"]);
  for (const auto& system : systems)
    if (system.spec.family() != DescriptorFamily::dgm)
      config["systems"].fail("every entry must be a DGM descriptor");
  config.allow({"caption", "published"});
  config.reject_unknown();
  open_datasets(context, columns);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false},        Column{"system", {}, "l", false},
                   Column{"steps", {}, "c", false},          Column{"mean neg. frac.", {}, "c", false},
                   Column{"max neg. frac.", {}, "c", false}, Column{"min response", {}, "c", false},
                   Column{"max response", {}, "c", false},   Column{"min $|1/t-\\lambda|$", {}, "c", false}};
  for (const auto& column : columns) {
    for (const auto& system : systems) {
      Row row;
      row.cells.push_back(Cell::text(column.name));
      row.cells.push_back(Cell::text(system.name));
      row.cells.push_back(Cell::number(system.spec.dgm().heat.steps, 0));
      if (!column.manifest) {
        pad_with_not_available(row, table);
        table.rows.push_back(row);
        continue;
      }
      const Manifest& dataset = *column.manifest;
      double sum_fraction = 0, max_fraction = 0;
      double min_response = std::numeric_limits<double>::infinity();
      double max_response = -std::numeric_limits<double>::infinity();
      for (const DgmDetails& details : context.workspace.all_dgm_details(dataset, system.spec)) {
        for (const RawResponseStats& s : details.raw_stats) {
          min_response = std::min(min_response, s.min);
          max_response = std::max(max_response, s.max);
        }
        const double fraction = mean_negative_fraction(details);
        sum_fraction += fraction;
        max_fraction = std::max(max_fraction, fraction);
      }
      const double mean_fraction = sum_fraction / static_cast<double>(dataset.shapes.size());
      const nlohmann::json resonance = heat_resonance_report(context.workspace, dataset, system.spec);
      double min_distance = std::numeric_limits<double>::infinity();
      for (const auto& scale : resonance.at("scales"))
        min_distance = std::min(min_distance, scale.at("min_distance").get<double>());
      row.cells.push_back(Cell::number(mean_fraction));
      row.cells.push_back(Cell::number(max_fraction));
      CellValue lo, hi;
      lo.value = min_response;
      lo.scientific = true;
      hi.value = max_response;
      hi.scientific = true;
      row.cells.push_back(Cell{{lo}});
      row.cells.push_back(Cell{{hi}});
      row.cells.push_back(Cell::number(min_distance, 3));
      record_value(output, published, column, system.name,
                   {{"mean_negative_fraction", mean_fraction},
                    {"max_negative_fraction", max_fraction},
                    {"min_response", min_response},
                    {"max_response", max_response},
                    {"min_inverse_t_eigenvalue_distance", min_distance},
                    {"resonance", resonance}});
      table.rows.push_back(row);
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
