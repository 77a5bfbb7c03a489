#pragma once
// `paper_repro explain [label…]`: the convention search of src/repro/explain.h on the command line.
// main.cpp only registers it (add_explain_command) and dispatches to it (explain_command).
#include <string>
#include <vector>

#include "commands.h"

namespace CLI {
class App;
}

namespace pr::cli {

struct ExplainCommand {
  CLI::App* app = nullptr;  // the subcommand, to test whether it was given
  std::vector<std::string> labels;
  std::string conventions;           // default: <experiments>/conventions.yaml
  std::vector<std::string> configs;  // label=path (a config copy, e.g. with planted values)
  std::string datasets;              // as for `table --datasets`
  std::string markdown;              // --md FILE
  bool include_stand_ins = false;
  long exhaustive_limit = 0;  // 0: the space's own search settings
  int max_evaluations = 0;
  int restarts = -1;
};

// Adds the `explain` subcommand to `app`; the returned options live as long as the program.
ExplainCommand& add_explain_command(CLI::App& app);
int explain_command(const GlobalOptions& global, const ExplainCommand& command);

}  // namespace pr::cli
