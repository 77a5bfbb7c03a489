#include "repro/verify.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/errors.h"
#include "repro/config.h"

namespace pr {

std::string to_string(VerifyStatus status) {
  switch (status) {
    case VerifyStatus::pass:
      return "pass";
    case VerifyStatus::fail:
      return "FAIL";
    case VerifyStatus::missing:
      return "missing";
    case VerifyStatus::stand_in:
      return "stand-in";
    case VerifyStatus::synthetic:
      return "synthetic";
    case VerifyStatus::informational:
      return "informational";
    case VerifyStatus::fixed:
      return "fixed by the config";
  }
  return "?";
}

int VerifyReport::count(VerifyStatus status) const {
  int n = 0;
  for (const auto& cell : cells) n += cell.status == status;
  return n;
}

bool VerifyReport::passed() const {
  return count(VerifyStatus::fail) == 0 && count(VerifyStatus::missing) == 0 && missing_records.empty();
}

namespace {

using KeyPath = std::vector<std::string>;

std::string join_key(const KeyPath& path) {
  std::string joined;
  for (const auto& part : path) joined += (joined.empty() ? "" : ".") + part;
  return joined;
}

// Every numeric leaf of `node` with its key path (arrays by index). Keys may contain dots
// (mean_t0.01), so paths stay lists until they are displayed.
void numeric_leaves(const nlohmann::json& node, const KeyPath& prefix,
                    std::vector<std::pair<KeyPath, double>>& leaves) {
  if (node.is_number()) {
    leaves.emplace_back(prefix, node.get<double>());
  } else if (node.is_object()) {
    for (const auto& [key, child] : node.items()) {
      KeyPath path = prefix;
      path.push_back(key);
      numeric_leaves(child, path, leaves);
    }
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      KeyPath path = prefix;
      path.push_back(std::to_string(i));
      numeric_leaves(node[i], path, leaves);
    }
  }
}

// The node at a key path, or null.
const nlohmann::json* at_path(const nlohmann::json& node, const KeyPath& path) {
  const nlohmann::json* current = &node;
  for (const auto& part : path) {
    if (current->is_object()) {
      if (!current->contains(part)) return nullptr;
      current = &(*current)[part];
    } else if (current->is_array()) {
      const std::size_t index = static_cast<std::size_t>(std::stoul(part));
      if (index >= current->size()) return nullptr;
      current = &(*current)[index];
    } else {
      return nullptr;
    }
  }
  return current;
}

std::string first_text(const nlohmann::json& node) {
  if (node.is_string()) return node.get<std::string>();
  if (node.is_object() || node.is_array())
    for (const auto& child : node)
      if (std::string text = first_text(child); !text.empty()) return text;
  return "";
}

std::string number_text(const std::optional<double>& value) {
  if (!value) return "";
  const double magnitude = std::abs(*value);
  if (magnitude != 0 && (magnitude < 1e-3 || magnitude >= 1e5)) return fmt::format("{:.3g}", *value);
  return fmt::format("{:.4f}", *value);
}

std::string delta_text(const VerifyCell& cell) {
  if (!cell.published || !cell.reproduced) return "";
  if (cell.status == VerifyStatus::synthetic || cell.status == VerifyStatus::fixed) return "";
  return fmt::format("{:+.4f}", *cell.reproduced - *cell.published);
}

// '*' matches any run of characters.
bool glob_match(const std::string& pattern, const std::string& text) {
  std::size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == text[t]) {
      ++p, ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

// A `kinds:` / `keys:` / `default_kind` block (tolerances.yaml or a table's `tolerances:`) merged into
// `into`.
void merge_tolerance_block(const ConfigNode& block, nlohmann::json& into) {
  if (block.has("default_kind")) into["default_kind"] = block["default_kind"].as_string();
  if (block.has("kinds")) {
    const ConfigNode kinds = block["kinds"];
    for (const std::string& kind : kinds.keys()) {
      const ConfigNode rule = kinds[kind];
      nlohmann::json r = nlohmann::json::object();
      if (rule.has("absolute")) r["absolute"] = rule["absolute"].as_double();
      if (rule.has("relative")) r["relative"] = rule["relative"].as_double();
      for (const char* flag : {"exact", "informational", "fixed"})
        if (rule.get_bool(flag, false)) r[flag] = true;
      rule.reject_unknown();
      if (r.size() != 1)
        rule.fail("a kind needs exactly one of absolute, relative, exact, informational, fixed");
      if ((r.contains("absolute") && !(r["absolute"].get<double>() >= 0)) ||
          (r.contains("relative") && !(r["relative"].get<double>() >= 0)))
        rule.fail("a tolerance must be >= 0");
      into["kinds"][kind] = r;
    }
  }
  if (block.has("keys")) {
    const ConfigNode keys = block["keys"];
    for (const std::string& key : keys.keys()) into["keys"][key] = keys[key].as_string();
  }
  block.reject_unknown();
}

}  // namespace

std::optional<double> ToleranceRule::accepted(double published) const {
  if (informational || fixed) return std::nullopt;
  if (exact) return 0.0;
  if (relative) return *relative * std::abs(published);
  return absolute;
}

std::string ToleranceRule::text(double published) const {
  if (informational || fixed) return "-";
  if (exact) return "exact";
  if (relative) return fmt::format("±{:g}% ({:.3g})", 100.0 * *relative, *relative * std::abs(published));
  if (absolute) return fmt::format("±{:g}", *absolute);
  return "-";
}

nlohmann::json resolve_tolerances(const std::filesystem::path& experiments_dir, const ConfigNode& config) {
  nlohmann::json tolerances = {{"default_kind", "score"},
                               {"kinds", {{"score", {{"absolute", 0.02}}}}},
                               {"keys", nlohmann::json::object()}};
  const std::filesystem::path shared = experiments_dir / "tolerances.yaml";
  if (!experiments_dir.empty() && std::filesystem::exists(shared))
    merge_tolerance_block(ConfigNode::load_file(shared), tolerances);
  const std::string default_kind = tolerances["default_kind"].get<std::string>();
  if (config.has("tolerance")) {
    const double tolerance = config["tolerance"].as_double();
    if (!(tolerance >= 0)) config["tolerance"].fail("must be >= 0");
    tolerances["kinds"][default_kind] = {{"absolute", tolerance}};
  }
  if (config.has("tolerances")) merge_tolerance_block(config["tolerances"], tolerances);
  const std::string kind = tolerances["default_kind"].get<std::string>();
  if (!tolerances["kinds"].contains(kind))
    throw ConfigError(config.source(), "tolerances: default_kind '" + kind + "' is not a declared kind");
  for (const auto& [key, named] : tolerances["keys"].items())
    if (!tolerances["kinds"].contains(named.get<std::string>()))
      throw ConfigError(config.source(), "tolerances: key '" + key + "' names an undeclared kind '" +
                                             named.get<std::string>() + "'");
  return tolerances;
}

ToleranceRule tolerance_rule(const nlohmann::json& tolerances, const std::string& leaf_key) {
  std::string kind = tolerances.value("default_kind", std::string("score"));
  const nlohmann::json keys = tolerances.value("keys", nlohmann::json::object());
  if (keys.contains(leaf_key)) {
    kind = keys[leaf_key].get<std::string>();
  } else {
    for (const auto& [pattern, named] : keys.items())
      if (pattern.find('*') != std::string::npos && glob_match(pattern, leaf_key)) {
        kind = named.get<std::string>();
        break;
      }
  }
  ToleranceRule rule;
  rule.kind = kind;
  const nlohmann::json kinds = tolerances.value("kinds", nlohmann::json::object());
  const nlohmann::json r = kinds.value(kind, nlohmann::json::object());
  if (r.contains("absolute")) rule.absolute = r["absolute"].get<double>();
  if (r.contains("relative")) rule.relative = r["relative"].get<double>();
  rule.exact = r.value("exact", false);
  rule.informational = r.value("informational", false);
  rule.fixed = r.value("fixed", false);
  if (!rule.absolute && !rule.relative && !rule.exact && !rule.fixed) rule.informational = true;
  return rule;
}

namespace {

// What filled one column of a run: from the record's `datasets` list (describe_datasets).
struct ColumnInfo {
  bool known = false;
  std::string name;
  bool available = false;
  bool synthetic = false;
  std::string paper_dataset;  // which of the paper's datasets the manifest says it is ("" = none)
  std::string reason;         // why it is unavailable
};

ColumnInfo column_of(const nlohmann::json& record, const std::string& role) {
  ColumnInfo info;
  if (record.contains("datasets") && record["datasets"].is_array())
    for (const auto& d : record["datasets"]) {
      if (d.value("role", std::string()) != role) continue;
      info.known = true;
      info.name = d.value("name", std::string());
      info.available = d.value("available", false);
      info.synthetic = d.value("synthetic", false);
      info.paper_dataset = d.value("paper_dataset", std::string());
      info.reason = d.value("reason", std::string());
      return info;
    }
  // Records without a `datasets` entry for the role: what the values themselves say.
  const nlohmann::json values = record.value("values", nlohmann::json::object());
  if (values.contains(role) && values[role].is_object())
    for (const auto& [row, entry] : values[role].items()) {
      if (!entry.is_object()) continue;
      info.known = info.available = true;
      info.name = entry.value("dataset", role);
      const nlohmann::json published = entry.value("published", nlohmann::json());
      info.synthetic = published.is_string() && published.get<std::string>().rfind("synthetic", 0) == 0;
      info.paper_dataset = info.name == role ? role : "";
      return info;
    }
  return info;
}

// The published values of a record: its `published` block, or (records written before it existed)
// the `published` objects stored beside each value.
nlohmann::json published_of(const nlohmann::json& record) {
  if (record.contains("published") && record["published"].is_object()) return record["published"];
  nlohmann::json published = nlohmann::json::object();
  // A named copy: iterating .items() of the temporary itself would dangle (it dies before the loop).
  const nlohmann::json values = record.value("values", nlohmann::json::object());
  for (const auto& [role, rows] : values.items()) {
    if (!rows.is_object()) continue;
    for (const auto& [row, entry] : rows.items())
      if (entry.is_object() && entry.contains("published") && !entry["published"].is_string() &&
          !entry["published"].is_null())
        published[role][row] = entry["published"];
  }
  return published;
}

nlohmann::json tolerances_of(const nlohmann::json& record) {
  if (record.contains("tolerances") && record["tolerances"].is_object()) return record["tolerances"];
  // Older records: one absolute tolerance, or none (then every cell is informational).
  nlohmann::json t = {
      {"default_kind", "score"}, {"kinds", nlohmann::json::object()}, {"keys", nlohmann::json::object()}};
  if (record.contains("tolerance") && record["tolerance"].is_number())
    t["kinds"]["score"] = {{"absolute", record["tolerance"].get<double>()}};
  else
    t["kinds"]["score"] = {{"informational", true}};
  return t;
}

}  // namespace

void verify_record(const nlohmann::json& record, VerifyReport& report) {
  const std::string label = record.value("label", std::string("?"));
  const nlohmann::json published = published_of(record);
  const nlohmann::json tolerances = tolerances_of(record);
  const nlohmann::json planted_on = record.value("published_on", nlohmann::json::object());
  const nlohmann::json values = record.value("values", nlohmann::json::object());
  for (const auto& [role, rows] : published.items()) {
    if (!rows.is_object()) continue;
    const ColumnInfo column = column_of(record, role);
    for (const auto& [row, published_entry] : rows.items()) {
      std::vector<std::pair<KeyPath, double>> leaves;
      numeric_leaves(published_entry, {}, leaves);
      const nlohmann::json* entry =
          values.contains(role) && values[role].is_object() && values[role].contains(row) ? &values[role][row]
                                                                                          : nullptr;
      for (const auto& [key, value] : leaves) {
        VerifyCell cell;
        cell.label = label;
        cell.role = role;
        cell.dataset = column.known ? column.name : "";
        cell.row = row;
        cell.key = join_key(key);
        cell.published = value;
        const ToleranceRule rule = tolerance_rule(tolerances, key.empty() ? row : key.back());
        cell.kind = rule.kind;
        cell.tolerance = rule.accepted(value);
        cell.tolerance_text = rule.text(value);
        // The reproduced number at the same key path (a bare number when the published one is too).
        const nlohmann::json* found = nullptr;
        if (entry && entry->contains("reproduced")) {
          const nlohmann::json& reproduced = (*entry)["reproduced"];
          found = at_path(reproduced, key);
          if (found == nullptr && key.empty() && reproduced.is_number()) found = &reproduced;
        }
        if (found && found->is_number()) cell.reproduced = found->get<double>();
        if (cell.published && cell.reproduced && cell.tolerance)
          cell.within_tolerance = std::abs(*cell.reproduced - *cell.published) <= *cell.tolerance + 1e-12;

        const bool planted = planted_on.contains(role) && planted_on[role].is_string() &&
                             planted_on[role].get<std::string>() == column.name;
        if (rule.fixed) {
          cell.status = VerifyStatus::fixed;
        } else if (!column.known) {
          cell.status = VerifyStatus::missing;
          cell.note = "no " + role + " column in this run (dataset left out)";
        } else if (!column.available) {
          cell.status = VerifyStatus::missing;
          cell.note = column.reason.empty() ? column.name + " not available" : column.reason;
        } else if (!cell.reproduced) {
          cell.status = VerifyStatus::missing;
          const std::string text = entry ? first_text(entry->value("reproduced", nlohmann::json())) : "";
          if (found && found->is_string())
            cell.note = found->get<std::string>();
          else if (!text.empty() && found == nullptr)
            cell.note = text;
          else if (!entry)
            cell.note = "the run has no row '" + row + "' (mistyped key?)";
          else
            cell.note = "the run has no value '" + cell.key + "' in row '" + row + "' (mistyped key?)";
        } else if (column.synthetic && !planted) {
          cell.status = VerifyStatus::synthetic;
          cell.note = "built-in synthetic benchmark: no published value applies";
        } else if (!planted && column.paper_dataset != role) {
          cell.status = VerifyStatus::stand_in;
          // Rendered after the status: "stand-in (tosca_r for tosca, within tolerance)".
          cell.note = column.name + " for " + role +
                      (rule.informational      ? ""
                       : cell.within_tolerance ? ", within tolerance"
                                               : ", beyond tolerance");
          if (column.paper_dataset.empty() && column.name == role)
            cell.note +=
                "; its manifest names no paper dataset (prepared before `data prepare` recorded it? "
                "prepare it again)";
        } else if (rule.informational || !cell.tolerance) {
          cell.status = VerifyStatus::informational;
        } else {
          cell.status = cell.within_tolerance ? VerifyStatus::pass : VerifyStatus::fail;
          if (planted) cell.note = "planted on " + column.name;
        }
        report.cells.push_back(cell);
      }
    }
  }
}

void annotate_nearest_conventions(VerifyReport& report, const nlohmann::json& conventions_record) {
  if (!conventions_record.contains("values") || !conventions_record["values"].is_object()) return;
  const nlohmann::json& values = conventions_record["values"];
  for (VerifyCell& cell : report.cells) {
    if (cell.status != VerifyStatus::fail || cell.key != "map" || !cell.published || !cell.reproduced)
      continue;
    if (cell.label != "tab:fair-vlad" && cell.label != "tab:extended-baselines") continue;
    if (!values.contains(cell.role)) continue;
    double best_gap = std::abs(*cell.reproduced - *cell.published);
    std::string best;
    for (const auto& [key, entry] : values[cell.role].items()) {
      const nlohmann::json reproduced = entry.value("reproduced", nlohmann::json());
      if (!reproduced.is_object() || reproduced.value("method", std::string()) != cell.row) continue;
      const nlohmann::json* map = at_path(reproduced, {"alternative", "map"});
      if (map == nullptr || !map->is_number()) continue;
      const double gap = std::abs(map->get<double>() - *cell.published);
      if (gap < best_gap) {
        best_gap = gap;
        best = fmt::format("{} = {}: {:.4f}", key,
                           reproduced["alternative"].value("setting", std::string("alternative")),
                           map->get<double>());
      }
    }
    if (!best.empty()) cell.note = "nearest convention: " + best;
  }
}

void annotate_explanations(VerifyReport& report, const nlohmann::json& explain_json) {
  if (!explain_json.contains("cells") || !explain_json["cells"].is_array()) return;
  for (VerifyCell& cell : report.cells) {
    for (const auto& e : explain_json["cells"]) {
      if (e.value("label", "") != cell.label || e.value("role", "") != cell.role ||
          e.value("row", "") != cell.row || e.value("key", "") != cell.key)
        continue;
      cell.explanation = e.value("explanation_text", std::string());
      break;
    }
  }
}

namespace {

const std::vector<VerifyStatus>& status_order() {
  static const std::vector<VerifyStatus> order = {
      VerifyStatus::pass,      VerifyStatus::fail,          VerifyStatus::missing, VerifyStatus::stand_in,
      VerifyStatus::synthetic, VerifyStatus::informational, VerifyStatus::fixed};
  return order;
}

std::string counts_line(const VerifyReport& report) {
  return fmt::format(
      "{} pass, {} fail, {} missing, {} stand-in, {} synthetic, {} informational, {} fixed by the config; "
      "{} records missing",
      report.count(VerifyStatus::pass), report.count(VerifyStatus::fail), report.count(VerifyStatus::missing),
      report.count(VerifyStatus::stand_in), report.count(VerifyStatus::synthetic),
      report.count(VerifyStatus::informational), report.count(VerifyStatus::fixed),
      report.missing_records.size());
}

std::string column_text(const VerifyCell& cell) {
  return cell.dataset.empty() || cell.dataset == cell.role ? cell.role
                                                           : cell.role + " (" + cell.dataset + ")";
}

}  // namespace

std::string render_verify_text(const VerifyReport& report) {
  std::string text;
  for (const auto& cell : report.cells) {
    std::string tail = cell.note.empty() ? "" : " (" + cell.note + ")";
    if (!cell.explanation.empty()) tail += " [" + cell.explanation + "]";
    text += fmt::format(
        "{:<30} {:<28} {:<26} {:<18} published {:>10}  reproduced {:>10}  delta {:>8}  tol {:>14}  {}{}\n",
        cell.label, column_text(cell), cell.row, cell.key, number_text(cell.published),
        number_text(cell.reproduced), delta_text(cell), cell.tolerance_text, to_string(cell.status), tail);
  }
  for (const auto& label : report.missing_records)
    text += label + ": no run record (run `paper_repro table " + label + "`)\n";
  text += "verify: " + counts_line(report) + "\n";
  return text;
}

std::string render_verify_markdown(const VerifyReport& report, bool every_cell) {
  std::vector<std::string> labels;
  std::map<std::string, std::map<VerifyStatus, int>> counts;
  for (const auto& cell : report.cells) {
    if (!counts.count(cell.label)) labels.push_back(cell.label);
    ++counts[cell.label][cell.status];
  }
  std::string md = "**verify: " + counts_line(report) + ".**\n\n";
  md += "| table | pass | fail | missing | stand-in | synthetic | informational | fixed |\n";
  md += "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& label : labels) {
    md += "| `" + label + "`";
    for (VerifyStatus status : status_order()) md += fmt::format(" | {}", counts[label][status]);
    md += " |\n";
  }
  for (const auto& label : report.missing_records) md += "| `" + label + "` | no run record | | | | | | |\n";
  auto listed = [&](const VerifyCell& cell) {
    return every_cell || cell.status == VerifyStatus::pass || cell.status == VerifyStatus::fail ||
           cell.status == VerifyStatus::missing || cell.status == VerifyStatus::stand_in;
  };
  const bool any_listed = std::any_of(report.cells.begin(), report.cells.end(), listed);
  if (!every_cell && !any_listed)
    return md +
           "\nNo published cell was compared: every column was computed on the built-in synthetic "
           "benchmark.\n";
  md += "\n| table | dataset | row | value | published | reproduced | Δ | tol. | status |\n";
  md += "|---|---|---|---|---:|---:|---:|---:|---|\n";
  for (const auto& cell : report.cells) {
    if (!listed(cell)) continue;
    std::string status = to_string(cell.status) + (cell.note.empty() ? "" : ": " + cell.note);
    if (!cell.explanation.empty()) status += "; " + cell.explanation;
    for (char& c : status)
      if (c == '|') c = '/';
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} | {} | {} |\n", cell.label, column_text(cell),
                      cell.row, cell.key, number_text(cell.published), number_text(cell.reproduced),
                      delta_text(cell), cell.tolerance_text, status);
  }
  return md;
}

}  // namespace pr
