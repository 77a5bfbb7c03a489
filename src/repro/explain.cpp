#include "repro/explain.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"
#include "core/rng.h"

namespace pr {
namespace {

bool glob_match(const std::string& pattern, const std::string& text) {
  std::size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == text[t]) {
      ++p, ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool any_glob(const std::vector<std::string>& patterns, const std::string& text) {
  return std::any_of(patterns.begin(), patterns.end(),
                     [&](const std::string& p) { return glob_match(p, text); });
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

std::vector<std::string> strings_of(const ConfigNode& node, const std::string& key) {
  if (!node.has(key)) return {};
  if (node[key].is_scalar()) return {node[key].as_string()};
  return node[key].as_strings();
}

// `set:` / `create:` mappings of a convention value → overrides. Descriptor paths must resolve
// (a typo in conventions.yaml is an error); table paths apply where they exist.
void read_override_map(const ConfigNode& node, const std::string& key, bool create,
                       std::vector<ConfigOverride>& out) {
  if (!node.has(key)) return;
  const ConfigNode map = node[key];
  for (const std::string& path : map.keys()) {
    ConfigOverride o = parse_config_override(path + "=" + map[path].to_json().dump());
    if (o.file == ConfigOverride::File::descriptors) {
      if (create) map.fail("`create:` is for table paths; descriptors.yaml paths are always set");
      o.mode = ConfigOverride::Mode::set;
    } else {
      o.mode = create ? ConfigOverride::Mode::set_in_existing : ConfigOverride::Mode::replace_existing;
    }
    out.push_back(o);
  }
}

}  // namespace

bool Convention::touches(const std::string& method, const std::string& label) const {
  return contains(methods, method) && (tables.empty() || contains(tables, label));
}

ConventionSpace ConventionSpace::load(const std::filesystem::path& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  ConventionSpace space;
  space.source = path;
  if (root.has("search")) {
    const ConfigNode s = root["search"];
    space.search.exhaustive_limit = s.get_int("exhaustive_limit", space.search.exhaustive_limit);
    space.search.restarts = static_cast<int>(s.get_int("restarts", space.search.restarts));
    space.search.max_sweeps = static_cast<int>(s.get_int("max_sweeps", space.search.max_sweeps));
    space.search.max_evaluations =
        static_cast<int>(s.get_int("max_evaluations", space.search.max_evaluations));
    space.search.seed =
        static_cast<std::uint64_t>(s.get_int("seed", static_cast<std::int64_t>(space.search.seed)));
    space.search.search_when_defaults_fit =
        s.get_bool("search_when_defaults_fit", space.search.search_when_defaults_fit);
    if (space.search.exhaustive_limit < 1 || space.search.restarts < 0 || space.search.max_sweeps < 1 ||
        space.search.max_evaluations < 1)
      s.fail("exhaustive_limit, max_sweeps and max_evaluations must be >= 1, restarts >= 0");
    s.reject_unknown();
  }
  space.tables = strings_of(root, "tables");
  for (const auto& label : space.tables) catalogue_entry(label);
  const ConfigNode methods = root["methods"];
  for (const std::string& method : methods.keys()) {
    space.method_order.push_back(method);
    const ConfigNode per_table = methods[method];
    for (const std::string& label : per_table.keys()) {
      catalogue_entry(label);
      const ConfigNode cells = per_table[label];
      MethodCells mc;
      mc.rows = strings_of(cells, "rows");
      mc.keys = strings_of(cells, "keys");
      mc.entries = strings_of(cells, "entries");
      if (mc.rows.empty()) cells.fail("needs `rows:` (globs of the table's published rows)");
      cells.reject_unknown();
      space.methods[method][label] = mc;
    }
  }
  const ConfigNode list = root["conventions"];
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode item = list.at(i);
    Convention c;
    c.name = item["name"].as_string();
    c.text = item.get_string("text", c.name);
    c.methods = strings_of(item, "methods");
    c.tables = strings_of(item, "tables");
    if (!names.insert(c.name).second) item["name"].fail("duplicate convention '" + c.name + "'");
    if (c.methods.empty()) item.fail("needs `methods:`");
    for (const auto& m : c.methods)
      if (!space.methods.count(m))
        item["methods"].fail("method '" + m + "' is not declared under `methods:`");
    for (const auto& label : c.tables) catalogue_entry(label);
    const ConfigNode values = item["values"];
    std::set<std::string> value_names;
    for (std::size_t v = 0; v < values.size(); ++v) {
      const ConfigNode value = values.at(v);
      ConventionValue cv;
      cv.name = value["name"].as_string();
      cv.text = value.get_string("text", cv.name);
      read_override_map(value, "set", false, cv.overrides);
      read_override_map(value, "create", true, cv.overrides);
      if (!value_names.insert(cv.name).second) value["name"].fail("duplicate value '" + cv.name + "'");
      if (v > 0 && cv.overrides.empty()) value.fail("an alternative needs `set:` or `create:` overrides");
      value.reject_unknown();
      c.values.push_back(std::move(cv));
    }
    if (c.values.size() < 2) values.fail("a convention needs its default and at least one alternative");
    item.reject_unknown();
    space.conventions.push_back(std::move(c));
  }
  root.reject_unknown();
  return space;
}

std::string ConventionSpace::method_of(const std::string& label, const std::string& row,
                                       const std::string& key) const {
  for (const std::string& method : method_order) {
    const auto& tables = methods.at(method);
    auto it = tables.find(label);
    if (it == tables.end()) continue;
    if (!any_glob(it->second.rows, row)) continue;
    if (!it->second.keys.empty() && !any_glob(it->second.keys, key)) continue;
    return method;
  }
  return "";
}

std::vector<std::size_t> ConventionSpace::touching(const std::string& method,
                                                   const std::string& label) const {
  std::vector<std::size_t> dims;
  for (std::size_t i = 0; i < conventions.size(); ++i)
    if (conventions[i].touches(method, label)) dims.push_back(i);
  return dims;
}

std::vector<std::size_t> ConventionSpace::of_method(const std::string& method) const {
  std::vector<std::size_t> dims;
  for (std::size_t i = 0; i < conventions.size(); ++i)
    if (contains(conventions[i].methods, method)) dims.push_back(i);
  return dims;
}

// ------------------------------------------------------------------------------------------ search

SearchResult search_combinations(const std::vector<int>& counts, const SearchSettings& settings,
                                 const std::function<SearchScore(const std::vector<int>&)>& objective) {
  SearchResult result;
  std::map<std::vector<int>, SearchScore> seen;
  bool budget_left = true;
  auto score = [&](const std::vector<int>& x) -> std::optional<SearchScore> {
    if (auto it = seen.find(x); it != seen.end()) return it->second;
    if (static_cast<int>(seen.size()) >= settings.max_evaluations) {
      budget_left = false;
      return std::nullopt;
    }
    const SearchScore s = objective(x);
    seen.emplace(x, s);
    return s;
  };
  const std::vector<int> defaults(counts.size(), 0);
  long product = 1;
  for (int c : counts)
    product = std::min<long>(product * std::max(c, 1), std::numeric_limits<long>::max() / 64);
  result.default_score = *score(defaults);
  if (result.default_score.misses == 0 && !settings.search_when_defaults_fit) {
    result.best = defaults;
    result.best_score = result.default_score;
    result.evaluations = 1;
    return result;
  }
  if (product <= settings.exhaustive_limit) {
    result.exhaustive = true;
    std::vector<int> x(counts.size(), 0);
    while (true) {
      score(x);
      std::size_t d = 0;
      while (d < x.size() && ++x[d] == counts[d]) x[d++] = 0;
      if (d == x.size()) break;
    }
  } else {
    Rng rng(settings.seed);
    for (int start = 0; start <= settings.restarts && budget_left; ++start) {
      std::vector<int> x = defaults;
      if (start > 0)
        for (std::size_t d = 0; d < x.size(); ++d)
          x[d] = static_cast<int>(rng.below(static_cast<std::uint64_t>(counts[d])));
      auto current = score(x);
      if (!current) break;
      for (int sweep = 0; sweep < settings.max_sweeps && budget_left; ++sweep) {
        bool moved = false;
        for (std::size_t d = 0; d < x.size() && budget_left; ++d) {
          std::vector<int> best = x;
          SearchScore best_score = *current;
          for (int v = 0; v < counts[d]; ++v) {
            if (v == x[d]) continue;
            std::vector<int> y = x;
            y[d] = v;
            const auto s = score(y);
            if (!s) break;
            if (*s < best_score) best = y, best_score = *s;
          }
          if (best != x) {
            x = best;
            current = best_score;
            moved = true;
          }
        }
        if (!moved) break;
      }
    }
  }
  // The best over everything scored (ties: the first in lexicographic order of the values, which
  // puts defaults first), and the others that score the same.
  bool first = true;
  for (const auto& [x, s] : seen) {
    if (first || s < result.best_score) {
      result.best = x;
      result.best_score = s;
      first = false;
    }
  }
  for (const auto& [x, s] : seen)
    if (x != result.best && !(s < result.best_score) && !(result.best_score < s))
      result.ties.emplace_back(x, s);
  result.evaluations = static_cast<int>(seen.size());
  return result;
}

// ------------------------------------------------------------------------------------------ explain

namespace {

using KeyPath = std::vector<std::string>;

void leaves(const nlohmann::json& node, const std::string& prefix, std::map<std::string, double>& out) {
  if (node.is_number()) {
    out[prefix] = node.get<double>();
  } else if (node.is_object()) {
    for (const auto& [k, v] : node.items()) leaves(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      leaves(node[i], prefix.empty() ? std::to_string(i) : prefix + "." + std::to_string(i), out);
  }
}

// The reproduced number of a cell in a record (as verify reads it), or nullopt.
std::optional<double> cell_value(const nlohmann::json& record, const VerifyCell& cell) {
  const nlohmann::json values = record.value("values", nlohmann::json::object());
  if (!values.contains(cell.role) || !values[cell.role].is_object() || !values[cell.role].contains(cell.row))
    return std::nullopt;
  const nlohmann::json reproduced = values[cell.role][cell.row].value("reproduced", nlohmann::json());
  if (cell.key.empty())
    return reproduced.is_number() ? std::optional<double>(reproduced.get<double>()) : std::nullopt;
  std::map<std::string, double> all;
  leaves(reproduced, "", all);
  auto it = all.find(cell.key);
  if (it == all.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

struct ExplainCell {
  VerifyCell cell;
  std::string method;
  bool searched = false;
  std::optional<SearchResult> nearest;
  std::vector<std::size_t> dims;
  std::optional<double> nearest_value;
  std::string explanation;  // reproduced, explained_jointly, explained_cellwise, unexplained, ...
  std::string explanation_text;
};

struct JointFit {
  std::string method;
  std::vector<std::size_t> dims;
  SearchResult result;
  int cells_total = 0;
};

// What a cell contributes to a score: beyond tolerance or not, and |Δ| in units of its tolerance.
void add_to_score(SearchScore& score, const VerifyCell& cell, const std::optional<double>& value) {
  if (!value) {
    score.misses += 1;
    score.distance += 1e6;
    return;
  }
  const double delta = std::abs(*value - *cell.published);
  const double tolerance = cell.tolerance.value_or(0.0);
  score.misses += delta <= tolerance + 1e-12 ? 0 : 1;
  score.distance += tolerance > 0 ? delta / tolerance : delta;
}

class Evaluator {
 public:
  Evaluator(const ConventionSpace& space, const ExplainOptions& options, const RunOptions& base,
            Workspace& workspace)
      : space_(space), options_(options), base_(base), workspace_(workspace) {}

  std::string config_text(const std::string& label) const {
    auto it = options_.configs.find(label);
    const std::filesystem::path path =
        it != options_.configs.end() ? it->second : base_.experiments_dir / (module_name(label) + ".yaml");
    return read_file(path);
  }

  // The run record of `label` re-run for `method` ("" = every method) with the given convention
  // values (indices into space.conventions → value index; defaults may be left out).
  const nlohmann::json& record(const std::string& label, const std::string& method,
                               const std::map<std::size_t, int>& values) {
    std::vector<ConfigOverride> overrides;
    std::string key = label + "|" + method;
    std::string described;
    for (const auto& [dim, value] : values) {
      if (value == 0) continue;
      const Convention& c = space_.conventions[dim];
      const ConventionValue& v = c.values[static_cast<std::size_t>(value)];
      overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
      key += "|" + c.name + "=" + v.name;
      described += (described.empty() ? "" : ", ") + c.name + "=" + v.name;
    }
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    if (!method.empty()) {
      if (auto filter = methods_filter(label, method)) overrides.push_back(*filter);
    }
    RunOptions run = base_;
    run.output_dir = options_.scratch;
    run.overrides = overrides;
    if (auto it = options_.configs.find(label); it != options_.configs.end()) run.config = it->second;
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json record;
    const bool was_quiet = is_quiet();
    set_quiet(true);  // the table's own progress and printout would bury the search's
    try {
      const RunResult result = run_experiment(label, run, workspace_);
      record = nlohmann::json::parse(read_file(result.json));
    } catch (const ConfigError&) {
      set_quiet(was_quiet);
      throw;  // a convention that does not fit the configs is a bug of conventions.yaml, not a result
    } catch (const std::exception& e) {
      record = {{"error", e.what()}};
    }
    set_quiet(was_quiet);
    ++runs_;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log_info(fmt::format(
        "[explain] run {}: {}{} {{{}}} {:.1f} s{}", runs_, label, method.empty() ? "" : " (" + method + ")",
        described.empty() ? "defaults" : described, seconds,
        record.contains("error") ? " (failed: " + record["error"].get<std::string>() + ")" : ""));
    return memo_.emplace(key, std::move(record)).first->second;
  }

  int runs() const { return runs_; }

 private:
  // Keep only the method's entries of a table's `methods:` list (the other rows need not rerun).
  std::optional<ConfigOverride> methods_filter(const std::string& label, const std::string& method) {
    const auto& tables = space_.methods.at(method);
    auto it = tables.find(label);
    if (it == tables.end()) return std::nullopt;
    const std::vector<std::string>& patterns =
        it->second.entries.empty() ? it->second.rows : it->second.entries;
    const ConfigNode config = ConfigNode::parse(config_text(label), label);
    if (!config.has("methods") || !config["methods"].is_sequence()) return std::nullopt;
    const nlohmann::json all = config["methods"].to_json();
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& entry : all)
      if (entry.is_object() && entry.contains("name") && entry["name"].is_string() &&
          any_glob(patterns, entry["name"].get<std::string>()))
        kept.push_back(entry);
    if (kept.empty() || kept.size() == all.size()) return std::nullopt;
    ConfigOverride o;
    o.path = "methods";
    o.value = kept.dump();
    return o;
  }

  const ConventionSpace& space_;
  const ExplainOptions& options_;
  const RunOptions& base_;
  Workspace& workspace_;
  std::map<std::string, nlohmann::json> memo_;
  int runs_ = 0;
};

// The first value of every convention must be what the configs already do: its overrides change
// nothing in descriptors.yaml nor in any explained table's YAML.
void check_defaults(const ConventionSpace& space, const std::vector<std::string>& labels,
                    const RunOptions& base, Evaluator& evaluator) {
  const std::filesystem::path library = base.experiments_dir / "descriptors.yaml";
  const std::string library_text = read_file(library);
  const nlohmann::json library_json = ConfigNode::parse(library_text, library.string()).to_json();
  for (const Convention& c : space.conventions) {
    const std::vector<ConfigOverride>& overrides = c.values[0].overrides;
    auto fail = [&](const std::string& where) {
      throw ConfigError(space.source.string(), "convention '" + c.name + "': its first value '" +
                                                   c.values[0].name +
                                                   "' must be what the configs use, but it changes " + where);
    };
    if (ConfigNode::parse(library_text, library.string(), overrides, ConfigOverride::File::descriptors)
            .to_json() != library_json)
      fail(library.string());
    for (const std::string& label : labels) {
      if (c.tables.empty() ? false : !contains(c.tables, label)) continue;
      std::vector<ConfigOverride> replaced;
      for (const ConfigOverride& o : overrides)
        if (o.file == ConfigOverride::File::table && o.mode == ConfigOverride::Mode::replace_existing)
          replaced.push_back(o);
      if (replaced.empty()) continue;
      const std::string text = evaluator.config_text(label);
      if (ConfigNode::parse(text, label, replaced, ConfigOverride::File::table).to_json() !=
          ConfigNode::parse(text, label).to_json())
        fail("the config of " + label);
    }
    // An alternative made only of table paths must change something in every table it touches
    // (else the declaration names paths that table does not have).
    for (std::size_t v = 1; v < c.values.size(); ++v) {
      const auto& alternative = c.values[v].overrides;
      if (std::any_of(alternative.begin(), alternative.end(),
                      [](const ConfigOverride& o) { return o.file == ConfigOverride::File::descriptors; }))
        continue;
      for (const std::string& label : labels) {
        const bool touched = std::any_of(c.methods.begin(), c.methods.end(), [&](const std::string& m) {
          return space.methods.at(m).count(label) && c.touches(m, label);
        });
        if (!touched) continue;
        std::vector<int> applied;
        ConfigNode::parse(evaluator.config_text(label), label, alternative, ConfigOverride::File::table,
                          &applied);
        if (std::all_of(applied.begin(), applied.end(), [](int n) { return n == 0; }))
          throw ConfigError(space.source.string(), "convention '" + c.name + "': value '" + c.values[v].name +
                                                       "' touches " + label +
                                                       " but none of its paths exist in its config");
      }
    }
  }
}

std::string assignment_text(const ConventionSpace& space, const std::vector<std::size_t>& dims,
                            const std::vector<int>& values, bool non_default_only) {
  std::string text;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (non_default_only && values[i] == 0) continue;
    const Convention& c = space.conventions[dims[i]];
    text += (text.empty() ? "" : ", ") + c.name + "=" + c.values[static_cast<std::size_t>(values[i])].name;
  }
  return text;
}

nlohmann::json assignment_json(const ConventionSpace& space, const std::vector<std::size_t>& dims,
                               const std::vector<int>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < dims.size(); ++i)
    j[space.conventions[dims[i]].name] =
        space.conventions[dims[i]].values[static_cast<std::size_t>(values[i])].name;
  return j;
}

std::map<std::size_t, int> restrict_to(const std::vector<std::size_t>& dims, const std::vector<int>& values,
                                       const std::vector<std::size_t>& keep) {
  std::map<std::size_t, int> out;
  for (std::size_t i = 0; i < dims.size(); ++i)
    if (std::find(keep.begin(), keep.end(), dims[i]) != keep.end()) out[dims[i]] = values[i];
  return out;
}

std::string number(const std::optional<double>& v) { return v ? format_number(*v, 3) : "n/a"; }

std::string escape_latex(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '%' || c == '&' || c == '#' || c == '$') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

ExplainReport run_explain(const ExplainOptions& options, const RunOptions& base, Workspace& workspace) {
  const auto start = std::chrono::steady_clock::now();
  ConventionSpace space = ConventionSpace::load(options.conventions);
  if (options.search) space.search = *options.search;
  const std::vector<std::string> labels = options.labels.empty() ? space.tables : options.labels;
  for (const auto& label : labels) catalogue_entry(label);
  Evaluator evaluator(space, options, base, workspace);
  check_defaults(space, labels, base, evaluator);

  // Baselines: every table as its config says, and verify's reading of its published cells.
  std::vector<ExplainCell> cells;
  std::map<std::string, nlohmann::json> baselines;
  for (const std::string& label : labels) {
    const nlohmann::json& record = evaluator.record(label, "", {});
    if (record.contains("error"))
      throw ExperimentFailedError(label + ": the baseline run failed: " + record["error"].get<std::string>());
    baselines[label] = record;
    VerifyReport report;
    verify_record(record, report);
    for (VerifyCell& cell : report.cells) {
      ExplainCell e;
      e.method = space.method_of(label, cell.row, cell.key);
      e.cell = std::move(cell);
      cells.push_back(std::move(e));
    }
  }
  auto comparable = [&](const ExplainCell& e) {
    return e.cell.status == VerifyStatus::pass || e.cell.status == VerifyStatus::fail ||
           (options.include_stand_ins && e.cell.status == VerifyStatus::stand_in && e.cell.tolerance);
  };
  auto to_explain = [&](const ExplainCell& e) {
    return !e.method.empty() && comparable(e) && !e.cell.within_tolerance;
  };

  // Joint fit per method over all its comparable cells in the explained tables.
  std::map<std::string, JointFit> joints;
  int evaluations = 0;
  for (const std::string& method : space.method_order) {
    std::vector<const ExplainCell*> mine;
    for (const auto& e : cells)
      if (e.method == method && comparable(e)) mine.push_back(&e);
    if (mine.empty()) continue;
    std::set<std::string> tables;
    for (const auto* e : mine) tables.insert(e->cell.label);
    JointFit fit;
    fit.method = method;
    fit.cells_total = static_cast<int>(mine.size());
    for (std::size_t d : space.of_method(method))
      if (std::any_of(tables.begin(), tables.end(),
                      [&](const std::string& l) { return space.conventions[d].touches(method, l); }))
        fit.dims.push_back(d);
    std::vector<int> counts;
    for (std::size_t d : fit.dims) counts.push_back(static_cast<int>(space.conventions[d].values.size()));
    log_info(fmt::format("[explain] {}: joint fit over {} cells in {} tables, {} conventions", method,
                         mine.size(), tables.size(), fit.dims.size()));
    fit.result = search_combinations(counts, space.search, [&](const std::vector<int>& values) {
      SearchScore score;
      for (const std::string& label : tables) {
        const nlohmann::json& record =
            evaluator.record(label, method, restrict_to(fit.dims, values, space.touching(method, label)));
        for (const auto* e : mine)
          if (e->cell.label == label)
            add_to_score(score, e->cell,
                         record.contains("error") ? std::nullopt : cell_value(record, e->cell));
      }
      return score;
    });
    evaluations += fit.result.evaluations;
    joints[method] = std::move(fit);
  }

  // Nearest combination per cell that does not reproduce.
  for (ExplainCell& e : cells) {
    if (!to_explain(e)) continue;
    e.searched = true;
    e.dims = space.touching(e.method, e.cell.label);
    std::vector<int> counts;
    for (std::size_t d : e.dims) counts.push_back(static_cast<int>(space.conventions[d].values.size()));
    e.nearest = search_combinations(counts, space.search, [&](const std::vector<int>& values) {
      const nlohmann::json& record =
          evaluator.record(e.cell.label, e.method, restrict_to(e.dims, values, e.dims));
      SearchScore score;
      add_to_score(score, e.cell, record.contains("error") ? std::nullopt : cell_value(record, e.cell));
      return score;
    });
    evaluations += e.nearest->evaluations;
    const nlohmann::json& best =
        evaluator.record(e.cell.label, e.method, restrict_to(e.dims, e.nearest->best, e.dims));
    if (!best.contains("error")) e.nearest_value = cell_value(best, e.cell);
  }

  // Verdicts.
  for (ExplainCell& e : cells) {
    const VerifyCell& c = e.cell;
    if (c.status == VerifyStatus::pass) {
      e.explanation = "reproduced";
      e.explanation_text = "reproduced";
      continue;
    }
    if (!comparable(e)) {
      e.explanation = "not compared";
      continue;
    }
    if (e.method.empty()) {
      e.explanation = "no method";
      e.explanation_text = "not searched: conventions.yaml assigns this row to no method";
      continue;
    }
    if (c.within_tolerance) {  // a stand-in within tolerance: nothing to explain
      e.explanation = "reproduced";
      e.explanation_text = "within tolerance on a stand-in";
      continue;
    }
    const JointFit& fit = joints.at(e.method);
    const nlohmann::json& joint = evaluator.record(
        c.label, e.method, restrict_to(fit.dims, fit.result.best, space.touching(e.method, c.label)));
    const std::optional<double> joint_value = joint.contains("error") ? std::nullopt : cell_value(joint, c);
    const std::string joint_text = assignment_text(space, fit.dims, fit.result.best, true);
    if (joint_value && std::abs(*joint_value - *c.published) <= c.tolerance.value_or(0) + 1e-12) {
      e.explanation = "explained_jointly";
      e.explanation_text = "explained by {" + joint_text + "} (joint fit of " + e.method + ")";
    } else if (e.nearest_value &&
               std::abs(*e.nearest_value - *c.published) <= c.tolerance.value_or(0) + 1e-12) {
      e.explanation = "explained_cellwise";
      e.explanation_text =
          "explained by {" + assignment_text(space, e.dims, e.nearest->best, true) + "} (this cell only)";
    } else {
      e.explanation = "unexplained";
      e.explanation_text = "unexplained within the declared space";
    }
    if (c.status == VerifyStatus::stand_in)
      e.explanation_text += " [stand-in: " + c.dataset + " for " + c.role + "]";
  }

  // --- JSON
  ExplainReport report;
  nlohmann::json json = {{"label", "tab:explain"},
                         {"conventions_file", space.source.string()},
                         {"labels", labels},
                         {"include_stand_ins", options.include_stand_ins}};
  nlohmann::json space_json = nlohmann::json::array();
  for (const Convention& c : space.conventions) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& v : c.values)
      values.push_back({{"name", v.name}, {"text", v.text}, {"overrides", to_json(v.overrides)}});
    space_json.push_back({{"name", c.name},
                          {"text", c.text},
                          {"methods", c.methods},
                          {"tables", c.tables},
                          {"values", values}});
  }
  json["space"] = space_json;
  json["cells"] = nlohmann::json::array();
  for (const ExplainCell& e : cells) {
    const VerifyCell& c = e.cell;
    nlohmann::json j = {{"label", c.label},
                        {"dataset", c.role},
                        {"role", c.role},
                        {"filled_by", c.dataset},
                        {"row", c.row},
                        {"key", c.key},
                        {"method", e.method},
                        {"published", c.published ? nlohmann::json(*c.published) : nlohmann::json()},
                        {"reproduced", c.reproduced ? nlohmann::json(*c.reproduced) : nlohmann::json()},
                        {"tolerance", c.tolerance ? nlohmann::json(*c.tolerance) : nlohmann::json()},
                        {"status", to_string(c.status)},
                        {"explanation", e.explanation},
                        {"explanation_text", e.explanation_text},
                        {"nearest", nullptr}};
    if (e.searched && e.nearest) {
      const double delta =
          e.nearest_value ? *e.nearest_value - *c.published : std::numeric_limits<double>::quiet_NaN();
      j["nearest"] = {
          {"conventions", assignment_json(space, e.dims, e.nearest->best)},
          {"value", e.nearest_value ? nlohmann::json(*e.nearest_value) : nlohmann::json()},
          {"delta", e.nearest_value ? nlohmann::json(delta) : nlohmann::json()},
          {"within_tolerance", e.nearest_value && std::abs(delta) <= c.tolerance.value_or(0) + 1e-12},
          {"evaluations", e.nearest->evaluations},
          {"exhaustive", e.nearest->exhaustive}};
    }
    json["cells"].push_back(j);
  }
  json["joint"] = nlohmann::json::object();
  for (const auto& [method, fit] : joints) {
    nlohmann::json ties = nlohmann::json::array();
    for (const auto& [values, score] : fit.result.ties)
      ties.push_back(assignment_json(space, fit.dims, values));
    json["joint"][method] = {{"conventions", assignment_json(space, fit.dims, fit.result.best)},
                             {"changed", assignment_text(space, fit.dims, fit.result.best, true)},
                             {"cells_within", fit.cells_total - fit.result.best_score.misses},
                             {"cells_total", fit.cells_total},
                             {"distance", fit.result.best_score.distance},
                             {"default",
                              {{"cells_within", fit.cells_total - fit.result.default_score.misses},
                               {"cells_total", fit.cells_total},
                               {"distance", fit.result.default_score.distance}}},
                             {"equal_scoring", ties},
                             {"evaluations", fit.result.evaluations},
                             {"exhaustive", fit.result.exhaustive}};
  }
  report.evaluations = evaluations;
  report.table_runs = evaluator.runs();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int to_search = 0;
  for (const auto& e : cells) to_search += e.searched;
  json["search"] = {{"settings",
                     {{"exhaustive_limit", space.search.exhaustive_limit},
                      {"restarts", space.search.restarts},
                      {"max_sweeps", space.search.max_sweeps},
                      {"max_evaluations", space.search.max_evaluations},
                      {"seed", space.search.seed},
                      {"search_when_defaults_fit", space.search.search_when_defaults_fit}}},
                    {"cells_searched", to_search},
                    {"evaluations", report.evaluations},
                    {"table_runs", report.table_runs},
                    {"seconds", report.seconds}};
  int compared = 0;
  for (const auto& e : cells) compared += comparable(e);
  json["summary"] =
      compared == 0 ? "nothing to explain: no published cell was compared (every column holds the built-in "
                      "synthetic benchmark or a stand-in; a config with planted values and `published_on`, "
                      "or --include-stand-ins, gives the search something to fit)"
                    : fmt::format("{} compared cells, {} searched", compared, to_search);
  report.json = json;

  // --- Markdown
  std::string md = "# paper_repro explain\n\n" + json["summary"].get<std::string>() + ".\n\n";
  md += fmt::format("Search: {} combinations scored, {} table runs, {:.1f} s (conventions: `{}`).\n\n",
                    report.evaluations, report.table_runs, report.seconds, space.source.string());
  if (!joints.empty()) {
    md += "## Joint fit per method (one combination for all of the method's cells)\n\n";
    md +=
        "| method | cells within tolerance | with the defaults | conventions changed "
        "|\n|---|---:|---:|---|\n";
    for (const auto& [method, fit] : joints) {
      const std::string changed = assignment_text(space, fit.dims, fit.result.best, true);
      md += fmt::format("| {} | {} / {} | {} / {} | {} |\n", method,
                        fit.cells_total - fit.result.best_score.misses, fit.cells_total,
                        fit.cells_total - fit.result.default_score.misses, fit.cells_total,
                        changed.empty() ? "(none: the defaults fit best)" : changed);
    }
    md += "\n";
  }
  md +=
      "## Cells\n\n| table | dataset | row | value | published | reproduced | tol. | nearest | Δ | verdict "
      "|\n";
  md += "|---|---|---|---|---:|---:|---:|---:|---:|---|\n";
  for (const ExplainCell& e : cells) {
    const VerifyCell& c = e.cell;
    if (e.explanation == "not compared" && !e.searched) continue;
    std::string verdict = e.explanation_text;
    if (e.searched && e.nearest)
      verdict += "; nearest {" + assignment_text(space, e.dims, e.nearest->best, true) + "}";
    for (char& ch : verdict)
      if (ch == '|') ch = '/';
    md += fmt::format(
        "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", c.label,
        c.dataset == c.role ? c.role : c.role + " (" + c.dataset + ")", c.row, c.key, number(c.published),
        number(c.reproduced), c.tolerance_text, e.searched ? number(e.nearest_value) : "",
        e.searched && e.nearest_value ? format_number(*e.nearest_value - *c.published, 3, true) : "",
        verdict);
  }
  report.markdown = md;

  // --- LaTeX table: the joint fit per method, then every searched cell.
  Table table;
  table.label = "tab:explain";
  table.caption =
      "Convention search (not in the paper): per method, the one combination of the declared open "
      "conventions "
      "that fits most of its published cells within tolerance, and per cell that does not reproduce, the "
      "nearest "
      "combination. " +
      escape_latex(json["summary"].get<std::string>()) + ".";
  table.columns = {Column{"method / cell", {}, "l", false}, Column{"published", {}, "c", false},
                   Column{"reproduced", {}, "c", false},    Column{"nearest", {}, "c", false},
                   Column{"within", {}, "c", false},        Column{"conventions", {}, "p{5.5cm}", false}};
  for (const auto& [method, fit] : joints) {
    Row row;
    const std::string changed = assignment_text(space, fit.dims, fit.result.best, true);
    row.cells = {Cell::text(escape_latex(method) + " (joint)"),
                 Cell::text(""),
                 Cell::text(""),
                 Cell::text(""),
                 Cell::text(fmt::format("{}/{} (defaults {}/{})",
                                        fit.cells_total - fit.result.best_score.misses, fit.cells_total,
                                        fit.cells_total - fit.result.default_score.misses, fit.cells_total)),
                 Cell::text(escape_latex(changed.empty() ? "defaults" : changed))};
    table.rows.push_back(row);
  }
  if (!joints.empty()) table.midrule_after.push_back(static_cast<int>(table.rows.size()) - 1);
  for (const ExplainCell& e : cells) {
    if (!e.searched) continue;
    const VerifyCell& c = e.cell;
    Row row;
    const bool within =
        e.nearest_value && std::abs(*e.nearest_value - *c.published) <= c.tolerance.value_or(0) + 1e-12;
    row.cells = {Cell::text(escape_latex(c.label + " " + c.role + " " + c.row + " " + c.key)),
                 Cell::text(number(c.published)),
                 Cell::text(number(c.reproduced)),
                 Cell::text(number(e.nearest_value)),
                 Cell::text(within ? "yes" : "no"),
                 Cell::text(escape_latex(assignment_text(space, e.dims, e.nearest->best, true)))};
    table.rows.push_back(row);
  }
  if (table.rows.empty())
    table.rows.push_back(Row{{Cell::text(escape_latex(json["summary"].get<std::string>())), Cell::text(""),
                              Cell::text(""), Cell::text(""), Cell::text(""), Cell::text("")},
                             ""});
  report.table = std::move(table);
  return report;
}

}  // namespace pr
