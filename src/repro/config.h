#pragma once
// Literate YAML configs. A ConfigNode wraps a yaml-cpp node with its file and key path so every
// error names both ("experiments/tab_fair_vlad.yaml: key 'vlad.clusters': expected an integer,
// got 'sixteen'"). Unknown keys are errors, not silently ignored: after reading a mapping, call
// `reject_unknown()`.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace YAML {
class Node;
}

namespace pr {

// One replaced value of a config: what `paper_repro table <label> --set <path>=<value>` and the
// convention search (`paper_repro explain`) run a table with.
//
// Path syntax: `[descriptors:]key(.key)*`, where a key is a mapping key, `[N]` a list element
// (`methods[1].descriptor`), `*` every key of a mapping or every element of a list
// (`aggregations.*.normalization`), and a key in double quotes may contain dots
// (`published.faust_reg."t=0.01"`). The `descriptors:` prefix addresses
// experiments/descriptors.yaml (`descriptors:hks.grid`); without it the path is in the table's own
// YAML. The value is YAML text (`16`, `[l2]`, `{count: 100}`, `fixed`).
struct ConfigOverride {
  enum class File { table, descriptors };
  enum class Mode {
    set,               // every parent must exist; the last key is created or replaced (the CLI)
    replace_existing,  // only where the whole path exists; a path that matches nothing is skipped
    set_in_existing,   // where every parent exists the last key is created or replaced; else skipped
  };
  File file = File::table;
  std::string path;
  std::string value;  // YAML text
  Mode mode = Mode::set;
  std::string text() const;  // "descriptors:hks.grid=fixed"
};
// "[descriptors:]path=value" → an override in Mode::set; ConfigError (source "--set") on bad syntax.
ConfigOverride parse_config_override(const std::string& text);
// The overrides as canonical JSON (for records and hashes): [{"file", "path", "value"}, ...].
nlohmann::json to_json(const std::vector<ConfigOverride>& overrides);

class ConfigNode {
 public:
  static ConfigNode load_file(const std::filesystem::path& path);  // ConfigError on parse errors
  static ConfigNode parse(const std::string& text, const std::string& source_name);
  // The same, with `overrides` of the given file applied (the others are ignored). ConfigError
  // naming the override and the path when a Mode::set path does not resolve. `applied`, if given,
  // receives how many values each override replaced, in order.
  static ConfigNode parse(const std::string& text, const std::string& source_name,
                          const std::vector<ConfigOverride>& overrides, ConfigOverride::File file,
                          std::vector<int>* applied = nullptr);
  static ConfigNode load_file(const std::filesystem::path& path, const std::vector<ConfigOverride>& overrides,
                              ConfigOverride::File file);

  bool has(const std::string& key) const;
  ConfigNode operator[](const std::string& key) const;  // ConfigError if missing
  std::optional<ConfigNode> optional(const std::string& key) const;

  bool is_map() const;
  bool is_sequence() const;
  bool is_scalar() const;
  std::size_t size() const;                // sequence length
  ConfigNode at(std::size_t index) const;  // sequence element
  std::vector<std::string> keys() const;   // mapping keys in file order

  // Typed reads with clear errors; the _or variants return the default when the key is absent.
  std::string as_string() const;
  double as_double() const;
  std::int64_t as_int() const;
  bool as_bool() const;
  std::vector<double> as_doubles() const;
  std::vector<std::string> as_strings() const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  double get_double(const std::string& key, double fallback) const;
  std::int64_t get_int(const std::string& key, std::int64_t fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  // One of `allowed`, else ConfigError listing them.
  std::string get_choice(const std::string& key, const std::vector<std::string>& allowed,
                         const std::string& fallback) const;

  // ConfigError naming the first key of this mapping that was never looked up via has/[]/
  // optional/get_* (typo protection), with the closest allowed key as a hint.
  void reject_unknown() const;
  // Mark keys as known without reading them (e.g. documentation-only keys like `published`).
  void allow(const std::vector<std::string>& keys) const;

  nlohmann::json to_json() const;     // canonical form for hashing (maps → sorted objects)
  const std::string& source() const;  // file name
  const std::string& path() const;    // dotted key path, "" at the root
  [[noreturn]] void fail(const std::string& reason) const;  // ConfigError "<file>: key '<path>': <reason>"

 private:
  struct State;
  ConfigNode(std::shared_ptr<State> state, std::shared_ptr<YAML::Node> node, std::string path);
  std::shared_ptr<State> state_;
  std::shared_ptr<YAML::Node> node_;
  std::string path_;
};

// Edit distance based suggestions ("did you mean tab:fair-vlad?").
std::vector<std::string> close_matches(const std::string& word, const std::vector<std::string>& candidates,
                                       std::size_t max_results = 3);

}  // namespace pr
