#include "repro/registry.h"

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "core/errors.h"
#include "core/fs.h"
#include "core/library_log.h"
#include "core/log.h"
#include "core/sha256.h"
#include "repro/build_info.h"
#include "repro/record.h"
#include "repro/verify.h"

namespace pr {
namespace {

std::map<std::string, Experiment>& registry() {
  static std::map<std::string, Experiment> experiments;
  return experiments;
}

std::vector<std::string> catalogue_labels(const std::string& kind) {
  std::vector<std::string> labels;
  for (const auto& entry : paper_catalogue())
    if (kind.empty() || entry.kind == kind) labels.push_back(entry.label);
  return labels;
}

}  // namespace

const std::vector<CatalogueEntry>& paper_catalogue() {
  static const std::vector<CatalogueEntry> catalogue = {
      {"fig:protocol-audit", "figure", "protocol cascade audit diagram"},
      {"tab:positioning", "table", "positioning of descriptor families"},
      {"fig:field-channels", "figure", "representative DGM fields and moment channels"},
      {"tab:efficiency", "table", "average descriptor runtime per shape"},
      {"tab:datasets", "table", "datasets and protocols"},
      {"tab:native", "table", "native implementation retrieval mAP"},
      {"tab:fair-vlad", "table", "aggregation-matched VLAD retrieval (main fair comparison)"},
      {"tab:extended-baselines", "table",
       "extended VLAD-cosine baselines (GMSD, heat-kernel approximations)"},
      {"tab:robustness-fixed", "table", "fixed-severity robustness (mAP drop)"},
      {"tab:seed-stability", "table", "seed-count and seed-initialisation stability"},
      {"fig:native-fair", "figure", "native versus aggregation-matched retrieval"},
      {"tab:vlad-repeat", "table", "VLAD codebook repeat stability"},
      {"tab:protocol-cascade", "table", "protocol cascade audit (signed mAP effects)"},
      {"fig:robustness-curves", "figure", "frozen-codebook robustness curves"},
      {"fig:dimensionality", "figure", "dimensionality sensitivity of the fair pipeline"},
      {"tab:dgm-linear", "table", "nonlinear DGM normalisation versus linear whitening"},
      {"tab:pyfm-correspondence", "table", "functional maps + ZoomOut correspondence diagnostic"},
      {"tab:followup-design-probes", "table", "follow-up design probes"},
      {"tab:spectral-compressibility", "table", "spectral compressibility diagnostic"},
      {"tab:pyfm-bandwidth", "table", "DGM bandwidth diagnostic"},
      {"tab:synchronized-seed-dgm", "table", "ground-truth seed synchronisation diagnostic"},
      {"tab:csas-extended", "table", "expanded CSAS diagnostic"},
      {"tab:extended-timing", "table", "extraction time of the extended baselines"},
      {"tab:codebook-transfer", "table", "DGM-VLAD codebook transfer"},
      {"tab:split-codebook-protocol", "table", "split-aware codebook protocol check"},
      {"tab:robustness-full-grid", "table", "full robustness severity grid"},
      {"tab:field-time", "table", "field and time-scale ablation"},
      {"tab:field-mode-heat-method", "table", "heat-method geodesic field diagnostic"},
      {"tab:heat-response-diagnostics", "table", "raw implicit heat-response diagnostics"},
      {"tab:heat-steps", "table", "one-step versus multistep implicit heat responses"},
      {"tab:moment-tensor", "table", "moment-set and tensor-branch ablation"},
      {"tab:information-compression", "table", "moment compression and soft-Voronoi diagnostics"},
      {"tab:ph-diagnostic", "table", "0-D persistent-homology diagnostic"},
      {"tab:seed-permutation", "table", "vertex-reordering stability"},
      {"tab:mechanism-probes", "table", "mechanism probes"},
      {"tab:negative-insights", "table", "negative results as design evidence"},
      {"tab:symmetry-side", "table", "left/right side proxy diagnostic"},
      {"tab:foundation-probe", "table", "foundation-feature probe"},
      // Not in the paper: the open conventions of docs/conventions.md, one at a time.
      {"tab:conventions", "table", "open conventions of the text and their mAP effect (not in the paper)",
       false},
  };
  return catalogue;
}

std::string module_name(const std::string& label) {
  std::string name = label;
  for (char& c : name)
    if (c == ':' || c == '-') c = '_';
  return name;
}

void register_experiment(Experiment experiment) {
  const std::string label = experiment.label;
  catalogue_entry(label);  // only the paper's labels can be registered
  registry()[label] = std::move(experiment);
}

const Experiment* find_experiment(const std::string& label) {
  auto it = registry().find(label);
  return it == registry().end() ? nullptr : &it->second;
}

bool is_implemented(const std::string& label) { return find_experiment(label) != nullptr; }

const CatalogueEntry& catalogue_entry(const std::string& label, const std::string& kind) {
  for (const auto& entry : paper_catalogue())
    if (entry.label == label && (kind.empty() || entry.kind == kind)) return entry;
  std::string message =
      "unknown " + (kind.empty() ? std::string("table or figure") : kind) + " label '" + label + "'";
  const auto suggestions = close_matches(label, catalogue_labels(kind));
  if (!suggestions.empty()) {
    message += "; did you mean: ";
    for (std::size_t i = 0; i < suggestions.size(); ++i) message += (i ? ", " : "") + suggestions[i];
    message += "?";
  }
  message += " (`paper_repro list` shows all labels)";
  throw UnknownNameError(message);
}

std::filesystem::path default_experiments_dir() {
  if (const char* env = std::getenv("PAPER_REPRO_EXPERIMENTS"); env && *env) return env;
  return std::filesystem::path(build_info::kSourceDir) / "experiments";
}

namespace {

// Values of experiments already run in this process, by label and options (paper_repro all runs a
// dependency once, not once per dependent table).
std::map<std::string, nlohmann::json>& dependency_memo() {
  static std::map<std::string, nlohmann::json> memo;
  return memo;
}

std::string memo_key(const std::string& label, const RunOptions& options, const Workspace& workspace) {
  std::string key = label + "|" + options.output_dir.string() + "|" +
                    workspace.options().cache_root.string() + "|" + options.experiments_dir.string();
  for (const auto& d : options.datasets) key += "|" + d;
  if (!options.overrides.empty()) key += "|" + to_json(options.overrides).dump();
  return key;
}

}  // namespace

bool ran_in_this_process(const std::string& label, const RunOptions& options, const Workspace& workspace) {
  RunOptions own = options;
  own.config.reset();
  return dependency_memo().count(memo_key(label, own, workspace)) > 0;
}

nlohmann::json library_log_since(const std::vector<LibraryLogEntry>& before) {
  std::map<std::tuple<std::string, std::string, std::string>, long> earlier;
  for (const LibraryLogEntry& e : before) earlier[{e.severity, e.where, e.message}] = e.count;
  nlohmann::json messages = nlohmann::json::array();
  long warnings = 0, errors = 0;
  for (const LibraryLogEntry& e : library_log()) {
    const auto it = earlier.find({e.severity, e.where, e.message});
    const long count = e.count - (it == earlier.end() ? 0 : it->second);
    if (count <= 0) continue;
    (e.severity == "WARNING" ? warnings : errors) += count;
    messages.push_back(
        {{"severity", e.severity}, {"where", e.where}, {"message", e.message}, {"count", count}});
  }
  return {{"warnings", warnings}, {"errors", errors}, {"messages", messages}};
}

namespace {

std::vector<std::string>& column_failures() {
  static std::vector<std::string> failures;
  return failures;
}

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Whether `name` occurs in `text` as a whole word ("faust_reg" does not occur in "synth_faust_reg").
bool mentions(const std::string& text, const std::string& name) {
  for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
    const bool starts = at == 0 || !is_name_char(text[at - 1]);
    const bool ends = at + name.size() == text.size() || !is_name_char(text[at + name.size()]);
    if (starts && ends) return true;
  }
  return false;
}

// The one dataset column an error belongs to: the only column whose name or folder the message
// names. Config errors, unknown names, a missing --datasets dataset, a full disk and programming
// errors belong to the run.
std::optional<std::string> failing_column(const std::exception& error,
                                          const std::vector<ExperimentContext::OpenedColumn>& columns) {
  if (dynamic_cast<const ConfigError*>(&error) || dynamic_cast<const UnknownNameError*>(&error) ||
      dynamic_cast<const StorageError*>(&error) || dynamic_cast<const RequestedDatasetError*>(&error))
    return std::nullopt;
  if (dynamic_cast<const std::logic_error*>(&error) && !dynamic_cast<const InvalidInputError*>(&error))
    return std::nullopt;
  const std::string message = error.what();
  std::set<std::string> named;
  for (const auto& column : columns)
    if (mentions(message, column.name) ||
        (!column.folder.empty() && message.find(column.folder.string() + "/") != std::string::npos))
      named.insert(column.name);
  if (named.size() != 1) return std::nullopt;
  return *named.begin();
}

// A failure reason short enough for a table cell: file paths become file names, the parenthesised
// detail and anything past ~80 characters are dropped (the record and the .tex header keep it all).
std::string cell_reason(const ExperimentContext::ColumnFailure& failure) {
  const std::string& reason = failure.reason;
  std::string text;
  std::size_t at = 0;
  while (at < reason.size()) {
    if (reason[at] == '/' && (at == 0 || reason[at - 1] == ' ')) {
      std::size_t stop = reason.find_first_of(" :,;()", at);
      if (stop == std::string::npos) stop = reason.size();
      text += std::filesystem::path(reason.substr(at, stop - at)).filename().string();
      at = stop;
    } else {
      text += reason[at++];
    }
  }
  if (const auto paren = text.find(" ("); paren != std::string::npos) text.resize(paren);
  constexpr std::size_t kMaximum = 80;
  if (text.size() > kMaximum) {
    const auto cut = text.find_last_of(" :;,", kMaximum);
    text = text.substr(0, cut == std::string::npos || cut < kMaximum / 2 ? kMaximum : cut) + " ...";
  }
  return (failure.not_applicable ? "n/a: " : "failed: ") + text;
}

bool is_not_available(const Cell& cell) {
  if (cell.parts.empty()) return false;
  for (const CellValue& part : cell.parts)
    if (part.value || part.text != "n/a") return false;
  return true;
}

// The "n/a" cells of a failed column get the reason: cells of the rows ranked with the column
// (rank_group is its role or dataset name) and of the table columns headed by its display name.
void mark_failed_cells(Table& table, const ExperimentContext::OpenedColumn& column, const std::string& text) {
  std::vector<bool> headed(table.columns.size(), false);
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const std::string& prefix = table.columns[c].prefix;
    headed[c] =
        !column.display.empty() && (prefix == column.display || prefix.rfind(column.display + " ", 0) == 0);
  }
  for (Row& row : table.rows) {
    const bool ranked_with =
        !row.rank_group.empty() && (row.rank_group == column.role || row.rank_group == column.name);
    for (std::size_t c = 0; c < row.cells.size(); ++c)
      if ((ranked_with || (c < headed.size() && headed[c])) && is_not_available(row.cells[c]))
        row.cells[c] = Cell::text(text);
  }
}

}  // namespace

std::vector<std::string> column_failures_in_this_process() { return column_failures(); }

RunResult run_experiment(const std::string& label, const RunOptions& options, Workspace& workspace) {
  const CatalogueEntry& entry = catalogue_entry(label);
  const Experiment* experiment = find_experiment(label);
  if (!experiment)
    throw UnknownNameError(entry.kind + " " + label +
                           " has no experiment module yet (`paper_repro list` shows the status)");
  const auto start = std::chrono::steady_clock::now();
  const std::string module = module_name(label);
  const std::filesystem::path config_path =
      options.config ? *options.config : options.experiments_dir / (module + ".yaml");
  if (!std::filesystem::exists(config_path))
    throw InvalidInputError(config_path.string() + ": experiment config not found");
  const std::string config_text = read_file(config_path);
  std::vector<ConfigOverride> descriptor_overrides;
  for (const ConfigOverride& o : options.overrides)
    if (o.file == ConfigOverride::File::descriptors) descriptor_overrides.push_back(o);
  // The hash names what ran: the file, and the replaced keys if any.
  const std::string config_hash =
      options.overrides.empty()
          ? sha256_hex(config_text)
          : sha256_hex(config_text + "\n# overrides " + to_json(options.overrides).dump());
  const auto cache_before = workspace.cache().stats();
  const std::vector<LibraryLogEntry> library_log_before = library_log();
  log_info("[" + label + "] running " + module + " with " + config_path.string());

  // Each attempt starts from a fresh record; an attempt that fails in one column is repeated with
  // that column failed, until the experiment finishes or the error is not a column's.
  std::map<std::string, ExperimentContext::ColumnFailure> failed;
  std::vector<ExperimentContext::OpenedColumn> opened;
  std::unique_ptr<RunRecord> record;
  ExperimentOutput output;
  while (true) {
    record = std::make_unique<RunRecord>(label, entry.kind);
    RunRecord& attempt_record = *record;
    ExperimentContext context{
        label,
        workspace,
        attempt_record,
        ConfigNode::parse(config_text, config_path.string(), options.overrides, ConfigOverride::File::table),
        config_path,
        options.experiments_dir,
        options.datasets,
        options.output_dir / "figures",
        {},
        descriptor_overrides,
        failed,
        {}};
    context.dependency_values = [&](const std::string& dependency) -> nlohmann::json {
      if (dependency == label) throw std::logic_error(label + " depends on itself");
      RunOptions dependency_options = options;
      dependency_options.config.reset();  // the dependency's own YAML
      dependency_options.overrides = descriptor_overrides;
      const std::string key = memo_key(dependency, dependency_options, workspace);
      auto found = dependency_memo().find(key);
      if (found == dependency_memo().end()) {
        const RunResult run = run_experiment(dependency, dependency_options, workspace);
        const nlohmann::json dependency_record = nlohmann::json::parse(read_file(run.json));
        found = dependency_memo().emplace(key, dependency_record).first;
      }
      workspace.set_record(&attempt_record);  // the dependency's run pointed the workspace at its own record
      attempt_record.at("dependencies")[dependency] = {
          {"record", found->second.value("outputs", nlohmann::json::object())},
          {"config_sha256", found->second.value("config_sha256", "")}};
      return found->second.at("values");
    };
    attempt_record.set("config_path", config_path.string());
    attempt_record.set("config_sha256", config_hash);
    attempt_record.set("dataset_override", options.datasets);
    if (!options.overrides.empty()) attempt_record.set("overrides", to_json(options.overrides));
    // What verify compares (src/repro/verify.h): the published values, the dataset each was planted
    // on (a config copy made by a test or a user), and the tolerance per value kind.
    attempt_record.set("published", context.config.has("published") ? context.config["published"].to_json()
                                                                    : nlohmann::json::object());
    if (context.config.has("published_on"))
      attempt_record.set("published_on", context.config["published_on"].to_json());
    context.config.allow({"published_on", "tolerances"});
    attempt_record.set("tolerances", resolve_tolerances(options.experiments_dir, context.config));
    // verify's accepted |reproduced − published| for this table (absent for runtime tables).
    if (context.config.has("tolerance"))
      attempt_record.set("tolerance", context.config["tolerance"].as_double());
    workspace.set_record(&attempt_record);
    try {
      output = experiment->run(context);
      workspace.set_record(nullptr);
      failed = context.failed_columns;
      opened = context.opened_columns;
      break;
    } catch (const std::exception& error) {
      workspace.set_record(nullptr);
      failed = context.failed_columns;
      const std::optional<std::string> column = failing_column(error, context.opened_columns);
      const bool not_applicable = dynamic_cast<const NotApplicableError*>(&error) != nullptr;
      std::size_t others = 0;  // columns that could still be computed without this one
      for (const auto& c : context.opened_columns)
        others += !c.folder.empty() && failed.count(c.name) == 0 && (!column || c.name != *column);
      // A shard's failures on stand-in data are the final run's business (paper_repro/commands.cpp).
      if (!column || failed.count(*column) > 0 || (others == 0 && !not_applicable) || workspace.sharded())
        throw;
      failed[*column] = {error.what(), not_applicable};
      log_info("[" + label + "] column " + *column + (not_applicable ? " is not applicable (" : " failed (") +
               error.what() + "); running the other columns again");
    } catch (...) {
      workspace.set_record(nullptr);
      throw;
    }
  }

  // No column left to show: the table would say nothing, so its (first) failure is the error.
  std::size_t computed = 0;
  const ExperimentContext::ColumnFailure* first_failure = nullptr;
  for (const auto& c : opened) computed += !c.folder.empty() && failed.count(c.name) == 0;
  for (const auto& [name, failure] : failed)
    if (!failure.not_applicable && !first_failure) first_failure = &failure;
  if (first_failure && computed == 0) throw DatasetError(first_failure->reason);

  RunResult result;
  result.label = label;
  result.files = output.files;
  nlohmann::json failed_record = nlohmann::json::array(), not_applicable_record = nlohmann::json::array();
  for (const auto& column : opened) {
    const auto found = failed.find(column.name);
    if (found == failed.end()) continue;
    const ExperimentContext::ColumnFailure& failure = found->second;
    const nlohmann::json entry = {{"role", column.role}, {"name", column.name}, {"reason", failure.reason}};
    if (failure.not_applicable) {
      not_applicable_record.push_back(entry);
    } else {
      log_error(label + ": column " + column.role + " (" + column.name + ") failed: " + failure.reason +
                "; the table was written with its other columns");
      result.failed_columns.push_back(column.name + ": " + failure.reason);
      column_failures().push_back(label + ": " + column.name + ": " + failure.reason);
      failed_record.push_back(entry);
    }
    // The .tex header already says "<name>: not available, column left empty: <reason>".
    if (output.table) mark_failed_cells(*output.table, column, cell_reason(failure));
  }
  if (!failed_record.empty()) record->set("failed_columns", failed_record);
  if (!not_applicable_record.empty()) record->set("not_applicable_columns", not_applicable_record);

  const std::string folder = entry.kind == "table" ? "tables" : "figures";
  const std::filesystem::path base = options.output_dir / folder / module;
  result.json = base.string() + ".json";
  if (output.table) {
    TexHeader header = make_tex_header(config_path.filename().string(), config_hash);
    for (const ConfigOverride& o : options.overrides) header.lines.push_back("override: " + o.text());
    header.lines.insert(header.lines.end(), output.header_lines.begin(), output.header_lines.end());
    result.tex = base.string() + ".tex";
    write_file_atomic(result.tex, render_latex(*output.table, header));
    if (!is_quiet()) std::fprintf(stderr, "%s", render_text(*output.table).c_str());
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record->set("values", output.values);
  record->set("outputs", {{"tex", result.tex.string()}, {"files", [&] {
                                                           std::vector<std::string> files;
                                                           for (const auto& f : result.files)
                                                             files.push_back(f.string());
                                                           return files;
                                                         }()}});
  record->set("header_lines", output.header_lines);
  record->set("wall_seconds", result.seconds);
  nlohmann::json cache_stats = nlohmann::json::object();
  for (const auto& [stage, s] : workspace.cache().stats()) {
    CacheStageStats before;  // this run's share only (paper_repro all shares one workspace)
    if (auto it = cache_before.find(stage); it != cache_before.end()) before = it->second;
    cache_stats[stage] = {{"hits", s.hits - before.hits},
                          {"misses", s.misses - before.misses},
                          {"corrupt", s.corrupt - before.corrupt},
                          {"computed", s.computed - before.computed},
                          {"compute_seconds", s.compute_seconds - before.compute_seconds}};
  }
  record->set("cache", cache_stats);
  record->set("library_log", library_log_since(library_log_before));
  write_file_atomic(result.json, record->dump());
  if (!options.config)
    dependency_memo()[memo_key(label, options, workspace)] = nlohmann::json::parse(record->dump());
  return result;
}

}  // namespace pr
