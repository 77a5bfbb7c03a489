#pragma once
// `paper_repro verify`: compares the reproduced numbers in run records with the published values
// their configs carry, cell by cell, within the config's tolerance. A cell computed on the built-in
// synthetic stand-in has no published counterpart and is reported as such, never as a pass.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pr {

enum class VerifyStatus {
  pass,           // |reproduced − published| ≤ tolerance
  fail,           // beyond the tolerance
  synthetic,      // computed on the synthetic stand-in: no published value to compare with
  unpublished,    // real data, but the paper has no value for this cell
  missing,        // published, but the run produced no number (dataset absent, "not available", …)
  informational,  // published but no tolerance (runtimes: hardware-dependent, shown for reference)
};
std::string to_string(VerifyStatus status);

struct VerifyCell {
  std::string label;    // tab:fair-vlad
  std::string role;     // the table's dataset column (faust_reg)
  std::string dataset;  // what filled it (synth_faust_reg, faust_reg)
  std::string row;      // the record row (dgm)
  std::string key;      // the value inside the row, dotted for nested values (map, top1, drop.partial)
  std::optional<double> published, reproduced;
  std::optional<double> tolerance;
  VerifyStatus status = VerifyStatus::missing;
  std::string note;  // why a cell is not compared (the record's own words where it has them)
};

struct VerifyReport {
  std::vector<VerifyCell> cells;
  std::vector<std::string> missing_records;  // labels asked for whose record does not exist
  int count(VerifyStatus status) const;
  // No cell failed and every record asked for exists (`--strict` exits non-zero otherwise).
  bool passed() const;
};

// Appends the cells of one run record (the .json beside a table) to `report`. The tolerance is the
// record's "tolerance" (the config's `tolerance:` key); without one, published cells are informational.
void verify_record(const nlohmann::json& record, VerifyReport& report);

// For every failed mAP cell of a table run under the fair VLAD protocol (tab:fair-vlad,
// tab:extended-baselines), names the single convention of a tab:conventions record whose alternative
// setting, on the same dataset column and method, comes nearest the published value — if it is
// nearer than the configuration used. The cell's note then reads e.g.
// "nearest convention: sign_of_L = M + tL (as written): 0.3580".
void annotate_nearest_conventions(VerifyReport& report, const nlohmann::json& conventions_record);

// Plain text: one line per cell, then the counts.
std::string render_verify_text(const VerifyReport& report);
// Markdown: a per-table summary (counts by status), then the per-cell table.
// `every_cell` false lists only the cells with a published value (pass / fail / missing), after the
// per-table counts: the README's results section, which is generated from it.
std::string render_verify_markdown(const VerifyReport& report, bool every_cell = true);

}  // namespace pr
