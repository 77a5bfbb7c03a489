// tab:split-codebook-protocol: the fitted models (PCA projection, VLAD codebook) fitted on all
// evaluated shapes versus on a held-out fitting split only; rows = dataset × aggregation × method.
#include <algorithm>
#include <cmath>
#include <map>

#include "common.h"
#include "core/rng.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

// Indices of the fitting split: the manifest's `split: fit` shapes when it has any, else a
// stratified draw of round(fraction·|class|) shapes per class (at least 1, and at least 1 left for
// evaluation when the class has two or more shapes; a single-shape class, which has no relevant
// match to score anyway, goes to the fitting split), each class shuffled by its own stream of
// Rng(seed), so the split is reproducible.
std::vector<int> fitting_split(const Manifest& dataset, double fraction, std::uint64_t seed,
                               std::string& rule) {
  std::vector<int> fit;
  for (std::size_t i = 0; i < dataset.shapes.size(); ++i)
    if (dataset.shapes[i].split == "fit") fit.push_back(static_cast<int>(i));
  if (!fit.empty()) {
    rule = "manifest split: fit";
    return fit;
  }
  rule = "stratified, fraction " + std::to_string(fraction) + ", seed " + std::to_string(seed);
  const std::vector<int> labels = dataset.label_indices();
  std::map<int, std::vector<int>> by_label;
  for (std::size_t i = 0; i < labels.size(); ++i) by_label[labels[i]].push_back(static_cast<int>(i));
  for (auto& [label, members] : by_label) {
    Rng rng = Rng(seed).split(static_cast<std::uint64_t>(label));
    const std::vector<int> order = random_permutation(static_cast<int>(members.size()), rng);
    const int count = static_cast<int>(members.size());
    int take = static_cast<int>(std::lround(fraction * count));
    take = std::clamp(take, 1, std::max(1, count - 1));
    for (int k = 0; k < take; ++k)
      fit.push_back(members[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])]);
  }
  std::sort(fit.begin(), fit.end());
  return fit;
}

RetrievalScores score_subset(const Mat& codes, const std::vector<int>& labels,
                             const std::vector<int>& subset) {
  if (subset.empty()) return evaluate_retrieval(cosine_distance_matrix(codes), labels);
  Mat rows(static_cast<Eigen::Index>(subset.size()), codes.cols());
  std::vector<int> subset_labels;
  for (std::size_t i = 0; i < subset.size(); ++i) {
    rows.row(static_cast<Eigen::Index>(i)) = codes.row(subset[i]);
    subset_labels.push_back(labels[static_cast<std::size_t>(subset[i])]);
  }
  return evaluate_retrieval(cosine_distance_matrix(rows), subset_labels);
}

}  // namespace

ExperimentOutput run_tab_split_codebook_protocol(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const auto methods = read_methods(context, config["methods"]);
  const auto aggregations = read_aggregations(config["aggregations"]);
  const ConfigNode split = config["split"];
  const double fraction = split.get_double("fit_fraction", 0.5);
  const auto seed = static_cast<std::uint64_t>(split.get_int("seed", 13));
  if (!(fraction > 0 && fraction < 1)) split.fail("fit_fraction must be in (0, 1)");
  split.reject_unknown();
  const std::string evaluate_on = config.get_choice("evaluate_on", {"all", "held_out"}, "all");
  ExperimentOutput output = open_table_run(context, columns);
  context.record.set("aggregations", to_json(aggregations));
  context.record.set("evaluate_on", evaluate_on);
  const nlohmann::json published = published_values(context);

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false},
                   Column{"aggregation", {}, "l", false},
                   Column{"method", {}, "l", false},
                   Column{"", {{"all-fit mAP", Direction::higher}}, "c", false},
                   Column{"", {{"split-fit mAP", Direction::higher}}, "c", false},
                   Column{"$\\Delta$", {}, "c", false}};
  for (const auto& column : columns) {
    std::vector<int> fit, evaluation;
    if (column.manifest) {
      std::string rule;
      fit = fitting_split(*column.manifest, fraction, seed, rule);
      for (int i = 0; i < static_cast<int>(column.manifest->shapes.size()); ++i)
        if (!std::binary_search(fit.begin(), fit.end(), i)) evaluation.push_back(i);
      context.record.at("splits")[column.name] = {{"rule", rule}, {"fit", fit}, {"evaluation", evaluation}};
    }
    for (const auto& aggregation : aggregations) {
      for (const auto& method : methods) {
        Row row;
        row.cells = {Cell::text(column.name), Cell::text(aggregation.name), Cell::text(method.name)};
        if (!column.manifest) {
          pad_with_not_available(row, table);
          table.rows.push_back(std::move(row));
          continue;
        }
        const Manifest& dataset = *column.manifest;
        const std::vector<int> labels = dataset.label_indices();
        const std::vector<int> scored = evaluate_on == "held_out" ? evaluation : std::vector<int>{};
        const RetrievalRun all_fit =
            run_retrieval(context.workspace, dataset, method.spec, aggregation.protocol);
        const RetrievalRun split_fit =
            run_retrieval(context.workspace, dataset, method.spec, aggregation.protocol, fit);
        const RetrievalScores a = score_subset(all_fit.codes, labels, scored);
        const RetrievalScores s = score_subset(split_fit.codes, labels, scored);
        row.cells.push_back(Cell::number(a.map));
        row.cells.push_back(Cell::number(s.map));
        Cell delta = Cell::number(s.map - a.map);
        delta.parts[0].show_sign = true;
        row.cells.push_back(delta);
        record_value(output, published, column, aggregation.name + " / " + method.name,
                     {{"all_fit_map", a.map},
                      {"split_fit_map", s.map},
                      {"delta", s.map - a.map},
                      {"fit_shapes", fit.size()},
                      {"scored_shapes", scored.empty() ? labels.size() : scored.size()}});
        table.rows.push_back(std::move(row));
      }
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
