// tab:heat-steps: one-step versus multistep implicit heat responses inside DGM; rows = dataset ×
// aggregation × number of sequential implicit steps, with mAP, top-1 and extraction time.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_heat_steps(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto variants = read_variants(context, config["variants"], {"steps"});
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const auto& spec = variants[i].spec;
    if (spec.family() != DescriptorFamily::dgm || spec.dgm().field != DgmField::implicit_heat)
      config["variants"].at(i).fail("every variant must be an implicit-heat DGM descriptor");
    // The printed label must be the computed one, so the table cannot disagree with its descriptor.
    if (variants[i].labels[0] != std::to_string(spec.dgm().heat.steps))
      config["variants"].at(i).fail("steps label " + variants[i].labels[0] +
                                    " differs from the descriptor's heat.steps " +
                                    std::to_string(spec.dgm().heat.steps));
  }
  const auto aggregations = read_aggregations(config["aggregations"]);
  const TimingOptions timing = read_timing(config["timing"]);
  ExperimentOutput output = open_table_run(context, columns);
  TimingProvenance provenance;
  context.record.set("aggregations", to_json(aggregations));
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false},
                   Column{"aggregation", {}, "l", false},
                   Column{"steps", {}, "c", false},
                   Column{"", {{"mAP", Direction::higher}}, "c", true},
                   Column{"", {{"top-1", Direction::higher}}, "c", false},  // the paper marks mAP only
                   Column{"", {{"sec./shape", Direction::lower}}, "c", false}};
  for (const auto& column : columns) {
    std::vector<std::optional<double>> seconds(variants.size());
    if (column.manifest)
      for (std::size_t v = 0; v < variants.size(); ++v)
        seconds[v] = mean_extraction_seconds(context, *column.manifest, variants[v].spec, timing,
                                             "DGM steps " + variants[v].key, &provenance);
    if (column.manifest)
      record_heat_resonance(context, column, [&] {
        std::vector<NamedMethod> methods;
        for (const auto& v : variants) methods.push_back({"steps " + v.key, v.spec});
        return methods;
      }());
    for (const auto& aggregation : aggregations) {
      for (std::size_t v = 0; v < variants.size(); ++v) {
        Row row;
        row.rank_group = column.name + "/" + aggregation.name;
        row.cells = {Cell::text(column.name), Cell::text(aggregation.name),
                     Cell::text(variants[v].labels[0])};
        if (!column.manifest) {
          pad_with_not_available(row, table);
        } else {
          const RetrievalRun run =
              run_retrieval(context.workspace, *column.manifest, variants[v].spec, aggregation.protocol);
          row.cells.push_back(Cell::number(run.scores.map));
          row.cells.push_back(Cell::number(run.scores.top1));
          row.cells.push_back(Cell::number(*seconds[v], timing.decimals));
          record_value(
              output, published, column, aggregation.name + " / " + variants[v].key,
              {{"map", run.scores.map}, {"top1", run.scores.top1}, {"seconds_per_shape", *seconds[v]}});
        }
        table.rows.push_back(std::move(row));
      }
    }
  }
  add_timing_provenance(context, output, provenance);
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
