#pragma once
// `paper_repro describe` and `paper_repro match`: the library for anyone's meshes, outside the
// paper's tables (experiments/standalone.h does the work; the Python module calls the same code).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "commands.h"

namespace pr::cli {

struct DescribeOptions {
  std::vector<std::string> meshes;
  std::string descriptor = "dgm";
  std::vector<std::string> assignments;  // --set key=value
  bool float64 = false;
};

struct MatchOptions {
  std::string source, target;
  std::string descriptor = "wks";
  std::vector<std::string> assignments;
  std::optional<int> k;
  std::string zoomout;                    // "K0:K1", "K1" or "none"; empty: the default
  std::vector<std::string> ground_truth;  // --gt: one file, or the two shapes' .vts files
  std::optional<int> samples;
};

struct LibraryCommands {
  CLI::App* describe = nullptr;
  CLI::App* match = nullptr;
  const CLI::Option* out = nullptr;  // the global --out: where it was given, describe/match write there
  DescribeOptions describe_options;
  MatchOptions match_options;
};
// Adds both subcommands to `app` (after the global options are defined).
void add_library_commands(CLI::App& app, LibraryCommands& commands);
// The exit code if one of them was parsed, else nullopt.
std::optional<int> run_library_commands(const LibraryCommands& commands, const GlobalOptions& global);

int describe_command(const GlobalOptions& global, const DescribeOptions& options, bool out_given);
int match_command(const GlobalOptions& global, const MatchOptions& options, bool out_given);

}  // namespace pr::cli
