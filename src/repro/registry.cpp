#include "repro/registry.h"

#include <chrono>
#include <cstdlib>
#include <map>
#include <tuple>

#include "repro/build_info.h"
#include "core/errors.h"
#include "core/fs.h"
#include "core/library_log.h"
#include "core/log.h"
#include "core/sha256.h"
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
      {"tab:extended-baselines", "table", "extended VLAD-cosine baselines (GMSD, heat-kernel approximations)"},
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
      {"tab:conventions", "table", "open conventions of the text and their mAP effect (not in the paper)", false},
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
  std::string message = "unknown " + (kind.empty() ? std::string("table or figure") : kind) + " label '" + label + "'";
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
  std::string key = label + "|" + options.output_dir.string() + "|" + workspace.options().cache_root.string() + "|" +
                    options.experiments_dir.string();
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

RunResult run_experiment(const std::string& label, const RunOptions& options, Workspace& workspace) {
  const CatalogueEntry& entry = catalogue_entry(label);
  const Experiment* experiment = find_experiment(label);
  if (!experiment)
    throw UnknownNameError(entry.kind + " " + label + " has no experiment module yet (`paper_repro list` shows the status)");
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
      options.overrides.empty() ? sha256_hex(config_text)
                                : sha256_hex(config_text + "\n# overrides " + to_json(options.overrides).dump());

  RunRecord record(label, entry.kind);
  ExperimentContext context{label,
                            workspace,
                            record,
                            ConfigNode::parse(config_text, config_path.string(), options.overrides,
                                              ConfigOverride::File::table),
                            config_path,
                            options.experiments_dir,
                            options.datasets,
                            options.output_dir / "figures",
                            {},
                            descriptor_overrides};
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
    workspace.set_record(&record);  // the dependency's run pointed the workspace at its own record
    record.at("dependencies")[dependency] = {{"record", found->second.value("outputs", nlohmann::json::object())},
                                             {"config_sha256", found->second.value("config_sha256", "")}};
    return found->second.at("values");
  };
  record.set("config_path", config_path.string());
  record.set("config_sha256", config_hash);
  record.set("dataset_override", options.datasets);
  if (!options.overrides.empty()) record.set("overrides", to_json(options.overrides));
  // What verify compares (src/repro/verify.h): the published values, the dataset each was planted on
  // (a config copy made by a test or a user), and the tolerance per value kind.
  record.set("published", context.config.has("published") ? context.config["published"].to_json()
                                                          : nlohmann::json::object());
  if (context.config.has("published_on")) record.set("published_on", context.config["published_on"].to_json());
  context.config.allow({"published_on", "tolerances"});
  record.set("tolerances", resolve_tolerances(options.experiments_dir, context.config));
  // verify's accepted |reproduced − published| for this table (absent for runtime tables).
  if (context.config.has("tolerance")) record.set("tolerance", context.config["tolerance"].as_double());
  log_info("[" + label + "] running " + module + " with " + config_path.string());

  const auto cache_before = workspace.cache().stats();
  const std::vector<LibraryLogEntry> library_log_before = library_log();
  workspace.set_record(&record);
  ExperimentOutput output;
  try {
    output = experiment->run(context);
  } catch (...) {
    workspace.set_record(nullptr);
    throw;
  }
  workspace.set_record(nullptr);

  RunResult result;
  result.label = label;
  result.files = output.files;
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
  record.set("values", output.values);
  record.set("outputs", {{"tex", result.tex.string()}, {"files", [&] {
                           std::vector<std::string> files;
                           for (const auto& f : result.files) files.push_back(f.string());
                           return files;
                         }()}});
  record.set("header_lines", output.header_lines);
  record.set("wall_seconds", result.seconds);
  nlohmann::json cache_stats = nlohmann::json::object();
  for (const auto& [stage, s] : workspace.cache().stats()) {
    CacheStageStats before;  // this run's share only (paper_repro all shares one workspace)
    if (auto it = cache_before.find(stage); it != cache_before.end()) before = it->second;
    cache_stats[stage] = {{"hits", s.hits - before.hits}, {"misses", s.misses - before.misses},
                          {"corrupt", s.corrupt - before.corrupt}, {"computed", s.computed - before.computed},
                          {"compute_seconds", s.compute_seconds - before.compute_seconds}};
  }
  record.set("cache", cache_stats);
  record.set("library_log", library_log_since(library_log_before));
  write_file_atomic(result.json, record.dump());
  if (!options.config) dependency_memo()[memo_key(label, options, workspace)] = nlohmann::json::parse(record.dump());
  return result;
}

}  // namespace pr
