#include "repro/record_view.h"

namespace pr {

namespace {

// A typed cell from a JSON object, or nullopt when it does not have the type's fields.
template <typename Cell>
std::optional<Cell> cell_of(const nlohmann::json* node) {
  if (node == nullptr || !node->is_object()) return std::nullopt;
  try {
    return node->get<Cell>();
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// j.at(key) as a double; a JSON null or text is a type error (from_json's contract).
double number_field(const nlohmann::json& j, const char* key) {
  const nlohmann::json& value = j.at(key);
  if (!value.is_number())
    throw nlohmann::json::type_error::create(302, std::string(key) + " is not a number", &j);
  return value.get<double>();
}

}  // namespace

std::string brief_reason(const std::string& message) {
  const auto paren = message.find(" (");
  return paren == std::string::npos ? message : message.substr(0, paren);
}

void to_json(nlohmann::json& j, const RetrievalCell& cell) { j = {{"map", cell.map}, {"top1", cell.top1}}; }
void from_json(const nlohmann::json& j, RetrievalCell& cell) {
  cell.map = number_field(j, "map");
  cell.top1 = number_field(j, "top1");
}

void to_json(nlohmann::json& j, const TimingCell& cell) {
  j = {{"seconds_per_shape", cell.seconds_per_shape}, {"shapes_timed", cell.shapes_timed}};
}
void from_json(const nlohmann::json& j, TimingCell& cell) {
  cell.seconds_per_shape = number_field(j, "seconds_per_shape");
  cell.shapes_timed = static_cast<int>(number_field(j, "shapes_timed"));
}

void to_json(nlohmann::json& j, const CorrespondenceCell& cell) {
  j = {{"nn_error", cell.nn_error},
       {"nn_hit", cell.nn_hit},
       {"pyfm_error", cell.pyfm_error},
       {"pyfm_hit", cell.pyfm_hit}};
}
void from_json(const nlohmann::json& j, CorrespondenceCell& cell) {
  cell.nn_error = number_field(j, "nn_error");
  cell.nn_hit = number_field(j, "nn_hit");
  cell.pyfm_error = number_field(j, "pyfm_error");
  cell.pyfm_hit = number_field(j, "pyfm_hit");
}

void to_json(nlohmann::json& j, const CellSource& source) {
  j = {{"table", source.table}, {"row", source.row}, {"value", source.value}};
}
void from_json(const nlohmann::json& j, CellSource& source) {
  source.table = j.at("table").get<std::string>();
  source.row = j.at("row").get<std::string>();
  source.value = j.at("value").get<std::string>();
}

void to_json(nlohmann::json& j, const EffectCell& cell) {
  j = {{"effect", cell.effect}, {"from", cell.from}};
}
void from_json(const nlohmann::json& j, EffectCell& cell) {
  cell.effect = number_field(j, "effect");
  cell.from = j.at("from").get<std::vector<CellSource>>();
}

void to_json(nlohmann::json& j, const RobustnessCell& cell) {
  j = {{"drop", cell.drop},
       {"clean_map", cell.clean_map},
       {"perturbed_map", cell.perturbed_map},
       {"perturbed_top1", cell.perturbed_top1},
       {"mean_vertex_ratio", cell.mean_vertex_ratio},
       {"severity", cell.severity}};
}
void from_json(const nlohmann::json& j, RobustnessCell& cell) {
  cell.drop = number_field(j, "drop");
  cell.clean_map = number_field(j, "clean_map");
  cell.perturbed_map = number_field(j, "perturbed_map");
  cell.perturbed_top1 = number_field(j, "perturbed_top1");
  cell.mean_vertex_ratio = number_field(j, "mean_vertex_ratio");
  cell.severity = number_field(j, "severity");
}

bool RecordView::has(const std::string& role) const { return values_.is_object() && values_.contains(role); }

bool RecordView::has(const std::string& role, const std::string& row) const {
  return has(role) && values_[role].is_object() && values_[role].contains(row);
}

std::vector<std::string> RecordView::rows(const std::string& role) const {
  std::vector<std::string> names;
  if (!has(role) || !values_[role].is_object()) return names;
  for (const auto& [row, entry] : values_[role].items()) names.push_back(row);
  return names;
}

std::string RecordView::dataset(const std::string& role, const std::string& row) const {
  if (!has(role, row)) return "";
  const nlohmann::json& entry = values_[role][row];
  if (!entry.is_object() || !entry.contains("dataset") || !entry["dataset"].is_string()) return "";
  return entry["dataset"].get<std::string>();
}

const nlohmann::json* RecordView::reproduced(const std::string& role, const std::string& row) const {
  if (!has(role, row)) return nullptr;
  const nlohmann::json& entry = values_[role][row];
  if (!entry.is_object() || !entry.contains("reproduced")) return nullptr;
  return &entry["reproduced"];
}

std::optional<double> RecordView::number(const std::string& role, const std::string& row,
                                         const std::vector<std::string>& path) const {
  const nlohmann::json* node = reproduced(role, row);
  if (node == nullptr) return std::nullopt;
  for (const std::string& key : path) {
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

std::optional<RetrievalCell> RecordView::retrieval(const std::string& role, const std::string& row) const {
  return cell_of<RetrievalCell>(reproduced(role, row));
}

std::optional<RetrievalCell> RecordView::retrieval(const std::string& role, const std::string& row,
                                                   const std::string& aggregation) const {
  const nlohmann::json* node = reproduced(role, row);
  if (node == nullptr || !node->is_object() || !node->contains(aggregation)) return std::nullopt;
  return cell_of<RetrievalCell>(&(*node)[aggregation]);
}

std::optional<TimingCell> RecordView::timing(const std::string& role, const std::string& row) const {
  return cell_of<TimingCell>(reproduced(role, row));
}

std::optional<CorrespondenceCell> RecordView::correspondence(const std::string& role,
                                                             const std::string& row) const {
  return cell_of<CorrespondenceCell>(reproduced(role, row));
}

std::optional<EffectCell> RecordView::effect(const std::string& role, const std::string& row) const {
  return cell_of<EffectCell>(reproduced(role, row));
}

std::optional<RobustnessCell> RecordView::robustness(const std::string& role, const std::string& row,
                                                     const std::string& method) const {
  const nlohmann::json* node = reproduced(role, row);
  if (node == nullptr || !node->is_object() || !node->contains(method)) return std::nullopt;
  return cell_of<RobustnessCell>(&(*node)[method]);
}

std::string RecordView::unavailable_reason(const std::string& role, const std::string& row) const {
  const nlohmann::json* node = reproduced(role, row);
  if (node == nullptr) return "";
  // The brief reason: a quoted file path would not break inside a table's paragraph column.
  if (node->is_string()) return brief_reason(node->get<std::string>());
  if (node->is_object())
    for (const auto& [key, child] : node->items())
      if (child.is_string() && child.get<std::string>().rfind("not available", 0) == 0)
        return brief_reason(child.get<std::string>());
  return "";
}

}  // namespace pr
