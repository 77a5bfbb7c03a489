#include "commands.h"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <optional>

#include "repro/build_info.h"
#include "core/errors.h"
#include "core/log.h"
#include "data/prepare.h"
#include "data/synthetic.h"
#include "repro/cache.h"
#include "repro/record.h"
#include "repro/registry.h"
#include "repro/verify.h"
#include "core/fs.h"

namespace pr::cli {
namespace {

}  // namespace

SyntheticOptions synthetic_preset(const std::string& size) {
  SyntheticOptions options;
  if (size == "small") {
    // A few shapes per class, for end-to-end tests that must take seconds.
    options.faust_subjects = 3;
    options.faust_poses = 3;
    options.tosca_shapes = 18;
  }
  return options;
}

namespace {

RunOptions run_options(const GlobalOptions& global) {
  RunOptions options;
  options.workspace.synthetic = synthetic_preset(global.synthetic_size);
  options.workspace.data_root = global.data_root;
  options.workspace.cache_root = global.cache_dir;
  options.workspace.use_cache = !global.no_cache;
  options.output_dir = global.output_dir;
  options.experiments_dir = default_experiments_dir();
  return options;
}

void print_result(const RunResult& result) {
  if (!result.tex.empty()) std::cout << result.label << ": table  " << result.tex.string() << "\n";
  for (const auto& file : result.files) std::cout << result.label << ": file   " << file.string() << "\n";
  std::cout << result.label << ": record " << result.json.string() << fmt::format("  ({:.1f} s)\n", result.seconds);
}

}  // namespace

int list_command() {
  int tables = 0, figures = 0, done = 0, extra = 0;
  for (const auto& entry : paper_catalogue()) {
    const bool implemented = is_implemented(entry.label);
    if (!entry.in_paper) {
      ++extra;
    } else {
      (entry.kind == "table" ? tables : figures)++;
      done += implemented;
    }
    std::cout << fmt::format("{:<32} {:<7} {:<16} {}\n", entry.label, entry.kind,
                             implemented ? "implemented" : "not yet", entry.title);
  }
  std::cout << fmt::format("{} tables, {} figures; {} implemented, {} not yet; plus {} project table(s) not in the paper\n",
                           tables, figures, done, tables + figures - done, extra);
  return 0;
}

int run_labels(const std::vector<std::string>& labels, const GlobalOptions& global,
               const std::vector<std::string>& datasets, const std::string& config) {
  RunOptions options = run_options(global);
  options.datasets = datasets;
  if (!config.empty()) options.config = config;
  Workspace workspace(options.workspace);
  for (const auto& label : labels) print_result(run_experiment(label, options, workspace));
  return 0;
}

int run_all(const GlobalOptions& global, const std::vector<std::string>& datasets) {
  RunOptions options = run_options(global);
  options.datasets = datasets;
  Workspace workspace(options.workspace);
  int failures = 0, ran = 0;
  for (const auto& entry : paper_catalogue()) {
    if (!is_implemented(entry.label)) {
      log_info("[all] skipping " + entry.label + " (no experiment module yet)");
      continue;
    }
    if (ran_in_this_process(entry.label, options, workspace)) {
      log_info("[all] " + entry.label + " already ran as a dependency of another table");
      ++ran;
      continue;
    }
    try {
      print_result(run_experiment(entry.label, options, workspace));
      ++ran;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "paper_repro: error: %s: %s\n", entry.label.c_str(), e.what());
      ++failures;
    }
  }
  std::cout << fmt::format("all: {} ran, {} failed\n", ran, failures);
  return failures == 0 ? 0 : 1;
}

int verify_command(const GlobalOptions& global, const VerifyOptions& verify) {
  RunOptions options = run_options(global);
  options.datasets = verify.datasets;
  std::vector<std::string> labels = verify.labels;
  if (labels.empty())
    for (const auto& entry : paper_catalogue())
      if (is_implemented(entry.label)) labels.push_back(entry.label);
  std::optional<Workspace> workspace;  // opened only if something has to run
  VerifyReport report;
  for (const auto& label : labels) {
    const CatalogueEntry& entry = catalogue_entry(label);
    const std::filesystem::path json =
        options.output_dir / (entry.kind == "table" ? "tables" : "figures") / (module_name(label) + ".json");
    const bool have = std::filesystem::exists(json);
    if (!verify.no_run && is_implemented(label) && (verify.rerun || !have)) {
      if (!workspace) workspace.emplace(options.workspace);
      if (!ran_in_this_process(label, options, *workspace)) run_experiment(label, options, *workspace);
    }
    if (!std::filesystem::exists(json)) {
      report.missing_records.push_back(label);
      continue;
    }
    nlohmann::json record;
    try {
      record = nlohmann::json::parse(read_file(json));
    } catch (const nlohmann::json::exception& e) {
      throw InvalidInputError(json.string() + ": not a valid run record (" + e.what() + ")");
    }
    verify_record(record, report);
  }
  // Name the convention that comes nearest a failed fair-protocol cell, if tab:conventions ran.
  const std::filesystem::path conventions = options.output_dir / "tables" / (module_name("tab:conventions") + ".json");
  if (std::filesystem::exists(conventions)) annotate_nearest_conventions(report, nlohmann::json::parse(read_file(conventions)));
  std::cout << render_verify_text(report);
  if (!verify.markdown.empty()) {
    write_file_atomic(verify.markdown, render_verify_markdown(report));
    std::cout << "verify: markdown " << verify.markdown << "\n";
  }
  return verify.strict && !report.passed() ? 1 : 0;
}

int data_prepare(const GlobalOptions& global, const std::string& name, const std::string& raw, bool overwrite) {
  PrepareOptions options;
  options.data_root = global.data_root;
  options.overwrite = overwrite;
  std::string key = name;  // faust-reg and faust_reg, tosca-r and tosca_r, … name the same dataset
  for (char& c : key)
    if (c == '-') c = '_';
  std::filesystem::path manifest;
  if (key == "faust_reg") manifest = prepare_faust_reg(raw, options);
  else if (key == "tosca") manifest = prepare_tosca(raw, options);
  else if (key == "kids") manifest = prepare_kids(raw, options);
  else if (key == "shrec20b") manifest = prepare_shrec20b(raw, options);
  else if (key == "scape") manifest = prepare_scape(raw, options);
  else if (key == "faust_r" || key == "scape_r" || key == "tosca_r") manifest = prepare_remeshed(key, raw, options);
  else
    throw UnknownNameError("unknown dataset '" + name +
                           "' for `data prepare` (supported: faust-reg, tosca, kids, shrec20b, scape, faust_r, "
                           "scape_r, tosca_r; any folder of meshes: `data import`)");
  std::cout << "prepared " << name << ": " << manifest.string() << "\n";
  return 0;
}

int data_import(const GlobalOptions& global, const std::string& name, const std::string& dir,
                const std::string& regex, bool overwrite) {
  PrepareOptions options;
  options.data_root = global.data_root;
  options.overwrite = overwrite;
  const auto manifest = import_dataset(name, dir, regex, options);
  std::cout << "imported " << name << ": " << manifest.string() << "\n";
  return 0;
}

int data_status(const GlobalOptions& global) {
  std::cout << "data root: " << global.data_root.string() << "\n";
  for (const auto& status : dataset_status(global.data_root)) {
    const char* state = status.state == DatasetState::prepared ? "prepared"
                        : status.state == DatasetState::raw_present ? "raw present" : "missing";
    std::cout << fmt::format("{:<10} {:<12} {:>4} shapes  {}\n", status.name, state, status.shapes,
                             status.state == DatasetState::prepared ? status.where.string() : status.download_hint);
  }
  std::cout << "built-in: synth_faust_reg, synth_tosca (generated on first use into the cache)\n";
  return 0;
}

int cache_command(const GlobalOptions& global, const std::string& action) {
  Cache cache(global.cache_dir / "entries");
  if (action == "clear") {
    cache.clear();
    std::cout << "cleared " << (global.cache_dir / "entries").string() << "\n";
    return 0;
  }
  if (action == "verify") {
    std::vector<std::string> corrupt;
    const std::size_t ok = cache.verify_all(&corrupt);
    for (const auto& path : corrupt) std::cout << "corrupt: " << path << "\n";
    const std::size_t orphans = cache.remove_orphaned_temporaries();
    std::cout << ok << " entries ok, " << corrupt.size() << " corrupt, " << orphans
              << " temporary files of interrupted runs removed\n";
    return corrupt.empty() ? 0 : 1;
  }
  std::cout << "cache: " << cache.root().string() << "\n";
  for (const auto& usage : cache.usage())
    std::cout << fmt::format("{:<24} {:>7} entries {:>10.1f} MiB\n", usage.stage, usage.entries,
                             static_cast<double>(usage.bytes) / (1024.0 * 1024.0));
  return 0;
}

int cite_command() {
  const std::filesystem::path path = std::filesystem::path(build_info::kSourceDir) / "CITATION.cff";
  if (!std::filesystem::exists(path)) throw DatasetError(path.string() + ": CITATION.cff not found");
  const YAML::Node cff = YAML::LoadFile(path.string());
  auto authors = [](const YAML::Node& list) {
    std::string out;
    for (const auto& a : list) {
      if (!out.empty()) out += " and ";
      if (a["family-names"]) out += a["family-names"].as<std::string>() + ", " + a["given-names"].as<std::string>("");
      else if (a["name"]) out += "{" + a["name"].as<std::string>() + "}";
    }
    return out;
  };
  std::cout << "@software{paper_repro,\n"
            << "  title = {" << cff["title"].as<std::string>() << "},\n"
            << "  author = {" << authors(cff["authors"]) << "},\n"
            << "  version = {" << cff["version"].as<std::string>() << "},\n";
  if (cff["date-released"]) std::cout << "  date = {" << cff["date-released"].as<std::string>() << "},\n";
  if (cff["doi"]) std::cout << "  doi = {" << cff["doi"].as<std::string>() << "},\n";
  std::cout << "}\n";
  if (const YAML::Node paper = cff["preferred-citation"]) {
    std::cout << "\n@misc{du2026dgm,\n"
              << "  title = {" << paper["title"].as<std::string>() << "},\n"
              << "  author = {" << authors(paper["authors"]) << "},\n";
    if (paper["year"]) std::cout << "  year = {" << paper["year"].as<std::string>() << "},\n";
    if (paper["month"]) std::cout << "  month = {" << paper["month"].as<std::string>() << "},\n";
    if (paper["doi"]) std::cout << "  doi = {" << paper["doi"].as<std::string>() << "},\n";
    std::cout << "}\n";
  }
  return 0;
}

}  // namespace pr::cli
