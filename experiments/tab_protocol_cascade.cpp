// tab:protocol-cascade: signed mAP effects of each protocol layer, computed from the run records of
// the tables that measure them (never re-typed): aggregation, input signal, heat steps, codebook
// repeat spread, codebook transfer.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "common.h"
#include "core/errors.h"
#include "experiments.h"

namespace pr::experiments {

namespace {

CellSource read_ref(const ConfigNode& node) {
  CellSource ref{node["table"].as_string(), node["row"].as_string(), node["value"].as_string()};
  node.reject_unknown();
  return ref;
}

struct Factor {
  std::string name;
  std::string kind;  // difference | best_minus | value | negated
  std::vector<CellSource>
      terms;  // difference: [a, b]; best_minus: [baseline, candidates...]; value/negated: [v]
  std::vector<std::string> roles;  // empty = every dataset
  bool signed_effect = true;
};

Factor read_factor(const ConfigNode& node) {
  Factor f;
  f.name = node["name"].as_string();
  f.kind = node.get_choice("kind", {"difference", "best_minus", "value", "negated"}, "difference");
  if (f.kind == "difference") {
    f.terms = {read_ref(node["minuend"]), read_ref(node["subtrahend"])};
  } else if (f.kind == "best_minus") {
    f.terms.push_back(read_ref(node["baseline"]));
    const ConfigNode candidates = node["candidates"];
    for (std::size_t i = 0; i < candidates.size(); ++i) f.terms.push_back(read_ref(candidates.at(i)));
    if (f.terms.size() < 2) node.fail("best_minus needs candidates");
  } else {
    f.terms = {read_ref(node["of"])};
  }
  f.signed_effect = f.kind != "value";
  if (node.has("roles")) f.roles = node["roles"].as_strings();
  node.reject_unknown();
  return f;
}

}  // namespace

ExperimentOutput run_tab_protocol_cascade(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  std::vector<Factor> factors;
  const ConfigNode list = config["factors"];
  for (std::size_t i = 0; i < list.size(); ++i) factors.push_back(read_factor(list.at(i)));
  const ConfigNode colors = config["colors"];
  const std::string positive = colors["positive"].as_string(), negative = colors["negative"].as_string();
  colors.reject_unknown();
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  std::map<std::string, RecordView> records;  // table label -> its values
  const auto lookup = [&](const CellSource& ref, const std::string& role) -> std::optional<double> {
    if (!records.count(ref.table))
      records.emplace(ref.table, RecordView(context.dependency_values(ref.table)));
    const RecordView& values = records.at(ref.table);
    if (!values.has(role, ref.row)) return std::nullopt;
    const std::optional<double> value = values.number(role, ref.row, {ref.value});
    if (!value)
      throw ConfigError(context.config_path.string(),
                        ref.table + " row '" + ref.row + "' has no value '" + ref.value + "'");
    return value;
  };

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false}, Column{"cascade factor", {}, "l", false},
                   Column{"mAP effect", {}, "c", false}};
  for (const auto& column : columns) {
    for (const auto& factor : factors) {
      if (!factor.roles.empty() &&
          std::find(factor.roles.begin(), factor.roles.end(), column.role) == factor.roles.end())
        continue;
      Row row;
      row.cells = {Cell::text(column.name), Cell::text(factor.name)};
      std::optional<double> effect;
      if (column.manifest) {
        std::vector<std::optional<double>> terms;
        for (const auto& ref : factor.terms) terms.push_back(lookup(ref, column.role));
        const bool complete =
            std::all_of(terms.begin(), terms.end(), [](const auto& t) { return t.has_value(); });
        if (complete) {
          if (factor.kind == "difference")
            effect = *terms[0] - *terms[1];
          else if (factor.kind == "value")
            effect = *terms[0];
          else if (factor.kind == "negated")
            effect = -*terms[0];
          else {
            double best = -std::numeric_limits<double>::infinity();
            for (std::size_t t = 1; t < terms.size(); ++t) best = std::max(best, *terms[t]);
            effect = best - *terms[0];
          }
        }
      }
      if (!effect) {
        row.cells.push_back(Cell::text("n/a"));
      } else {
        CellValue value;
        value.value = *effect;
        value.show_sign = factor.signed_effect;
        // Coloured by the sign of the printed value: a rounded zero stays black, as in the paper.
        const double printed = std::round(*effect * 1000.0) / 1000.0;
        if (factor.signed_effect && printed != 0.0) value.color = printed > 0 ? positive : negative;
        row.cells.push_back(Cell{{value}});
        record_value(output, published, column, factor.name, EffectCell{*effect, factor.terms});
      }
      table.rows.push_back(std::move(row));
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
