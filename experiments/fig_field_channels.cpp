// fig:field-channels: one mesh coloured by a few seed fields φ_{s,t} (Eq. 1-2) and by the six DGM
// moment channels over all seeds, at a small and a large scale (paper, "Seed-Conditioned Fields").
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common.h"
#include "core/errors.h"
#include "core/log.h"
#include "descriptors/dgm.h"
#include "descriptors/moments.h"
#include "experiments.h"
#include "figures/figure.h"
#include "figures/render.h"

namespace pr::experiments {

namespace {

// Short number for titles and messages: 0.01, 0.15, 30.
std::string format_scale(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", t);
  return buffer;
}

Eigen::Vector3d read_vector3(const ConfigNode& node) {
  const std::vector<double> values = node.as_doubles();
  if (values.size() != 3) node.fail("expected three numbers [x, y, z]");
  return {values[0], values[1], values[2]};
}

std::vector<std::size_t> read_positions(const ConfigNode& node, std::size_t count, const std::string& what) {
  std::vector<std::size_t> positions;
  for (const double value : node.as_doubles()) {
    if (value < 0 || value != static_cast<double>(static_cast<std::size_t>(value)) ||
        static_cast<std::size_t>(value) >= count) {
      node.fail("position " + format_scale(value) + " is not one of the descriptor's " +
                std::to_string(count) + " " + what);
    }
    positions.push_back(static_cast<std::size_t>(value));
  }
  if (positions.empty()) node.fail("needs at least one entry");
  return positions;
}

}  // namespace

ExperimentOutput run_fig_field_channels(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  if (columns.empty()) config["datasets"].fail("needs one dataset (the mesh is taken from the first)");
  const std::int64_t shape_index = config["shape_index"].as_int();
  const ConfigNode descriptor_node = config["descriptor"];
  const DescriptorSpec spec = descriptor_from_method(context, descriptor_node);
  descriptor_node.allow({"with"});
  descriptor_node.reject_unknown();
  if (spec.family() != DescriptorFamily::dgm) descriptor_node.fail("must be a DGM descriptor");
  const std::vector<std::size_t> seed_positions =
      read_positions(config["seeds"], static_cast<std::size_t>(spec.dgm().seed_count), "seeds");
  const std::vector<std::size_t> scale_positions =
      read_positions(config["scale_indices"], spec.dgm().heat.scales.size(), "scales");
  const ConfigNode render_node = config["render"];
  RenderOptions render;
  render.width = static_cast<int>(render_node["width"].as_int());
  render.height = static_cast<int>(render_node["height"].as_int());
  render.view_direction = read_vector3(render_node["view_direction"]);
  render.up = read_vector3(render_node["up"]);
  render.colormap = render_node.get_choice("colormap", colormap_names(), render.colormap);
  render.shading = render_node.get_bool("shading", render.shading);
  render_node.reject_unknown();
  config.allow({"caption"});
  config.reject_unknown();

  // A figure has no "n/a" cell: the one dataset it draws from must be there.
  if (columns.size() > 1)
    log_warning(context.label + ": drawing from " + columns.front().name + " only (the first dataset)");
  columns.resize(1);
  open_datasets(context, columns);
  const DatasetColumn& column = columns.front();
  if (!column.manifest) throw DatasetError(column.name + ": " + column.unavailable);
  const Manifest& dataset = *column.manifest;
  if (shape_index < 0 || static_cast<std::size_t>(shape_index) >= dataset.shapes.size()) {
    config["shape_index"].fail("shape " + std::to_string(shape_index) + " is outside " + column.name + "'s " +
                               std::to_string(dataset.shapes.size()) + " shapes");
  }
  const std::size_t index = static_cast<std::size_t>(shape_index);

  ExperimentOutput output;
  describe_datasets(context, columns, output);
  context.record.set("descriptor", spec.to_json());

  // The same operators and options the workspace's descriptor computation uses, so the moment
  // panels are the cached descriptor's raw channels (compute_dgm_fields ≡ compute_dgm's fields).
  const ShapeGeometry& geometry = context.workspace.geometry(dataset, index);
  const Vec& mass = geometry.mass(spec.mass);
  const DgmFields fields =
      spec.needs_spectrum()
          ? compute_dgm_fields(geometry.mesh, geometry.L, mass, geometry.graph, spec.dgm(),
                               context.workspace.spectrum(dataset, index, spec.spectrum(), spec.mass)->values)
          : compute_dgm_fields(geometry.mesh, geometry.L, mass, geometry.graph, spec.dgm());

  for (const std::size_t s : seed_positions)
    if (s >= fields.seeds.size())
      config["seeds"].fail("the mesh gave only " + std::to_string(fields.seeds.size()) + " seeds");

  std::vector<Panel> panels;
  nlohmann::json panel_records = nlohmann::json::array();
  auto add_panel = [&](const Vec& values, const std::string& title, const nlohmann::json& what) {
    double vmin = 0, vmax = 0;
    resolve_value_range(values, render, vmin, vmax);
    // A channel whose 1st-99th percentile range is empty renders in the colormap's middle colour;
    // the title says so rather than letting it pass for a mid-range value (with system `paper`,
    // the max over seeds is 1 at (almost) every vertex: some seed's response is clipped there).
    const bool constant = values.minCoeff() == values.maxCoeff();
    const bool flat = vmin == vmax;
    const std::string shown_title = constant ? title + " (constant)" : flat ? title + " (≈ constant)" : title;
    panels.push_back(Panel{render_scalar_field(geometry.mesh, values, render), shown_title});
    nlohmann::json entry = what;
    entry["title"] = shown_title;
    entry["constant"] = constant;
    entry["flat"] = flat;
    entry["display_range"] = {vmin, vmax};
    entry["value_range"] = {values.minCoeff(), values.maxCoeff()};
    entry["mean"] = values.mean();
    panel_records.push_back(entry);
  };

  // Row 1: single seed fields φ_{s,t}, every chosen seed at the first shown scale, then the next.
  nlohmann::json seed_records = nlohmann::json::array();
  for (const std::size_t s : seed_positions) {
    seed_records.push_back({{"fps_position", s}, {"vertex", fields.seeds[s]}});
  }
  for (const std::size_t j : scale_positions) {
    for (const std::size_t s : seed_positions) {
      add_panel(fields.fields[j].col(static_cast<Eigen::Index>(s)),
                "φ seed " + std::to_string(s + 1) + ", t=" + format_scale(fields.scales[j]),
                {{"kind", "seed_field"},
                 {"fps_position", s},
                 {"vertex", fields.seeds[s]},
                 {"scale", fields.scales[j]}});
    }
  }
  const std::size_t field_panels = panels.size();
  // Then one row per shown scale: the moment channels over all k seeds (Eq. after "z_t(x)").
  for (const std::size_t j : scale_positions) {
    const Mat moments = seed_moments(fields.fields[j], spec.dgm().moments);
    for (std::size_t c = 0; c < spec.dgm().moments.size(); ++c) {
      const std::string name = to_string(spec.dgm().moments[c]);
      add_panel(moments.col(static_cast<Eigen::Index>(c)), name + ", t=" + format_scale(fields.scales[j]),
                {{"kind", "moment"}, {"moment", name}, {"scale", fields.scales[j]}});
    }
  }
  // The moment rows set the grid width; the field panels fill whole rows of it.
  const int columns_count = static_cast<int>(std::max(spec.dgm().moments.size(), std::size_t{1}));

  const std::string caption_line = column.display + " shape " + std::to_string(index) + " (" +
                                   dataset.shapes[index].id + "): " + std::to_string(field_panels) +
                                   " seed fields, then moments over all " +
                                   std::to_string(fields.seeds.size()) +
                                   " seeds; each panel coloured over its own 1st-99th percentile range.";
  const ColorbarSpec colorbar{render.colormap, 0.0, 1.0, "low → high (per panel)"};
  const std::filesystem::path base = context.output_dir / "fig_field_channels";
  write_panel_grid(base, panels, columns_count, caption_line, &colorbar);
  output.files = {base.string() + ".pdf", base.string() + ".png"};

  const auto [page_width, page_height] = panel_grid_size(panels, columns_count, true, true);
  output.values = {{"dataset", column.name},
                   {"role", column.role},
                   {"shape_index", index},
                   {"shape_id", dataset.shapes[index].id},
                   {"vertices", geometry.mesh.num_vertices()},
                   {"seed_count", fields.seeds.size()},
                   {"seeds_shown", seed_records},
                   {"all_seed_vertices", fields.seeds},
                   {"scales", fields.scales},
                   {"scales_shown",
                    [&] {
                      std::vector<double> shown;
                      for (const std::size_t j : scale_positions) shown.push_back(fields.scales[j]);
                      return shown;
                    }()},
                   {"panels", panel_records},
                   {"grid",
                    {{"columns", columns_count},
                     {"rows", (panels.size() + columns_count - 1) / columns_count},
                     {"width", page_width},
                     {"height", page_height}}}};
  context.record.set("caption", config["caption"].as_string());
  return output;
}

}  // namespace pr::experiments
