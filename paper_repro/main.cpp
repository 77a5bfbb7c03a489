// paper_repro: the command-line program. Thin: parses arguments and calls src/repro.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <tuple>

#include "commands.h"
#include "core/errors.h"
#include "core/library_log.h"
#include "core/log.h"
#include "core/parallel.h"
#include "data/prepare.h"
#include "experiments.h"
#include "explain_command.h"
#include "library_commands.h"
#include "operators/factorization.h"
#include "repro/build_info.h"
#include "repro/cache.h"
#include "repro/record.h"
#include "repro/registry.h"

namespace {

std::filesystem::path default_cache_dir() {
  if (const char* env = std::getenv("PAPER_REPRO_CACHE"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "paper_repro";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "paper_repro";
  return ".cache/paper_repro";
}

std::vector<std::string> split_list(const std::string& text) {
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

int main(int argc, char** argv) {
  CLI::App app{"paper_repro " + std::string(pr::build_info::kVersion) +
               ": regenerates the tables and figures of \"Auditing Training-Free 3D Shape Retrieval with "
               "Diffused Geodesic Moments\""};
  app.require_subcommand(1);
  app.fallthrough();  // global options are accepted after the subcommand too (subcommands inherit this)
  app.set_version_flag("--version", std::string(pr::build_info::kVersion));

  pr::cli::GlobalOptions global;
  global.data_root = pr::default_data_root();
  global.cache_dir = default_cache_dir();
  app.add_option("--data-root", global.data_root, "prepared datasets (default: $PAPER_REPRO_DATA or ./data)");
  app.add_option("--cache-dir", global.cache_dir,
                 "content-addressed cache (default: $PAPER_REPRO_CACHE, $XDG_CACHE_HOME/paper_repro or "
                 "~/.cache/paper_repro)");
  app.add_option("--out", global.output_dir,
                 "output folder for tables and figures (default: ./results); describe: the .npy folder, "
                 "match: the map file");
  app.add_option("--threads", global.threads, "worker threads (0 = all cores; results do not depend on it)");
  app.add_flag("--quiet,-q", global.quiet, "no progress lines");
  app.add_flag("--no-cache", global.no_cache, "recompute everything, write nothing to the cache");
  app.add_flag("--retime", global.retime,
               "measure the runtime cells again (default: reuse the timings recorded in the cache, with "
               "their host and date)");
  app.add_flag("--skip-bad", global.skip_bad,
               "run on a prepared dataset's usable shapes when its manifest lists missing, mismatched or "
               "non-file entries (each is still reported); without it such a dataset is refused");
  app.add_option("--synthetic-size", global.synthetic_size,
                 "built-in benchmark size: default, or small (for tests)")
      ->check(CLI::IsMember({"default", "small"}));

  auto* list =
      app.add_subcommand("list", "list the paper's tables and figures and whether each is implemented");

  std::string label, datasets, config;
  auto* table = app.add_subcommand("table", "regenerate one table, e.g. `paper_repro table tab:fair-vlad`");
  table->add_option("label", label, "table label from the paper")->required();
  table->add_option("--datasets", datasets,
                    "comma-separated dataset names replacing the config's columns (e.g. faust_reg,tosca); a "
                    "name equal to a column role fills that column, role=name fills a column explicitly");
  table->add_option("--config", config, "use this YAML instead of experiments/<module>.yaml");
  auto* figure = app.add_subcommand("figure", "regenerate one figure");
  figure->add_option("label", label, "figure label from the paper")->required();
  figure->add_option("--datasets", datasets, "comma-separated dataset names (as for table)");
  figure->add_option("--config", config, "use this YAML instead of experiments/<module>.yaml");
  auto* all = app.add_subcommand("all", "regenerate every implemented table and figure");
  all->add_option("--datasets", datasets, "comma-separated dataset names for every table (as for table)");
  std::vector<std::string> set_values;
  for (CLI::App* command : {table, figure})
    command->add_option("--set", set_values,
                        "<path>=<yaml value>: run with one key of the config replaced (repeatable); "
                        "`descriptors:<path>` addresses experiments/descriptors.yaml, `*` matches every "
                        "key or list element, `[N]` a list element, e.g. --set aggregation.clusters=8 "
                        "--set descriptors:hks.grid=fixed --set 'aggregations.*.pca_whiten=true'");
  std::string shard;
  for (CLI::App* command : {table, figure, all})
    command->add_option(
        "--shard", shard,
        "i/n: compute shard i of n of the descriptor extraction into the shared cache (shapes with "
        "index mod n = i), write no tables; then run without --shard to assemble them");

  auto* data = app.add_subcommand("data", "prepare datasets from your own downloads");
  data->require_subcommand(1);
  std::string data_name, raw_dir, label_regex;
  bool overwrite = false;
  auto* prepare = data->add_subcommand(
      "prepare",
      "prepare a dataset the paper uses (faust-reg, tosca, kids, shrec20b, scape) or a remeshed variant "
      "(faust_r, scape_r, tosca_r) from its original download");
  prepare
      ->add_option("name", data_name, "faust-reg, tosca, kids, shrec20b, scape, faust_r, scape_r or tosca_r")
      ->required();
  prepare->add_option("--raw", raw_dir, "folder of the original download")->required();
  prepare->add_flag("--overwrite", overwrite, "replace an existing prepared copy");
  auto* import = data->add_subcommand("import", "import any folder of OFF/PLY/OBJ meshes as a dataset");
  import->add_option("name", data_name, "dataset name to create")->required();
  import->add_option("--dir", raw_dir, "folder of meshes (searched recursively)")->required();
  import
      ->add_option("--label-regex", label_regex,
                   "regex on the file stem; group 1 (or the match) is the label")
      ->required();
  import->add_flag("--overwrite", overwrite, "replace an existing prepared copy");
  auto* status = data->add_subcommand("status", "which datasets are missing, raw or prepared");

  auto* cache = app.add_subcommand("cache", "inspect or clear the cache");
  std::string cache_action = "info";
  cache->add_option("action", cache_action, "info | verify | clear")
      ->check(CLI::IsMember({"info", "verify", "clear"}));
  auto* env = app.add_subcommand("env", "print the environment report recorded in every run");
  auto* cite = app.add_subcommand("cite", "print BibTeX for the software and the paper (from CITATION.cff)");

  pr::cli::VerifyOptions verify_options;
  std::string verify_datasets;
  auto* verify = app.add_subcommand(
      "verify", "compare reproduced cells with the published values, within each config's tolerance");
  verify->add_option("labels", verify_options.labels,
                     "tables/figures to check (default: every implemented one)");
  verify->add_flag("--strict", verify_options.strict, "exit 1 if a cell fails or a record is missing");
  verify->add_option("--md", verify_options.markdown, "also write the report as Markdown to this file");
  verify->add_option(
      "--md-summary", verify_options.markdown_summary,
      "also write the counts and the cells with a published value as Markdown (the README's results)");
  verify->add_flag("--rerun", verify_options.rerun,
                   "run every label first (default: only those without a record)");
  verify->add_flag("--no-run", verify_options.no_run,
                   "never run an experiment; a missing record is reported");
  verify->add_option("--datasets", verify_datasets,
                     "dataset names for the runs verify starts (as for table)");

  pr::cli::ExplainCommand& explain = pr::cli::add_explain_command(app);

  pr::cli::PaperOptions paper_options;
  std::string paper_datasets;
  auto* paper = app.add_subcommand(
      "paper", "assemble the paper's LaTeX with the generated tables and figures, and compile it");
  paper->add_option("--paper", paper_options.paper,
                    "the paper's LaTeX source (default: $PAPER_REPRO_PAPER or paper/paper.tex)");
  paper->add_flag("--no-run", paper_options.no_run,
                  "use only outputs already generated; never run an experiment");
  paper->add_flag("--no-compile", paper_options.no_compile,
                  "write the assembled .tex without running latexmk");
  paper->add_option("--datasets", paper_datasets, "dataset names for the runs it starts (as for table)");

  pr::cli::BenchOptions bench_options;
  auto* bench = app.add_subcommand("bench", "time the hot stages against their bare lower bounds");
  bench->add_option("--mesh", bench_options.mesh,
                    "mesh to time (default: a 6,890-vertex synthetic humanoid)");
  bench->add_option("--subdivide", bench_options.subdivide,
                    "rounds of Loop subdivision (OpenMesh) of the mesh first, x4 faces each (scale runs)");
  std::string bench_stages;
  bench->add_option("--stages", bench_stages,
                    "stage groups to run: operators,dgm,spectral,matching,extended (default all)");
  bench->add_option("--repeats", bench_options.repeats, "timed repetitions per stage (median reported)");
  bench->add_option("--json", bench_options.json, "also write the measurements to this JSON file");

  pr::cli::LibraryCommands library;
  pr::cli::add_library_commands(app, library);

  CLI11_PARSE(app, argc, argv);

  // Keep freed heap memory in the process: glibc would otherwise trim (and later page-fault back) the
  // megabyte-sized per-shape buffers of every extraction, ~10 % of a DGM descriptor's time.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  try {
    pr::set_quiet(global.quiet);
    pr::init_library_logging();
    pr::set_thread_count(global.threads);
    pr::limit_blas_threads();
    pr::register_paper_experiments();

    if (*list) return pr::cli::list_command();
    if (const auto code = pr::cli::run_library_commands(library, global)) return *code;
    if (!shard.empty()) std::tie(global.shard_index, global.shard_count) = pr::cli::parse_shard(shard);
    if (*table || *figure) {
      pr::catalogue_entry(label, *table ? "table" : "figure");
      return pr::cli::run_labels({label}, global, split_list(datasets), config, set_values);
    }
    if (*all) return pr::cli::run_all(global, split_list(datasets));
    if (*data) {
      if (*prepare) return pr::cli::data_prepare(global, data_name, raw_dir, overwrite);
      if (*import) return pr::cli::data_import(global, data_name, raw_dir, label_regex, overwrite);
      if (*status) return pr::cli::data_status(global);
    }
    if (*cache) return pr::cli::cache_command(global, cache_action);
    if (*env) {
      std::cout << pr::environment_report().dump(2) << "\n";
      return 0;
    }
    if (*cite) return pr::cli::cite_command();
    if (*verify) {
      for (const auto& l : verify_options.labels) pr::catalogue_entry(l);
      verify_options.datasets = split_list(verify_datasets);
      return pr::cli::verify_command(global, verify_options);
    }
    if (*bench) {
      bench_options.stages = split_list(bench_stages);
      return pr::cli::bench_command(global, bench_options);
    }
    if (*explain.app) return pr::cli::explain_command(global, explain);
    if (*paper) {
      paper_options.datasets = split_list(paper_datasets);
      return pr::cli::paper_command(global, paper_options);
    }
  } catch (const pr::InvalidInputError& e) {
    std::fprintf(stderr, "paper_repro: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "paper_repro: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
