#pragma once
// The subcommands of paper_repro; main.cpp only parses arguments.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pr {
struct SyntheticOptions;
struct RunOptions;
}  // namespace pr

namespace pr::cli {

SyntheticOptions synthetic_preset(const std::string& size);

struct GlobalOptions {
  std::filesystem::path data_root;
  std::filesystem::path cache_dir;
  std::filesystem::path output_dir = "results";
  int threads = 0;
  bool quiet = false;
  bool no_cache = false;
  bool retime = false;  // measure the timing tables' runtimes again instead of reusing the cached ones
  std::string synthetic_size = "default";  // built-in benchmark preset: default | small (tests)
  // --shard i/n on table/figure/all: fill the shared cache with shard i's extractions, keep no outputs.
  int shard_index = 0;
  int shard_count = 1;
  bool skip_bad = false;  // --skip-bad: leave out a prepared dataset's unusable shapes (each reported)
};

// The run options of a table run under the global options (workspace, output folder, shard).
RunOptions run_options(const GlobalOptions& global);

// "i/n" → (i, n); InvalidInputError unless 0 <= i < n.
std::pair<int, int> parse_shard(const std::string& text);

struct BenchOptions {
  std::string mesh;
  int subdivide = 0;                // rounds of Loop subdivision of the mesh first (scale runs)
  std::vector<std::string> stages;  // stage groups to run (empty: all)
  int repeats = 5;
  std::string json;
};

int list_command();
// `overrides`: --set values ("[descriptors:]path=yaml", repro/config.h ConfigOverride).
int run_labels(const std::vector<std::string>& labels, const GlobalOptions& global,
               const std::vector<std::string>& datasets, const std::string& config,
               const std::vector<std::string>& overrides = {});
int run_all(const GlobalOptions& global, const std::vector<std::string>& datasets = {});
int data_prepare(const GlobalOptions& global, const std::string& name, const std::string& raw,
                 bool overwrite);
int data_import(const GlobalOptions& global, const std::string& name, const std::string& dir,
                const std::string& regex, bool overwrite);
int data_status(const GlobalOptions& global);
int cache_command(const GlobalOptions& global, const std::string& action);
int cite_command();
struct VerifyOptions {
  std::vector<std::string> labels;    // empty: every implemented table and figure
  std::vector<std::string> datasets;  // --datasets, for the runs verify starts
  bool strict = false;                // exit 1 on a failed cell or a missing record
  bool rerun = false;                 // run every label first, not only those without a record
  bool no_run = false;                // never run: a missing record is reported as missing
  std::string markdown;               // also write the report as Markdown here
  std::string markdown_summary;       // counts + only the cells with a published value (README)
};
int verify_command(const GlobalOptions& global, const VerifyOptions& options);
int bench_command(const GlobalOptions& global, const BenchOptions& options);
struct PaperOptions {
  std::filesystem::path paper;  // the paper's LaTeX (default: $PAPER_REPRO_PAPER or paper/paper.tex)
  std::vector<std::string> datasets;
  bool no_run = false;      // assemble only what is already generated
  bool no_compile = false;  // write the assembled .tex, do not run latexmk
};
int paper_command(const GlobalOptions& global, const PaperOptions& options);

}  // namespace pr::cli
