// tab:foundation-probe: geometry descriptors vs lifted view features (DINOv2-small patch tokens,
// rendered normals) under one global protocol: mean/std/max pooling of the per-vertex features,
// cosine retrieval, leave-one-out mAP and top-1. Rows = methods; columns = shapes, dim, mAP, top-1.
// A lifted-feature row whose per-vertex files are absent prints "not available: needs <provider>
// features" (Workspace throws DatasetError with that message; src/lift/npy.h has the file format).
#include <fmt/format.h>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"
#include "lift/lift.h"

namespace pr::experiments {
namespace {

constexpr const char* kNotAvailable = "not available:";

// Mean fraction of vertices a pixel lands on, over a few shapes (normal lifts only): how much of
// each lifted feature is rendered rather than filled in from neighbours.
double mean_seen_fraction(ExperimentContext& context, const Manifest& dataset, const LiftOptions& options,
                          int shapes) {
  double total = 0;
  const auto indices = spread_indices(dataset.shapes.size(), shapes);
  for (std::size_t index : indices) {
    const TriMesh& mesh = context.workspace.geometry(dataset, index).mesh;
    LiftStats stats;
    lifted_normals(mesh, options, &stats);
    total += static_cast<double>(stats.seen_vertices) / mesh.num_vertices();
  }
  return total / static_cast<double>(indices.size());
}

}  // namespace

ExperimentOutput run_tab_foundation_probe(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  if (protocol.kind != AggregationKind::pooling)
    config["aggregation"].fail("the probe pools lifted features: kind must be pooling");
  const int coverage_shapes = static_cast<int>(config.get_int("coverage_shapes", 5));
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("methods", [&] {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& m : methods) j.push_back({{"name", m.name}, {"descriptor", m.spec.to_json()}});
    return j;
  }());
  context.record.set("aggregation", to_json(protocol));
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  const bool several = columns.size() > 1;
  if (several) table.columns.push_back(Column{"dataset", {}, "l", false});
  table.columns.push_back(Column{"method", {}, "l", false});
  table.columns.push_back(Column{"shapes", {}, "c", false});
  table.columns.push_back(Column{"dim", {}, "c", false});
  table.columns.push_back(Column{"", {{"mAP", Direction::higher}}, "c", true});
  table.columns.push_back(Column{"", {{"top-1", Direction::higher}}, "c", true});
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const DatasetColumn& column = columns[c];
    if (column.manifest) record_heat_resonance(context, column, methods);
    for (const auto& method : methods) {
      Row row;
      row.rank_group = column.name;
      if (several) row.cells.push_back(Cell::text(column.display));
      row.cells.push_back(Cell::text(method.name));
      if (!column.manifest) {
        pad_with_not_available(row, table);
        table.rows.push_back(std::move(row));
        continue;
      }
      const Manifest& dataset = *column.manifest;
      row.cells.push_back(Cell::text(std::to_string(dataset.shapes.size())));
      try {
        const RetrievalRun run = run_retrieval(context.workspace, dataset, method.spec, protocol);
        row.cells.push_back(Cell::text(std::to_string(run.codes.cols())));
        row.cells.push_back(Cell::number(run.scores.map));
        row.cells.push_back(Cell::number(run.scores.top1));
        nlohmann::json reproduced = {{"map", run.scores.map},
                                     {"top1", run.scores.top1},
                                     {"dim", run.codes.cols()},
                                     {"shapes", dataset.shapes.size()}};
        if (method.spec.family() == DescriptorFamily::lift &&
            method.spec.lift().source == LiftSource::normals)
          reproduced["seen_vertex_fraction"] =
              mean_seen_fraction(context, dataset, method.spec.lift().view, coverage_shapes);
        record_value(output, published, column, method.name, reproduced);
      } catch (const DatasetError& error) {
        const std::string message = error.what();
        if (message.rfind(kNotAvailable, 0) != 0) throw;  // a broken dataset is an error, not a row
        row.cells.push_back(Cell::text("n/a"));
        row.cells.push_back(Cell::text(brief_reason(message)));
        row.cells.push_back(Cell::text("n/a"));
        record_value(output, published, column, method.name,
                     {{"status", brief_reason(message)}, {"detail", message}});
        table.notes.push_back(fmt::format("{} on {}: {}", method.name, column.name, message));
      }
      table.rows.push_back(std::move(row));
    }
    if (several && c + 1 < columns.size())
      table.midrule_after.push_back(static_cast<int>(table.rows.size()) - 1);
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
