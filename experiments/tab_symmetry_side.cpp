// tab:symmetry-side: left/right side proxy — a linear logistic classifier (Ceres) predicts the side
// sign of each vertex from its local descriptor, trained on the other shapes (leave-one-shape-out by
// default) and scored per held-out shape; vertices near the median plane are dropped. Mean ± std of
// balanced accuracy and ROC-AUC over the shapes.
#include <fmt/format.h>
#include <optional>
#include <string>

#include "common.h"
#include "contract_common.h"
#include "core/errors.h"
#include "diagnostics/side_classifier.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

SideOptions read_side_options(const ConfigNode& node) {
  SideOptions options;
  options.logistic.lambda = node.get_double("lambda", options.logistic.lambda);
  options.logistic.balance_classes = node.get_bool("balance_classes", options.logistic.balance_classes);
  options.logistic.max_iterations =
      static_cast<int>(node.get_int("max_iterations", options.logistic.max_iterations));
  options.logistic.gradient_tolerance =
      node.get_double("gradient_tolerance", options.logistic.gradient_tolerance);
  options.folds = static_cast<int>(node.get_int("folds", options.folds));
  options.seed = static_cast<std::uint64_t>(node.get_int("seed", static_cast<std::int64_t>(options.seed)));
  options.max_train_rows_per_shape =
      static_cast<int>(node.get_int("max_train_rows_per_shape", options.max_train_rows_per_shape));
  node.reject_unknown();
  if (!(options.logistic.lambda >= 0)) node.fail("lambda must be >= 0");
  if (options.folds < 0) node.fail("folds must be >= 0 (0 = leave one shape out)");
  if (options.max_train_rows_per_shape < 0) node.fail("max_train_rows_per_shape must be >= 0 (0 = all)");
  return options;
}

Cell mean_std_cell(double mean, double std) {
  Cell cell = Cell::number(mean);
  cell.parts[0].spread = std;
  return cell;
}

}  // namespace

ExperimentOutput run_tab_symmetry_side(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const std::vector<contract::ContractMethod> methods =
      contract::read_contract_methods(context, config["methods"]);
  const int shape_count = static_cast<int>(config.get_int("shapes", 20));
  const SideOptions options = read_side_options(config["classifier"]);
  const std::optional<contract::SideRule> fallback = contract::read_side_rule(config["side_fallback"]);
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  context.record.set("classifier",
                     {{"lambda", options.logistic.lambda},
                      {"balance_classes", options.logistic.balance_classes},
                      {"folds", options.folds == 0 ? "leave-one-shape-out" : std::to_string(options.folds)},
                      {"seed", options.seed},
                      {"max_train_rows_per_shape", options.max_train_rows_per_shape}});

  Table table = paper_table(context);
  const bool dataset_column = columns.size() > 1;
  if (dataset_column) table.columns.push_back(Column{"dataset", {}, "l", false});
  table.columns.push_back(Column{"method", {}, "l", false});
  table.columns.push_back(Column{"shapes", {}, "c", false});
  table.columns.push_back(Column{"", {{"balanced acc.", Direction::higher}}, "c", true});
  table.columns.push_back(Column{"", {{"ROC-AUC", Direction::higher}}, "c", true});

  for (const auto& column : columns) {
    std::vector<std::size_t> chosen;
    std::vector<std::vector<int>> labels;
    std::string no_labels;  // why this dataset has no side labels (contract::side_labels), "" if it has
    if (column.manifest) {
      contract::SideLabels sides = contract::side_labels(context.workspace, *column.manifest, shape_count,
                                                         fallback, MassType::barycentric);
      context.record.set("side_labels_" + column.role, sides.to_json(fallback));
      if (const std::string note = sides.note(column.name); !note.empty()) table.notes.push_back(note);
      no_labels = sides.unavailable;
      chosen = std::move(sides.shapes);
      labels = std::move(sides.labels);
    }
    for (const auto& method : methods) {
      Row row;
      row.rank_group = column.name;
      if (dataset_column) row.cells.push_back(Cell::text(column.display));
      row.cells.push_back(Cell::text(method.name));
      const auto unavailable_row = [&](const std::string& text, const std::string& reason) {
        for (int c = 0; c < 3; ++c) row.cells.push_back(Cell::text(text));
        if (column.manifest)
          record_value(output, published, column, method.name,
                       {{"available", false}, {"text", text}, {"reason", reason}});
        table.rows.push_back(std::move(row));
      };
      if (!no_labels.empty()) {
        unavailable_row("n/a: no side labels", no_labels);
        continue;
      }
      const contract::RowDescriptors computed =
          contract::row_descriptors(context.workspace, column, method, chosen);
      if (!computed.available()) {
        unavailable_row(computed.unavailable_text, computed.reason);
        continue;
      }
      std::vector<Mat> descriptors;
      for (const std::size_t index : chosen) descriptors.push_back(computed.by_shape.at(index));
      const SideResult result = cached_side_classifier(context.workspace, descriptors, labels, options);
      row.cells.push_back(Cell::text(std::to_string(chosen.size())));
      row.cells.push_back(mean_std_cell(result.balanced_accuracy_mean, result.balanced_accuracy_std));
      row.cells.push_back(mean_std_cell(result.auc_mean, result.auc_std));
      std::vector<double> per_shape_accuracy(
          result.balanced_accuracy.data(), result.balanced_accuracy.data() + result.balanced_accuracy.size());
      std::vector<double> per_shape_auc(result.auc.data(), result.auc.data() + result.auc.size());
      record_value(output, published, column, method.name,
                   {{"available", true},
                    {"shapes", chosen.size()},
                    {"balanced_accuracy", result.balanced_accuracy_mean},
                    {"balanced_accuracy_std", result.balanced_accuracy_std},
                    {"auc", result.auc_mean},
                    {"auc_std", result.auc_std},
                    {"per_shape_balanced_accuracy", per_shape_accuracy},
                    {"per_shape_auc", per_shape_auc},
                    {"test_vertices", result.test_vertices}});
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
