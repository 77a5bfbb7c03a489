#include "explain_command.h"

#include <unistd.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "core/errors.h"
#include "core/fs.h"
#include "core/sha256.h"
#include "repro/explain.h"
#include "repro/record.h"
#include "repro/registry.h"

namespace pr::cli {
namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  std::string current;
  for (char c : text) {
    if (c == ',') {
      if (!current.empty()) items.push_back(current);
      current.clear();
    } else if (c != ' ') {
      current.push_back(c);
    }
  }
  if (!current.empty()) items.push_back(current);
  return items;
}

}  // namespace

ExplainCommand& add_explain_command(CLI::App& app) {
  static ExplainCommand command;
  CLI::App* explain =
      app.add_subcommand("explain",
                         "search the declared convention space (experiments/conventions.yaml) for the "
                         "combination that reproduces each "
                         "published cell, and per method the one combination that fits all its cells; writes "
                         "tables/tab_explain.{tex,json}");
  command.app = explain;
  explain->add_option("labels", command.labels,
                      "tables to explain (default: the `tables:` of the conventions file)");
  explain->add_option("--conventions", command.conventions,
                      "the convention space (default: experiments/conventions.yaml)");
  explain->add_option(
      "--config", command.configs,
      "label=file: use this YAML for that table (repeatable), e.g. a copy with planted values and "
      "`published_on`");
  explain->add_option("--datasets", command.datasets, "dataset names for every table (as for table)");
  explain->add_option("--md", command.markdown, "also write the report as Markdown to this file");
  explain->add_flag(
      "--include-stand-ins", command.include_stand_ins,
      "also search cells whose column holds a stand-in dataset (marked as such; not the paper's data)");
  explain->add_option(
      "--exhaustive-limit", command.exhaustive_limit,
      "evaluate every combination when there are at most this many (overrides the file's search:)");
  explain->add_option("--max-evaluations", command.max_evaluations, "combinations scored per search at most");
  explain->add_option("--restarts", command.restarts,
                      "random starts of the coordinate search besides the defaults");
  return command;
}

int explain_command(const GlobalOptions& global, const ExplainCommand& command) {
  RunOptions base = run_options(global);
  base.datasets = split_commas(command.datasets);
  if (global.shard_count > 1)
    throw InvalidInputError("explain: --shard is not supported (run the tables sharded first)");
  ExplainOptions options;
  options.labels = command.labels;
  for (const auto& label : options.labels) catalogue_entry(label, "table");
  options.conventions = command.conventions.empty() ? base.experiments_dir / "conventions.yaml"
                                                    : std::filesystem::path(command.conventions);
  if (!std::filesystem::exists(options.conventions))
    throw InvalidInputError(options.conventions.string() +
                            ": convention space not found (--conventions FILE)");
  for (const std::string& entry : command.configs) {
    const auto equals = entry.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size())
      throw InvalidInputError("--config '" + entry + "': expected label=file");
    const std::string label = entry.substr(0, equals);
    catalogue_entry(label);
    const std::filesystem::path path = entry.substr(equals + 1);
    if (!std::filesystem::exists(path))
      throw InvalidInputError(path.string() + ": config not found (--config " + entry + ")");
    options.configs[label] = path;
  }
  options.include_stand_ins = command.include_stand_ins;
  options.scratch = global.cache_dir / "explain-runs" / std::to_string(::getpid());
  if (command.exhaustive_limit > 0 || command.max_evaluations > 0 || command.restarts >= 0) {
    SearchSettings settings = ConventionSpace::load(options.conventions).search;
    if (command.exhaustive_limit > 0) settings.exhaustive_limit = command.exhaustive_limit;
    if (command.max_evaluations > 0) settings.max_evaluations = command.max_evaluations;
    if (command.restarts >= 0) settings.restarts = command.restarts;
    options.search = settings;
  }

  Workspace workspace(base.workspace);
  ExplainReport report;
  try {
    report = run_explain(options, base, workspace);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(options.scratch, ignored);
    throw;
  }
  std::error_code ignored;
  std::filesystem::remove_all(options.scratch, ignored);

  const std::filesystem::path tables = base.output_dir / "tables";
  TexHeader header =
      make_tex_header(options.conventions.filename().string(), sha256_file(options.conventions));
  header.lines.push_back("paper_repro explain over " + std::to_string(report.json["labels"].size()) +
                         " tables; a table the paper does not have");
  write_file_atomic(tables / "tab_explain.tex", render_latex(report.table, header));
  nlohmann::json json = report.json;
  json["environment"] = environment_report();
  write_file_atomic(tables / "tab_explain.json", json.dump(2) + "\n");
  if (!command.markdown.empty()) write_file_atomic(command.markdown, report.markdown);

  std::cout << report.json["summary"].get<std::string>() << "\n";
  for (const auto& [method, fit] : report.json["joint"].items())
    std::cout << fmt::format(
        "joint fit {}: {}/{} cells within tolerance (defaults {}/{}); {}\n", method,
        fit["cells_within"].get<int>(), fit["cells_total"].get<int>(),
        fit["default"]["cells_within"].get<int>(), fit["default"]["cells_total"].get<int>(),
        fit["changed"].get<std::string>().empty() ? "the defaults fit best"
                                                  : "changed: " + fit["changed"].get<std::string>());
  for (const auto& cell : report.json["cells"]) {
    if (cell["explanation_text"].get<std::string>().empty()) continue;
    std::cout << fmt::format("{} {} {} {}: {}\n", cell["label"].get<std::string>(),
                             cell["role"].get<std::string>(), cell["row"].get<std::string>(),
                             cell["key"].get<std::string>(), cell["explanation_text"].get<std::string>());
  }
  std::cout << fmt::format("explain: {} combinations scored, {} table runs, {:.1f} s\n", report.evaluations,
                           report.table_runs, report.seconds);
  std::cout << "explain: table  " << (tables / "tab_explain.tex").string() << "\n";
  std::cout << "explain: record " << (tables / "tab_explain.json").string() << "\n";
  if (!command.markdown.empty()) std::cout << "explain: markdown " << command.markdown << "\n";
  return 0;
}

}  // namespace pr::cli
