// tab:spectral-compressibility: mass-weighted energy of each local descriptor channel retained by the
// first k Laplacian eigenfunctions of the same mesh (R²_k), and the channel roughness (Dirichlet
// Rayleigh quotient), averaged over channels and then over a spread of shapes.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <string>

#include "common.h"
#include "contract_common.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "diagnostics/compressibility.h"
#include "experiments.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr::experiments {

namespace {}  // namespace

ExperimentOutput run_tab_spectral_compressibility(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const std::vector<contract::ContractMethod> methods =
      contract::read_contract_methods(context, config["methods"]);
  const int shapes = static_cast<int>(config.get_int("shapes", 20));
  std::vector<int> ks;
  for (const double k : config["ks"].as_doubles()) {
    if (k != std::floor(k) || k < 1) config["ks"].fail(fmt::format("{:g} is not a positive integer", k));
    ks.push_back(static_cast<int>(k));
  }
  if (ks.empty()) config["ks"].fail("needs at least one band size");
  if (!std::is_sorted(ks.begin(), ks.end())) config["ks"].fail("band sizes must be ascending");
  const ConfigNode basis = config["basis"];
  SpectrumOptions spectrum_options;
  spectrum_options.count = static_cast<int>(basis.get_int("count", ks.back()));
  spectrum_options.shift = basis.get_double("shift", spectrum_options.shift);
  const MassType mass_type = basis.get_choice("mass", {"barycentric", "voronoi"}, "barycentric") == "voronoi"
                                 ? MassType::voronoi
                                 : MassType::barycentric;
  basis.reject_unknown();
  if (spectrum_options.count < ks.back())
    basis.fail(fmt::format("count {} is below the largest band size {}", spectrum_options.count, ks.back()));
  const std::string stage = config.get_choice("descriptor_stage", {"normalized", "raw"}, "normalized");
  const int roughness_decimals = static_cast<int>(config.get_int("roughness_decimals", 1));
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set("basis", {{"count", spectrum_options.count},
                               {"shift", spectrum_options.shift},
                               {"mass", mass_type == MassType::voronoi ? "voronoi" : "barycentric"},
                               {"descriptor_stage", stage}});

  Table table = paper_table(context);
  const bool dataset_column = columns.size() > 1;
  if (dataset_column) table.columns.push_back(Column{"dataset", {}, "l", false});
  table.columns.push_back(Column{"method", {}, "l", false});
  table.columns.push_back(Column{"roughness", {}, "r", false});  // descriptive, not ranked (caption)
  for (int k : ks)
    table.columns.push_back(Column{"", {{fmt::format("$R^2_{{{}}}$", k), Direction::higher}}, "r", true});

  for (const auto& column : columns) {
    std::vector<std::size_t> chosen;
    if (column.manifest) chosen = spread_indices(column.manifest->shapes.size(), shapes);
    for (const auto& method : methods) {
      Row row;
      row.rank_group = column.name;
      if (dataset_column) row.cells.push_back(Cell::text(column.display));
      row.cells.push_back(Cell::text(method.name));
      const std::size_t value_cells = 1 + ks.size();
      if (!column.manifest || !method.spec) {
        const std::string text = !column.manifest ? "n/a" : contract::not_available_text(method);
        for (std::size_t c = 0; c < value_cells; ++c) row.cells.push_back(Cell::text(text));
        if (column.manifest)
          record_value(output, published, column, method.name,
                       {{"available", false}, {"reason", method.unavailable}});
        table.rows.push_back(std::move(row));
        continue;
      }
      const DescriptorSpec& spec = *method.spec;
      // Per shape in parallel (the workspace caches descriptors and bases; results land by index).
      std::vector<CompressibilityResult> results(chosen.size());
      {
        Progress progress("compressibility " + method.name + " " + column.name, chosen.size(), "shapes");
        parallel_for(chosen.size(), [&](std::size_t s) {
          const std::size_t index = chosen[s];
          // Cached per shape, keyed by the descriptor and the spectrum it is measured against.
          const std::string key = cache_key(
              stages::kCompressibility, 1,
              {{"ks", ks}, {"descriptor_stage", stage}, {"normalization", to_string(spec.normalization)}},
              {context.workspace.descriptor_key(*column.manifest, index, spec),
               context.workspace.spectrum_key(*column.manifest, index, spectrum_options, mass_type)});
          const std::string blob = context.workspace.cache().blob(stages::kCompressibility, key, [&] {
            const Mat raw = context.workspace.raw_local_descriptor(*column.manifest, index, spec);
            const Mat descriptor =
                stage == "raw" ? raw : normalize_shape_descriptor(raw, spec.normalization, method.name);
            const ShapeGeometry& geometry = context.workspace.geometry(*column.manifest, index);
            const auto spectrum =
                context.workspace.spectrum(*column.manifest, index, spectrum_options, mass_type);
            const CompressibilityResult r =
                spectral_compressibility(descriptor, *spectrum, geometry.L, geometry.mass(mass_type), ks);
            Mat roughness(1, 1);
            roughness(0, 0) = r.roughness;
            return PayloadWriter()
                .add(r.ks)
                .add(Mat(r.energy_fraction))
                .add(r.channel_energy)
                .add(roughness)
                .add(Mat(r.channel_roughness))
                .add(r.channels)
                .bytes();
          });
          PayloadReader in(blob);
          CompressibilityResult& r = results[s];
          r.ks = in.ints();
          const Mat energy = in.matrix();
          r.energy_fraction = energy.size() ? Vec(energy.col(0)) : Vec();
          r.channel_energy = in.matrix();
          r.roughness = in.matrix()(0, 0);
          const Mat rough = in.matrix();
          r.channel_roughness = rough.size() ? Vec(rough.col(0)) : Vec();
          r.channels = in.ints();
          progress.tick();
        });
      }
      std::vector<double> roughness;
      std::vector<std::vector<double>> energy(ks.size());
      std::vector<int> used_channels;
      for (std::size_t s = 0; s < chosen.size(); ++s) {
        const CompressibilityResult& result = results[s];
        if (result.channels.empty())
          throw NumericalError(context.config_path.string() + ": " + method.name + " on " +
                               column.manifest->shapes[chosen[s]].id +
                               ": every descriptor channel is constant");
        roughness.push_back(result.roughness);
        for (std::size_t q = 0; q < ks.size(); ++q)
          energy[q].push_back(result.energy_fraction(static_cast<Eigen::Index>(q)));
        used_channels.push_back(static_cast<int>(result.channels.size()));
      }
      nlohmann::json reproduced = {{"shapes", chosen.size()},
                                   {"roughness", mean_spread(roughness).mean},
                                   {"roughness_std", mean_spread(roughness).std},
                                   {"channels_used", used_channels}};
      Cell rough = Cell::number(mean_spread(roughness).mean, roughness_decimals);
      row.cells.push_back(rough);
      for (std::size_t q = 0; q < ks.size(); ++q) {
        const double mean = mean_spread(energy[q]).mean;
        row.cells.push_back(Cell::number(mean));
        reproduced[fmt::format("r2_{}", ks[q])] = mean;
        reproduced[fmt::format("r2_{}_std", ks[q])] = mean_spread(energy[q]).std;
      }
      record_value(output, published, column, method.name, reproduced);
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
