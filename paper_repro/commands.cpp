#include "commands.h"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <sys/wait.h>
#include <unistd.h>

#include <charconv>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"
#include "data/prepare.h"
#include "data/synthetic.h"
#include "repro/build_info.h"
#include "repro/cache.h"
#include "repro/paper.h"
#include "repro/record.h"
#include "repro/registry.h"
#include "repro/stages.h"
#include "repro/verify.h"

namespace pr::cli {
namespace {}  // namespace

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

RunOptions run_options(const GlobalOptions& global) {
  RunOptions options;
  options.workspace.synthetic = synthetic_preset(global.synthetic_size);
  options.workspace.data_root = global.data_root;
  options.workspace.cache_root = global.cache_dir;
  options.workspace.use_cache = !global.no_cache;
  options.workspace.retime = global.retime;
  options.output_dir = global.output_dir;
  options.experiments_dir = default_experiments_dir();
  options.workspace.shard_index = global.shard_index;
  options.workspace.shard_count = global.shard_count;
  options.workspace.skip_bad = global.skip_bad;
  // A shard's tables may rest on stand-in descriptors: they go to a private folder, removed after.
  if (global.shard_count > 1)
    options.output_dir = global.cache_dir / "shard-outputs" /
                         fmt::format("shard-{}-of-{}.{}", global.shard_index, global.shard_count, ::getpid());
  return options;
}

namespace {

// Runs one label in a shard: an experiment that fails on stand-in data only ends this shard's part
// of it (the final run computes whatever is missing); a bad config still fails the run.
void run_in_shard(const std::string& label, const RunOptions& options, Workspace& workspace) {
  try {
    run_experiment(label, options, workspace);
  } catch (const InvalidInputError&) {
    throw;
  } catch (const StorageError&) {
    throw;
  } catch (const std::exception& e) {
    log_info("[shard] " + label + " stopped early on stand-in data (" + e.what() +
             "); the final run computes the rest");
  }
}

int finish_shard(const GlobalOptions& global, const RunOptions& options, Workspace& workspace) {
  std::error_code ignored;
  std::filesystem::remove_all(options.output_dir, ignored);
  int written = 0;
  for (const auto& [stage, stats] : workspace.cache().stats())
    if (is_descriptor_stage(stage)) written += stats.computed;
  std::cout << fmt::format(
      "shard {}/{}: done, {} descriptor entries computed into {}; run without --shard to "
      "assemble the tables\n",
      global.shard_index, global.shard_count, written, (global.cache_dir / "entries").string());
  return 0;
}

void print_result(const RunResult& result) {
  if (!result.tex.empty()) std::cout << result.label << ": table  " << result.tex.string() << "\n";
  for (const auto& file : result.files) std::cout << result.label << ": file   " << file.string() << "\n";
  std::cout << result.label << ": record " << result.json.string()
            << fmt::format("  ({:.1f} s)\n", result.seconds);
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
  std::cout << fmt::format(
      "{} tables, {} figures; {} implemented, {} not yet; plus {} project table(s) not in the paper\n",
      tables, figures, done, tables + figures - done, extra);
  return 0;
}

int run_labels(const std::vector<std::string>& labels, const GlobalOptions& global,
               const std::vector<std::string>& datasets, const std::string& config,
               const std::vector<std::string>& overrides) {
  RunOptions options = run_options(global);
  options.datasets = datasets;
  if (!config.empty()) options.config = config;
  for (const std::string& text : overrides) options.overrides.push_back(parse_config_override(text));
  Workspace workspace(options.workspace);
  if (workspace.sharded()) {
    for (const auto& label : labels) run_in_shard(label, options, workspace);
    return finish_shard(global, options, workspace);
  }
  for (const auto& label : labels) print_result(run_experiment(label, options, workspace));
  // A table written with a failed column is still a failed command.
  return column_failures_in_this_process().empty() ? 0 : 1;
}

int run_all(const GlobalOptions& global, const std::vector<std::string>& datasets) {
  RunOptions options = run_options(global);
  options.datasets = datasets;
  Workspace workspace(options.workspace);
  // A named dataset that is missing would fail every table: say it once, before any work.
  for (const std::string& entry : datasets) {
    const std::string name = entry.substr(entry.find('=') == std::string::npos ? 0 : entry.find('=') + 1);
    if (const std::string reason = workspace.unavailable_reason(name); !reason.empty())
      throw DatasetError("--datasets " + name + ": " + reason);
  }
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
    if (workspace.sharded()) {
      run_in_shard(entry.label, options, workspace);
      continue;
    }
    try {
      print_result(run_experiment(entry.label, options, workspace));
      ++ran;
    } catch (const StorageError&) {
      throw;  // a full disk fails every later table too: one error line, not one per table
    } catch (const std::exception& e) {
      std::fprintf(stderr, "paper_repro: error: %s: %s\n", entry.label.c_str(), e.what());
      ++failures;
    }
  }
  if (workspace.sharded()) return finish_shard(global, options, workspace);
  const std::size_t failed_columns = column_failures_in_this_process().size();
  std::cout << fmt::format("all: {} ran, {} failed", ran, failures);
  if (failed_columns > 0) std::cout << fmt::format(", {} failed column(s) in written tables", failed_columns);
  std::cout << "\n";
  return failures == 0 && failed_columns == 0 ? 0 : 1;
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
  const std::filesystem::path conventions =
      options.output_dir / "tables" / (module_name("tab:conventions") + ".json");
  if (std::filesystem::exists(conventions))
    annotate_nearest_conventions(report, nlohmann::json::parse(read_file(conventions)));
  // And, if `paper_repro explain` ran, its verdict per cell: reproduced / explained by / unexplained.
  const std::filesystem::path explained = options.output_dir / "tables" / "tab_explain.json";
  if (std::filesystem::exists(explained))
    annotate_explanations(report, nlohmann::json::parse(read_file(explained)));
  std::cout << render_verify_text(report);
  if (!verify.markdown.empty()) {
    write_file_atomic(verify.markdown, render_verify_markdown(report));
    std::cout << "verify: markdown " << verify.markdown << "\n";
  }
  if (!verify.markdown_summary.empty()) {
    write_file_atomic(verify.markdown_summary, render_verify_markdown(report, false));
    std::cout << "verify: markdown summary " << verify.markdown_summary << "\n";
  }
  return verify.strict && !report.passed() ? 1 : 0;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  int index = -1, count = 0;
  if (slash != std::string::npos) {
    const auto [end_i, error_i] = std::from_chars(text.data(), text.data() + slash, index);
    const auto [end_n, error_n] = std::from_chars(text.data() + slash + 1, text.data() + text.size(), count);
    if (error_i != std::errc() || error_n != std::errc() || end_i != text.data() + slash ||
        end_n != text.data() + text.size())
      index = -1;
  }
  if (index < 0 || count < 1 || index >= count)
    throw InvalidInputError("--shard '" + text + "': expected i/n with 0 <= i < n (e.g. 0/4 .. 3/4)");
  return {index, count};
}

namespace {

std::filesystem::path default_paper_path() {
  if (const char* env = std::getenv("PAPER_REPRO_PAPER"); env && *env) return env;
  return std::filesystem::path(build_info::kSourceDir) / "paper" / "paper.tex";
}

bool have_program(const std::string& name) {
  return std::system(("command -v " + name + " > /dev/null 2>&1").c_str()) == 0;
}

// The "! ..." error lines of a LaTeX log (what a user needs to see first), at most `limit`.
std::string latex_errors(const std::filesystem::path& log, int limit) {
  std::ifstream in(log);
  std::string line, errors;
  int found = 0;
  while (found < limit && std::getline(in, line))
    if (line.rfind("! ", 0) == 0 || line.find(".tex:") != std::string::npos) {
      errors += "  " + line + "\n";
      ++found;
    }
  return errors;
}

}  // namespace

int paper_command(const GlobalOptions& global, const PaperOptions& paper) {
  namespace fs = std::filesystem;
  const fs::path source = paper.paper.empty() ? default_paper_path() : paper.paper;
  if (!fs::exists(source))
    throw InvalidInputError(source.string() + ": paper source not found (--paper FILE)");
  RunOptions options = run_options(global);
  options.datasets = paper.datasets;
  const fs::path out_dir = options.output_dir;
  auto output_of = [&](const std::string& label, const std::string& kind) {
    return out_dir / (kind == "table" ? "tables" : "figures") /
           (module_name(label) + (kind == "table" ? ".tex" : ".pdf"));
  };
  // Regenerate what is missing first (unless --no-run), in catalogue order, as `all` would.
  if (!paper.no_run) {
    std::optional<Workspace> workspace;
    for (const auto& entry : paper_catalogue()) {
      if (!entry.in_paper || !is_implemented(entry.label) || fs::exists(output_of(entry.label, entry.kind)))
        continue;
      if (!workspace) workspace.emplace(options.workspace);
      if (!ran_in_this_process(entry.label, options, *workspace))
        print_result(run_experiment(entry.label, options, *workspace));
    }
  }
  const PaperAssembly assembly = assemble_paper(
      read_file(source), source.string(), [&](const std::string& label, const std::string& kind) {
        std::optional<std::string> file;
        if (fs::exists(output_of(label, kind)))
          file =
              (fs::path("..") / (kind == "table" ? "tables" : "figures") / output_of(label, kind).filename())
                  .string();
        return file;
      });
  const fs::path paper_dir = out_dir / "paper";
  const fs::path assembled = paper_dir / "paper.tex";
  write_file_atomic(assembled, "% Assembled by paper_repro " + std::string(build_info::kVersion) + " from " +
                                   source.filename().string() + ": " +
                                   std::to_string(assembly.replaced.size()) +
                                   " tables/figures regenerated, " + std::to_string(assembly.kept.size()) +
                                   " as published.\n" + assembly.tex);
  std::cout << fmt::format("paper: {} ({} regenerated, {} as published", assembled.string(),
                           assembly.replaced.size(), assembly.kept.size());
  if (!assembly.kept.empty()) {
    std::string kept;
    for (const auto& label : assembly.kept) kept += (kept.empty() ? ": " : ", ") + label;
    std::cout << kept;
  }
  std::cout << ")\n";
  if (paper.no_compile) return 0;
  if (!have_program("latexmk"))
    throw InvalidInputError(
        "latexmk not found: install it with scripts/setup-debian.sh (latexmk, texlive-latex-recommended, "
        "texlive-latex-extra) or use the Docker image, or pass --no-compile");
  // The paper's bibliography is not part of its .tex: .bib files beside the source are used when
  // present, otherwise BibTeX is skipped and citations print as [?].
  bool have_bib = false;
  for (const auto& entry :
       fs::directory_iterator(source.parent_path().empty() ? fs::path(".") : source.parent_path()))
    if (entry.path().extension() == ".bib") {
      fs::copy_file(entry.path(), paper_dir / entry.path().filename(), fs::copy_options::overwrite_existing);
      have_bib = true;
    }
  if (!have_bib) {
    // An empty bibliography stands in, so latexmk does not keep asking for BibTeX's output.
    log_warning("paper: no .bib file beside " + source.string() + ": BibTeX skipped, citations print as [?]");
    write_file_atomic(paper_dir / "paper.bbl", "\\begin{thebibliography}{0}\n\\end{thebibliography}\n");
  }
  const fs::path log = paper_dir / "latexmk.log";
  const std::string command = "cd '" + paper_dir.string() + "' && latexmk -pdf " +
                              (have_bib ? "" : "-bibtex- ") +
                              "-interaction=nonstopmode -halt-on-error -file-line-error paper.tex > '" +
                              log.filename().string() + "' 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0 || !fs::exists(paper_dir / "paper.pdf"))
    throw ExternalToolError(assembled.string() + ": latexmk failed (log: " + log.string() + ", " +
                            (paper_dir / "paper.log").string() + ")\n" +
                            latex_errors(paper_dir / "paper.log", 5));
  std::cout << "paper: " << (paper_dir / "paper.pdf").string() << "\n";
  return 0;
}

int data_prepare(const GlobalOptions& global, const std::string& name, const std::string& raw,
                 bool overwrite) {
  PrepareOptions options;
  options.data_root = global.data_root;
  options.overwrite = overwrite;
  std::string key = name;  // faust-reg and faust_reg, tosca-r and tosca_r, … name the same dataset
  for (char& c : key)
    if (c == '-') c = '_';
  std::filesystem::path manifest;
  if (key == "faust_reg")
    manifest = prepare_faust_reg(raw, options);
  else if (key == "tosca")
    manifest = prepare_tosca(raw, options);
  else if (key == "kids")
    manifest = prepare_kids(raw, options);
  else if (key == "shrec20b")
    manifest = prepare_shrec20b(raw, options);
  else if (key == "scape")
    manifest = prepare_scape(raw, options);
  else if (key == "faust_r" || key == "scape_r" || key == "tosca_r")
    manifest = prepare_remeshed(key, raw, options);
  else
    throw UnknownNameError(
        "unknown dataset '" + name +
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
    const char* state = status.state == DatasetState::prepared      ? "prepared"
                        : status.state == DatasetState::raw_present ? "raw present"
                                                                    : "missing";
    std::cout << fmt::format(
        "{:<10} {:<12} {:>4} shapes  {}\n", status.name, state, status.shapes,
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
      if (a["family-names"])
        out += a["family-names"].as<std::string>() + ", " + a["given-names"].as<std::string>("");
      else if (a["name"])
        out += "{" + a["name"].as<std::string>() + "}";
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
