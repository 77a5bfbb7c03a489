#pragma once
// `paper_repro explain`: for every published cell that does not reproduce, which combination of the
// paper's open conventions does? The conventions form a declared space (experiments/conventions.yaml):
// each is a named choice with its alternatives, each alternative a set of config overrides
// (repro/config.h ConfigOverride) of experiments/descriptors.yaml or of a table's YAML, and the
// methods (and optionally tables) it touches. A table is re-run under a combination of them (the
// content-addressed cache makes every repeated extraction free) and its values are read back.
//
// Two searches, both over the conventions that touch what they score:
//  * per failing cell: the combination whose value comes nearest the published one;
//  * per method: the ONE combination that fits all of that method's published cells across all the
//    explained tables best (most cells within tolerance, then the smallest sum of |Δ|/tolerance) —
//    the headline, because the paper ran one code base and a per-cell choice overfits.
// A search is exhaustive when the product of the alternatives' counts is at most
// `search.exhaustive_limit`, otherwise a coordinate search: from the defaults and from `restarts`
// random starts (seeded), sweep the conventions in order, move each to its best alternative with
// the others fixed, repeat until a sweep changes nothing (or `max_sweeps`), keep the best over all
// starts; at most `max_evaluations` distinct combinations per search.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "repro/config.h"
#include "repro/registry.h"
#include "repro/verify.h"

namespace pr {

struct ConventionValue {
  std::string name;  // "as_written"
  std::string text;  // "M + tL (as written)"
  std::vector<ConfigOverride> overrides;
};

struct Convention {
  std::string name;                     // "heat_system"
  std::string text;                     // "sign of L in Eq. 1"
  std::vector<std::string> methods;     // methods whose cells it can move
  std::vector<std::string> tables;      // empty: every table with cells of those methods
  std::vector<ConventionValue> values;  // values[0] is what the paper configs use (no-op overrides)
  bool touches(const std::string& method, const std::string& label) const;
};

// Which published cells of a table belong to a method: rows and keys as globs ('*' = any run of
// characters); `entries` are the names of the table's `methods:` list to keep when the table is
// re-run for this method only (default: the rows), so a search does not recompute the others.
struct MethodCells {
  std::vector<std::string> rows;
  std::vector<std::string> keys;  // empty: every key
  std::vector<std::string> entries;
};

struct SearchSettings {
  long exhaustive_limit = 32;  // at most this many combinations: evaluate them all
  int restarts = 2;            // random starts of the coordinate search besides the defaults
  int max_sweeps = 4;
  int max_evaluations = 200;  // distinct combinations per search
  std::uint64_t seed = 13;
  // When the defaults put every scored cell within tolerance nothing can score fewer misses: stop
  // there (one evaluation) unless this is set, which searches on for a smaller summed |Δ|.
  bool search_when_defaults_fit = false;
};

struct ConventionSpace {
  std::filesystem::path source;
  SearchSettings search;
  std::vector<std::string> tables;  // `paper_repro explain` without labels explains these
  std::map<std::string, std::map<std::string, MethodCells>> methods;  // method → label → cells
  std::vector<std::string> method_order;                              // as declared
  std::vector<Convention> conventions;

  static ConventionSpace load(const std::filesystem::path& path);  // ConfigError naming the key
  // The method a cell belongs to ("" = none declared).
  std::string method_of(const std::string& label, const std::string& row, const std::string& key) const;
  // Indices of the conventions that touch (method, label) / any table of the method.
  std::vector<std::size_t> touching(const std::string& method, const std::string& label) const;
  std::vector<std::size_t> of_method(const std::string& method) const;
};

// A combination: one value index per convention in `dims` (indices into ConventionSpace::conventions).
struct Assignment {
  std::vector<std::size_t> dims;
  std::vector<int> values;
};

// Lexicographic: fewer cells beyond tolerance first, then the smaller distance.
struct SearchScore {
  int misses = 0;
  double distance = 0.0;
  bool operator<(const SearchScore& other) const {
    return misses != other.misses ? misses < other.misses : distance < other.distance;
  }
};

struct SearchResult {
  std::vector<int> best;  // value index per dim
  SearchScore best_score;
  SearchScore default_score;  // all values 0
  int evaluations = 0;        // distinct combinations scored
  bool exhaustive = false;
  std::vector<std::pair<std::vector<int>, SearchScore>> ties;  // other combinations scoring as `best`
};

// The search described above, over `counts[d]` values per dimension (value 0 = default); the
// objective is called at most once per combination. It stops at the defaults when they miss no
// cell (settings.search_when_defaults_fit false).
SearchResult search_combinations(const std::vector<int>& counts, const SearchSettings& settings,
                                 const std::function<SearchScore(const std::vector<int>&)>& objective);

struct ExplainOptions {
  std::vector<std::string> labels;                       // empty: the space's `tables`
  std::filesystem::path conventions;                     // the space (default experiments/conventions.yaml)
  std::map<std::string, std::filesystem::path> configs;  // label → config copy (e.g. planted values)
  bool include_stand_ins = false;        // also explain cells of stand-in columns (clearly marked)
  std::filesystem::path scratch;         // where the re-runs write their outputs (overwritten)
  std::optional<SearchSettings> search;  // replaces the space's `search:` block
};

struct ExplainReport {
  nlohmann::json json;   // tab_explain.json (see explain.cpp for the shape)
  std::string markdown;  // --md
  Table table;           // tab_explain.tex
  int evaluations = 0;   // combinations scored, over all searches
  int table_runs = 0;    // tables actually re-run (the rest came from the in-process memo)
  double seconds = 0.0;
};

// Runs the baselines, both searches and builds the report. `base` carries the workspace and
// dataset options of a normal run; its output folder receives nothing (re-runs go to `scratch`).
ExplainReport run_explain(const ExplainOptions& options, const RunOptions& base, Workspace& workspace);

}  // namespace pr
