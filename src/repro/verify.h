#pragma once
// `paper_repro verify`: compares the paper's published values, which each table's config carries,
// with the values its run reproduced, cell by cell. The loop is over the PUBLISHED values: a
// published cell the run has no number for (dataset left out, column unavailable, mistyped key) is
// `missing`, never silently skipped. A cell is compared only when its column holds the paper's own
// dataset (the manifest written by `data prepare <paper dataset>` says which one it is) or the
// dataset the config says its values were planted on (`published_on`, tests); any other filler of a
// column is a `stand-in`, shown with its delta but counted apart from pass and fail, and the
// built-in synthetic benchmark is `synthetic`. Tolerances are per value kind
// (experiments/tolerances.yaml, refined by a table's `tolerance:` / `tolerances:`).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pr {

class ConfigNode;

enum class VerifyStatus {
  pass,           // compared: |reproduced − published| ≤ tolerance
  fail,           // compared: beyond the tolerance
  missing,        // published, but the run has no number for it
  stand_in,       // the column holds another dataset than the paper's (delta shown, not compared)
  synthetic,      // the column holds the built-in synthetic benchmark
  informational,  // a runtime: hardware-dependent, shown for reference
  fixed,          // a value the config fixes (dims, runs, a grid point): not a cell to verify
};
std::string to_string(VerifyStatus status);

// How a value of one kind is compared (experiments/tolerances.yaml `kinds:`).
struct ToleranceRule {
  std::string kind;                // score, spread, magnitude, count, runtime, fixed, ...
  std::optional<double> absolute;  // accepted |Δ|
  std::optional<double> relative;  // accepted |Δ| as a fraction of |published|
  bool exact = false;              // |Δ| must be 0
  bool informational = false;
  bool fixed = false;
  // The accepted |Δ| for a published value (nullopt: not compared); "±0.02", "±50% (0.0045)", "exact".
  std::optional<double> accepted(double published) const;
  std::string text(double published) const;
};

// The tolerance rules of one table: experiments/tolerances.yaml (when present in
// `experiments_dir`), the table's `tolerance:` as the absolute tolerance of the default kind, then
// the table's own `tolerances:` block (same layout: default_kind, kinds, keys). As JSON, for the
// run record: {"default_kind", "kinds": {kind: {absolute|relative|exact|informational|fixed}},
// "keys": {leaf key or glob: kind}}.
nlohmann::json resolve_tolerances(const std::filesystem::path& experiments_dir, const ConfigNode& config);
// The rule for a value whose last key is `leaf_key` (exact key first, then globs in order).
ToleranceRule tolerance_rule(const nlohmann::json& tolerances, const std::string& leaf_key);

struct VerifyCell {
  std::string label;    // tab:fair-vlad
  std::string role;     // the paper's dataset column (faust_reg)
  std::string dataset;  // what filled it (synth_faust_reg, faust_reg, mine)
  std::string row;      // the record row (DGM)
  std::string key;      // the value inside the row, dotted for nested values (map, top1, DGM-VLAD.drop)
  std::optional<double> published, reproduced;
  std::optional<double> tolerance;  // accepted |Δ| for this cell (absolute, from its kind)
  std::string tolerance_text;       // "±0.02", "±50% (0.0045)", "exact", "-"
  std::string kind;                 // the value kind of the tolerance rule
  bool within_tolerance = false;    // |Δ| ≤ tolerance (also shown for stand-ins and synthetic cells)
  VerifyStatus status = VerifyStatus::missing;
  std::string note;         // why a cell is not compared (the record's own words where it has them)
  std::string explanation;  // from `paper_repro explain` (tab_explain.json), when it ran
};

struct VerifyReport {
  std::vector<VerifyCell> cells;
  std::vector<std::string> missing_records;  // labels asked for whose record does not exist
  int count(VerifyStatus status) const;
  // No cell failed or is missing, and every record asked for exists (`--strict` exits 1 otherwise).
  bool passed() const;
};

// Appends the published cells of one run record (the .json beside a table) to `report`.
void verify_record(const nlohmann::json& record, VerifyReport& report);

// For every failed mAP cell of a table run under the fair VLAD protocol (tab:fair-vlad,
// tab:extended-baselines), names the single convention of a tab:conventions record whose alternative
// setting, on the same dataset column and method, comes nearest the published value — if it is
// nearer than the configuration used. The cell's note then reads e.g.
// "nearest convention: sign_of_L = M + tL (as written): 0.3580".
void annotate_nearest_conventions(VerifyReport& report, const nlohmann::json& conventions_record);

// Adds `paper_repro explain`'s verdict (its tab_explain.json) to the matching cells: "reproduced",
// "explained by {conventions} (joint fit)", "explained by {conventions} (this cell only)" or
// "unexplained within the declared space".
void annotate_explanations(VerifyReport& report, const nlohmann::json& explain_json);

// Plain text: one line per cell, then the counts.
std::string render_verify_text(const VerifyReport& report);
// Markdown: a per-table summary (counts by status), then the per-cell table.
// `every_cell` false lists only the cells that were compared or are missing or stand-ins (not the
// synthetic, runtime and fixed ones), after the per-table counts: the README's results section.
std::string render_verify_markdown(const VerifyReport& report, bool every_cell = true);

}  // namespace pr
