#pragma once
// The experiment registry: the paper's catalogue of 33 tables and 5 figures, the experiment
// modules that implement them (experiments/<module>.cpp + .yaml), and the runner that turns a
// label into a .tex table (or PDF/PNG figure) plus a .json run record.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/library_log.h"
#include "repro/config.h"
#include "repro/table.h"
#include "repro/workspace.h"

namespace pr {

class RunRecord;

struct CatalogueEntry {
  std::string label;     // "tab:fair-vlad"
  std::string kind;      // "table" or "figure"
  std::string title;     // short description
  bool in_paper = true;  // false: a table this project adds (tab:conventions)
};
// In the order they appear in paper.tex, then the project's own tables.
const std::vector<CatalogueEntry>& paper_catalogue();
std::string module_name(const std::string& label);  // "tab:fair-vlad" -> "tab_fair_vlad"

struct ExperimentContext {
  std::string label;  // the table/figure being made
  Workspace& workspace;
  RunRecord& record;
  ConfigNode config;  // the experiment's literate YAML
  std::filesystem::path config_path;
  std::filesystem::path experiments_dir;      // for shared configs (descriptors.yaml)
  std::vector<std::string> dataset_override;  // --datasets
  std::filesystem::path output_dir;           // figures write here
  // The run-record `values` of another experiment (e.g. tab:protocol-cascade reads tab:heat-steps):
  // runs it with its own config, the same datasets and output folder, unless it already ran in this
  // process with the same options; its outputs are written as if the user had run it.
  std::function<nlohmann::json(const std::string& label)> dependency_values;
  // Replaced keys of experiments/descriptors.yaml (`--set descriptors:...`, the convention search);
  // every read of the descriptor library applies them, so `with:` blocks still win over them.
  std::vector<ConfigOverride> descriptor_overrides;

  // One failing column does not lose a table: the runner re-runs the experiment with the columns
  // that failed (by dataset name) in this map, and open_datasets shows each of them as an
  // unavailable column whose reason is "failed: ..." (or "n/a: ..." for a NotApplicableError: the
  // dataset lacks what the table needs, which is no failure). open_datasets also adds a dataset
  // whose manifest it cannot open here.
  struct ColumnFailure {
    std::string reason;
    bool not_applicable = false;
  };
  std::map<std::string, ColumnFailure> failed_columns;
  // The dataset columns open_datasets saw, so the runner can tell which one an error came from.
  struct OpenedColumn {
    std::string role, name, display;
    std::filesystem::path folder;  // empty when unavailable
  };
  std::vector<OpenedColumn> opened_columns;
};

struct ExperimentOutput {
  std::optional<Table> table;
  std::vector<std::filesystem::path> files;          // figure outputs (PDF, PNG, CSV)
  std::vector<std::string> header_lines;             // extra "% ..." lines in the .tex header
  nlohmann::json values = nlohmann::json::object();  // the numbers, for the run record and verify
};

using ExperimentFn = std::function<ExperimentOutput(ExperimentContext&)>;

struct Experiment {
  std::string label;
  ExperimentFn run;
};

void register_experiment(Experiment experiment);
const Experiment* find_experiment(const std::string& label);
bool is_implemented(const std::string& label);
// Throws UnknownNameError("unknown table label 'tab:fair-vald'; did you mean: tab:fair-vlad?").
const CatalogueEntry& catalogue_entry(const std::string& label, const std::string& kind = "");

struct RunOptions {
  WorkspaceOptions workspace;
  std::filesystem::path output_dir = "results";
  std::filesystem::path experiments_dir;        // where <module>.yaml live
  std::optional<std::filesystem::path> config;  // --config override
  std::vector<std::string> datasets;            // --datasets override
  // --set: replaced keys of the table's YAML and of descriptors.yaml (ConfigOverride). The run
  // record lists them and the config hash covers them; a dependency inherits only the
  // descriptors.yaml ones (the table ones name paths of this table's YAML).
  std::vector<ConfigOverride> overrides;
};

struct RunResult {
  std::string label;
  std::filesystem::path tex;  // tables
  std::filesystem::path json;
  std::vector<std::filesystem::path> files;
  double seconds = 0;
  // Columns whose computation failed ("<name>: <reason>"): the table was written with the others,
  // the failed cells saying why, and the command exits non-zero.
  std::vector<std::string> failed_columns;
};

// Runs one experiment end to end; outputs are written atomically under output_dir/tables or
// output_dir/figures. `workspace` may be shared across runs (paper_repro all).
// A failure that names one dataset column (its name or a file in its folder; never a config error
// or a full disk) fails only that column: the experiment runs again without it, the table is
// written with the others and "failed: <reason>" in that column's cells, one error line names the
// column, and RunResult::failed_columns lists it. When no column is left, the error is thrown.
// A NotApplicableError naming a column makes it "n/a: <reason>" the same way, without failing.
RunResult run_experiment(const std::string& label, const RunOptions& options, Workspace& workspace);

// Whether `label` already ran in this process with these options (e.g. as another table's
// dependency), so `paper_repro all` need not run it again.
bool ran_in_this_process(const std::string& label, const RunOptions& options, const Workspace& workspace);

// The library (glog) messages counted since `before` (a library_log() snapshot), for a run
// record's `library_log`: {warnings, errors, messages: [{severity, where, message, count}]}.
nlohmann::json library_log_since(const std::vector<LibraryLogEntry>& before);

// Every "<label>: <dataset>: <reason>" column failure of this process (dependencies included), for
// the exit code of the command that ran them.
std::vector<std::string> column_failures_in_this_process();

// Default location of the experiment configs: $PAPER_REPRO_EXPERIMENTS, else the source tree's
// experiments/ folder recorded at build time.
std::filesystem::path default_experiments_dir();

}  // namespace pr
