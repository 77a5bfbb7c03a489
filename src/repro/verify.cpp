#include "repro/verify.h"

#include <algorithm>

#include <cmath>
#include <fmt/format.h>
#include <map>

namespace pr {

std::string to_string(VerifyStatus status) {
  switch (status) {
    case VerifyStatus::pass: return "pass";
    case VerifyStatus::fail: return "FAIL";
    case VerifyStatus::synthetic: return "synthetic: no published value";
    case VerifyStatus::unpublished: return "no published value";
    case VerifyStatus::missing: return "missing";
    case VerifyStatus::informational: return "informational";
  }
  return "?";
}

int VerifyReport::count(VerifyStatus status) const {
  int n = 0;
  for (const auto& cell : cells) n += cell.status == status;
  return n;
}

bool VerifyReport::passed() const { return count(VerifyStatus::fail) == 0 && missing_records.empty(); }

namespace {

using KeyPath = std::vector<std::string>;

std::string join_key(const KeyPath& path) {
  std::string joined;
  for (const auto& part : path) joined += (joined.empty() ? "" : ".") + part;
  return joined;
}

// Every numeric leaf of `node` with its key path (arrays by index). Keys may contain dots
// (mean_t0.01), so paths stay lists until they are displayed.
void numeric_leaves(const nlohmann::json& node, const KeyPath& prefix, std::vector<std::pair<KeyPath, double>>& leaves) {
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
  return fmt::format("{:+.4f}", *cell.reproduced - *cell.published);
}

}  // namespace

void verify_record(const nlohmann::json& record, VerifyReport& report) {
  const std::string label = record.value("label", std::string("?"));
  std::optional<double> tolerance;
  if (record.contains("tolerance") && record["tolerance"].is_number()) tolerance = record["tolerance"].get<double>();
  if (!record.contains("values") || !record["values"].is_object()) return;
  for (const auto& [role, rows] : record["values"].items()) {
    if (!rows.is_object()) continue;
    for (const auto& [row, entry] : rows.items()) {
      if (!entry.is_object()) continue;
      VerifyCell base;
      base.label = label;
      base.role = role;
      base.row = row;
      base.dataset = entry.value("dataset", role);
      base.tolerance = tolerance;
      const nlohmann::json reproduced = entry.value("reproduced", nlohmann::json());
      const nlohmann::json published = entry.value("published", nlohmann::json());
      std::vector<std::pair<KeyPath, double>> leaves;
      if (published.is_string() || published.is_null()) {
        // Nothing to compare with: list what was computed, marked as such.
        numeric_leaves(reproduced, {}, leaves);
        for (const auto& [key, value] : leaves) {
          VerifyCell cell = base;
          cell.key = join_key(key);
          cell.reproduced = value;
          cell.status = published.is_string() ? VerifyStatus::synthetic : VerifyStatus::unpublished;
          if (published.is_string() && published.get<std::string>().rfind("synthetic", 0) != 0) {
            cell.status = VerifyStatus::unpublished;
            cell.note = published.get<std::string>();
          }
          report.cells.push_back(cell);
        }
        if (leaves.empty() && !first_text(reproduced).empty()) {
          VerifyCell cell = base;
          cell.status = published.is_string() ? VerifyStatus::synthetic : VerifyStatus::unpublished;
          cell.note = first_text(reproduced);
          report.cells.push_back(cell);
        }
        continue;
      }
      numeric_leaves(published, {}, leaves);
      for (const auto& [key, value] : leaves) {
        VerifyCell cell = base;
        cell.key = join_key(key);
        cell.published = value;
        const nlohmann::json* found = at_path(reproduced, key);
        if (found == nullptr && leaves.size() == 1 && reproduced.is_number()) found = &reproduced;
        if (found == nullptr || !found->is_number()) {
          cell.status = VerifyStatus::missing;
          cell.note = found && found->is_string() ? found->get<std::string>() : "no reproduced value";
        } else {
          cell.reproduced = found->get<double>();
          if (!tolerance) {
            cell.status = VerifyStatus::informational;
          } else {
            cell.status = std::abs(*cell.reproduced - value) <= *tolerance + 1e-12 ? VerifyStatus::pass : VerifyStatus::fail;
          }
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
    if (cell.status != VerifyStatus::fail || cell.key != "map" || !cell.published || !cell.reproduced) continue;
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
        best = fmt::format("{} = {}: {:.4f}", key, reproduced["alternative"].value("setting", std::string("alternative")),
                           map->get<double>());
      }
    }
    if (!best.empty()) cell.note = "nearest convention: " + best;
  }
}

std::string render_verify_text(const VerifyReport& report) {
  std::string text;
  for (const auto& cell : report.cells) {
    text += fmt::format("{:<30} {:<12} {:<26} {:<18} published {:>10}  reproduced {:>10}  delta {:>8}  tol {:>6}  {}{}\n",
                        cell.label, cell.role, cell.row, cell.key, number_text(cell.published),
                        number_text(cell.reproduced), delta_text(cell),
                        cell.tolerance ? fmt::format("{:g}", *cell.tolerance) : "-", to_string(cell.status),
                        cell.note.empty() ? "" : " (" + cell.note + ")");
  }
  for (const auto& label : report.missing_records) text += label + ": no run record (run `paper_repro table " + label + "`)\n";
  text += fmt::format("verify: {} pass, {} fail, {} missing, {} informational, {} without a published value, {} synthetic; {} records missing\n",
                      report.count(VerifyStatus::pass), report.count(VerifyStatus::fail),
                      report.count(VerifyStatus::missing), report.count(VerifyStatus::informational),
                      report.count(VerifyStatus::unpublished), report.count(VerifyStatus::synthetic),
                      report.missing_records.size());
  return text;
}

std::string render_verify_markdown(const VerifyReport& report, bool every_cell) {
  const std::vector<VerifyStatus> order = {VerifyStatus::pass, VerifyStatus::fail, VerifyStatus::missing,
                                           VerifyStatus::informational, VerifyStatus::unpublished,
                                           VerifyStatus::synthetic};
  std::vector<std::string> labels;
  std::map<std::string, std::map<VerifyStatus, int>> counts;
  for (const auto& cell : report.cells) {
    if (!counts.count(cell.label)) labels.push_back(cell.label);
    ++counts[cell.label][cell.status];
  }
  std::string md = fmt::format("**verify: {} pass, {} fail, {} missing, {} informational, {} without a published value, "
                               "{} synthetic (no published value); {} records missing.**\n\n",
                               report.count(VerifyStatus::pass), report.count(VerifyStatus::fail),
                               report.count(VerifyStatus::missing), report.count(VerifyStatus::informational),
                               report.count(VerifyStatus::unpublished), report.count(VerifyStatus::synthetic),
                               report.missing_records.size());
  md += "| table | pass | fail | missing | informational | no published value | synthetic |\n";
  md += "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& label : labels) {
    md += "| `" + label + "`";
    for (VerifyStatus status : order) md += fmt::format(" | {}", counts[label][status]);
    md += " |\n";
  }
  for (const auto& label : report.missing_records) md += "| `" + label + "` | no run record | | | | | |\n";
  const bool any_published = std::any_of(report.cells.begin(), report.cells.end(), [](const VerifyCell& cell) {
    return cell.status == VerifyStatus::pass || cell.status == VerifyStatus::fail || cell.status == VerifyStatus::missing;
  });
  if (!every_cell && !any_published)
    return md + "\nNo cell has a published value to compare: every cell above was computed on the built-in synthetic "
                "benchmark.\n";
  md += "\n| table | dataset | row | value | published | reproduced | Δ | tol. | status |\n";
  md += "|---|---|---|---|---:|---:|---:|---:|---|\n";
  for (const auto& cell : report.cells) {
    const bool published = cell.status == VerifyStatus::pass || cell.status == VerifyStatus::fail ||
                           cell.status == VerifyStatus::missing;
    if (!every_cell && !published) continue;
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} | {} | {}{} |\n", cell.label,
                      cell.role == cell.dataset ? cell.role : cell.role + " (" + cell.dataset + ")", cell.row, cell.key,
                      number_text(cell.published), number_text(cell.reproduced), delta_text(cell),
                      cell.tolerance ? fmt::format("{:g}", *cell.tolerance) : "", to_string(cell.status),
                      cell.note.empty() ? "" : ": " + cell.note);
  }
  return md;
}

}  // namespace pr
