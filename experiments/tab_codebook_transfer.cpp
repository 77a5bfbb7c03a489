// tab:codebook-transfer: DGM-VLAD with the codebook and PCA fitted on a source dataset, applied
// unchanged to other datasets; rows = targets, columns = transferred mAP, in-domain mAP, gap.
#include "common.h"
#include "experiments.h"

namespace pr::experiments {

ExperimentOutput run_tab_codebook_transfer(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  if (columns.size() < 2) config["datasets"].fail("needs the source dataset first, then at least one target");
  const DescriptorSpec spec = descriptor_from_method(context, config["method"]);
  config["method"].allow({"name"});
  config["method"].reject_unknown();
  const std::string method_name = config["method"]["name"].as_string();
  // A dataset-fitted normalisation would be refitted on the target, leaking target statistics.
  if (spec.normalization == NormalizationScope::dataset ||
      spec.normalization == NormalizationScope::pca_whiten)
    config["method"].fail("transfer needs a per-shape (or no) local normalisation, not a fitted one");
  const AggregationProtocol protocol = parse_aggregation(config["aggregation"]);
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregation", to_json(protocol));
  context.record.set("method", {{"name", method_name}, {"descriptor", spec.to_json()}});
  const nlohmann::json published = published_values(context);
  const DatasetColumn& source = columns.front();
  context.record.set("source", source.name);

  Table table = paper_table(context);
  table.rank_across_rows = true;  // the paper marks the better of the two mAPs of each target
  table.columns = {Column{"target", {}, "l", false},
                   Column{"", {{source.display + "-codebook mAP", Direction::higher}}, "c", true},
                   Column{"", {{"in-domain mAP", Direction::higher}}, "c", true},
                   Column{"", {{"transfer gap", Direction::lower}}, "c", false}};
  std::optional<RetrievalRun> source_run;
  if (source.manifest) source_run = run_retrieval(context.workspace, *source.manifest, spec, protocol);
  for (std::size_t c = 1; c < columns.size(); ++c) {
    const DatasetColumn& target = columns[c];
    Row row;
    row.cells.push_back(Cell::text(target.name));
    if (!target.manifest || !source_run) {
      pad_with_not_available(row, table);
      table.rows.push_back(std::move(row));
      continue;
    }
    const Manifest& dataset = *target.manifest;
    const Mat codes = source_run->encoder.encode(context.workspace.local_descriptors(dataset, spec));
    const RetrievalScores transferred =
        evaluate_retrieval(cosine_distance_matrix(codes), dataset.label_indices());
    const RetrievalScores in_domain = run_retrieval(context.workspace, dataset, spec, protocol).scores;
    const double gap = in_domain.map - transferred.map;
    row.cells.push_back(Cell::number(transferred.map));
    row.cells.push_back(Cell::number(in_domain.map));
    row.cells.push_back(Cell::number(gap));
    record_value(output, published, target, method_name,
                 {{"transfer_map", transferred.map},
                  {"transfer_top1", transferred.top1},
                  {"in_domain_map", in_domain.map},
                  {"in_domain_top1", in_domain.top1},
                  {"transfer_gap", gap},
                  {"source", source.name}});
    table.rows.push_back(std::move(row));
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
