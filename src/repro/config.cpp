#include "repro/config.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/errors.h"

namespace pr {

// Shared by every ConfigNode of one document, so a key read through one copy of a node counts
// as known for reject_unknown() called through another.
struct ConfigNode::State {
  std::string source;
  std::mutex mutex;
  std::map<std::string, std::set<std::string>> looked_up;  // mapping path → keys asked for
};

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string line_suffix(const YAML::Mark& mark) {
  if (mark.is_null()) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

[[noreturn]] void throw_at(const std::string& source, const std::string& path, const std::string& reason,
                           const YAML::Mark& mark) {
  const std::string where = path.empty() ? "" : "key '" + path + "': ";
  throw ConfigError(source, where + reason + line_suffix(mark));
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "an empty value";
    case YAML::NodeType::Undefined:
      return "nothing";
    case YAML::NodeType::Scalar:
      break;
  }
  return "'" + node.Scalar() + "'";
}

std::string strip_plus(const std::string& text) {
  return text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+' ? text.substr(1) : text;
}

std::optional<std::int64_t> parse_int(const std::string& raw) {
  const std::string text = strip_plus(raw);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

// YAML 1.2 core schema floats: decimal/scientific, .inf/-.inf, .nan. (from_chars' own "inf" and
// "nan" spellings are plain strings in YAML.)
std::optional<double> parse_double(const std::string& raw) {
  const std::string text = strip_plus(raw);
  const std::string low = lower(text);
  if (low == ".inf") return std::numeric_limits<double>::infinity();
  if (low == "-.inf") return -std::numeric_limits<double>::infinity();
  if (low == ".nan") return std::numeric_limits<double>::quiet_NaN();
  const std::size_t first = !text.empty() && text[0] == '-' ? 1 : 0;
  if (first >= text.size() ||
      !(std::isdigit(static_cast<unsigned char>(text[first])) || text[first] == '.')) {
    return std::nullopt;
  }
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<bool> parse_bool(const std::string& text) {
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  return std::nullopt;
}

std::optional<YAML::Node> find_child(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return std::nullopt;
}

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// yaml-cpp 0.7 keeps the first of two equal keys silently; a duplicated key in a config is a bug.
void reject_duplicate_keys(const YAML::Node& node, const std::string& source, const std::string& path) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
      if (!it->first.IsScalar()) throw_at(source, path, "mapping keys must be plain names", it->first.Mark());
      if (!seen.insert(key).second)
        throw_at(source, child_path(path, key), "duplicate key", it->first.Mark());
      reject_duplicate_keys(it->second, source, child_path(path, key));
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      reject_duplicate_keys(node[i], source, path + "[" + std::to_string(i) + "]");
    }
  }
}

nlohmann::json node_to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json object = nlohmann::json::object();
      for (auto it = node.begin(); it != node.end(); ++it)
        object[it->first.Scalar()] = node_to_json(it->second);
      return object;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json array = nlohmann::json::array();
      for (std::size_t i = 0; i < node.size(); ++i) array.push_back(node_to_json(node[i]));
      return array;
    }
    case YAML::NodeType::Scalar: {
      const std::string& text = node.Scalar();
      if (node.Tag() == "!") return text;  // quoted in the file: the author meant a string
      if (const auto i = parse_int(text)) return *i;
      if (const auto d = parse_double(text); d && std::isfinite(*d)) return *d;
      if (const auto b = parse_bool(text)) return *b;
      return text;
    }
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return nullptr;
}

// --- Overrides (ConfigOverride) ---

struct PathSegment {
  enum class Kind { key, index, wildcard } kind = Kind::key;
  std::string key;
  std::size_t index = 0;
};

std::vector<PathSegment> parse_path(const std::string& path, const std::string& source) {
  std::vector<PathSegment> segments;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) -> void {
    throw ConfigError(source, "path '" + path + "': " + why);
  };
  if (path.empty()) bad("empty path");
  bool expect_key = true;  // at the start and after a '.'
  while (i < path.size()) {
    const char c = path[i];
    if (c == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) bad("unclosed '['");
      const std::string inside = path.substr(i + 1, close - i - 1);
      PathSegment segment;
      if (inside == "*") {
        segment.kind = PathSegment::Kind::wildcard;
      } else {
        const auto index = parse_int(inside);
        if (!index || *index < 0) bad("'[" + inside + "]' is not a list index (a number or *)");
        segment.kind = PathSegment::Kind::index;
        segment.index = static_cast<std::size_t>(*index);
      }
      segments.push_back(segment);
      i = close + 1;
      expect_key = false;
    } else if (c == '.') {
      if (expect_key) bad("empty key");
      ++i;
      expect_key = true;
    } else {
      if (!expect_key) bad("expected '.' or '[' after '" + path.substr(0, i) + "'");
      PathSegment segment;
      if (c == '"') {
        const std::size_t close = path.find('"', i + 1);
        if (close == std::string::npos) bad("unclosed '\"'");
        segment.key = path.substr(i + 1, close - i - 1);
        i = close + 1;
      } else {
        const std::size_t end = path.find_first_of(".[", i);
        segment.key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
        i = end == std::string::npos ? path.size() : end;
        if (segment.key == "*") segment.kind = PathSegment::Kind::wildcard;
      }
      if (segment.kind == PathSegment::Kind::key && segment.key.empty()) bad("empty key");
      segments.push_back(segment);
      expect_key = false;
    }
  }
  if (expect_key) bad("ends with '.'");
  return segments;
}

// Applies `value` at segments[at..] below `node`; returns how many values were written. A part of
// the path that does not exist is an error in Mode::set and skipped otherwise.
int apply_segments(YAML::Node node, const std::vector<PathSegment>& segments, std::size_t at,
                   const YAML::Node& value, ConfigOverride::Mode mode, const std::string& where) {
  const PathSegment& segment = segments[at];
  const bool last = at + 1 == segments.size();
  auto missing = [&](const std::string& why) -> int {
    if (mode == ConfigOverride::Mode::set) throw ConfigError(where, why);
    return 0;
  };
  int written = 0;
  switch (segment.kind) {
    case PathSegment::Kind::key: {
      if (!node.IsMap())
        return missing("'" + segment.key + "' is looked up in " + describe(node) + ", not a mapping");
      auto child = find_child(node, segment.key);
      if (last) {
        if (!child && mode == ConfigOverride::Mode::replace_existing) return 0;
        node[segment.key] = YAML::Clone(value);
        return 1;
      }
      if (!child) return missing("no key '" + segment.key + "'");
      return apply_segments(*child, segments, at + 1, value, mode, where);
    }
    case PathSegment::Kind::index: {
      if (!node.IsSequence())
        return missing("[" + std::to_string(segment.index) + "] is looked up in " + describe(node) +
                       ", not a list");
      if (segment.index >= node.size())
        return missing("list index " + std::to_string(segment.index) + " is out of range (" +
                       std::to_string(node.size()) + " entries)");
      if (last) {
        node[segment.index] = YAML::Clone(value);
        return 1;
      }
      return apply_segments(node[segment.index], segments, at + 1, value, mode, where);
    }
    case PathSegment::Kind::wildcard: {
      std::vector<YAML::Node> children;
      if (node.IsMap()) {
        for (auto it = node.begin(); it != node.end(); ++it) children.push_back(it->second);
      } else if (node.IsSequence()) {
        for (std::size_t i = 0; i < node.size(); ++i) children.push_back(node[i]);
      } else {
        return missing("'*' is applied to " + describe(node) + ", not a mapping or list");
      }
      for (YAML::Node& child : children) {
        if (last) {
          child = YAML::Clone(value);
          ++written;
        } else {
          // Below a wildcard a child without the rest of the path is skipped, not an error.
          written += apply_segments(
              child, segments, at + 1, value,
              mode == ConfigOverride::Mode::set ? ConfigOverride::Mode::set_in_existing : mode, where);
        }
      }
      if (written == 0) return missing("'*' matches nothing");
      return written;
    }
  }
  return written;
}

YAML::Node apply_overrides_to(const YAML::Node& root, const std::string& source_name,
                              const std::vector<ConfigOverride>& overrides, ConfigOverride::File file,
                              std::vector<int>* applied) {
  YAML::Node result = YAML::Clone(root);
  for (const ConfigOverride& override : overrides) {
    if (override.file != file) {
      if (applied) applied->push_back(0);
      continue;
    }
    const std::string where = source_name + ": override " + override.text();
    YAML::Node value;
    try {
      value = YAML::Load(override.value);
    } catch (const YAML::Exception& error) {
      throw ConfigError(where, "the value is not YAML: " + error.msg);
    }
    const auto segments = parse_path(override.path, where);
    const int written = apply_segments(result, segments, 0, value, override.mode, where);
    if (applied) applied->push_back(written);
  }
  return result;
}

}  // namespace

std::string ConfigOverride::text() const {
  return std::string(file == File::descriptors ? "descriptors:" : "") + path + "=" + value;
}

ConfigOverride parse_config_override(const std::string& text) {
  ConfigOverride override;
  // The first '=' outside a quoted key separates the path from the value.
  std::size_t equals = std::string::npos;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size() && equals == std::string::npos; ++i) {
    if (text[i] == '"')
      quoted = !quoted;
    else if (text[i] == '=' && !quoted)
      equals = i;
  }
  if (equals == std::string::npos || equals == 0)
    throw ConfigError("--set", "'" + text +
                                   "': expected <path>=<yaml value>, e.g. aggregation.clusters=8 or "
                                   "descriptors:hks.grid=fixed");
  std::string path = text.substr(0, equals);
  override.value = text.substr(equals + 1);
  if (path.rfind("descriptors:", 0) == 0) {
    override.file = ConfigOverride::File::descriptors;
    path = path.substr(std::string("descriptors:").size());
  } else if (path.rfind("table:", 0) == 0) {
    path = path.substr(std::string("table:").size());
  }
  override.path = path;
  parse_path(override.path, "--set " + text);  // syntax errors now, before anything runs
  return override;
}

nlohmann::json to_json(const std::vector<ConfigOverride>& overrides) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& o : overrides)
    list.push_back({{"file", o.file == ConfigOverride::File::descriptors ? "descriptors" : "table"},
                    {"path", o.path},
                    {"value", o.value}});
  return list;
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& source_name,
                             const std::vector<ConfigOverride>& overrides, ConfigOverride::File file,
                             std::vector<int>* applied) {
  ConfigNode base = parse(text, source_name);
  if (applied) applied->clear();
  const bool any = std::any_of(overrides.begin(), overrides.end(),
                               [&](const ConfigOverride& o) { return o.file == file; });
  if (!any) {
    if (applied) applied->assign(overrides.size(), 0);
    return base;
  }
  YAML::Node root = apply_overrides_to(*base.node_, source_name, overrides, file, applied);
  reject_duplicate_keys(root, source_name, "");
  return ConfigNode(base.state_, std::make_shared<YAML::Node>(root), "");
}

ConfigNode ConfigNode::load_file(const std::filesystem::path& path,
                                 const std::vector<ConfigOverride>& overrides, ConfigOverride::File file) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), "cannot read config file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string(), overrides, file);
}

ConfigNode::ConfigNode(std::shared_ptr<State> state, std::shared_ptr<YAML::Node> node, std::string path)
    : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)) {}

ConfigNode ConfigNode::load_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), "cannot read config file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string());
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& source_name) {
  auto state = std::make_shared<State>();
  state->source = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(source_name, "YAML parse error at line " + std::to_string(error.mark.line + 1) +
                                       ", column " + std::to_string(error.mark.column + 1) + ": " +
                                       error.msg);
  }
  reject_duplicate_keys(root, source_name, "");
  return ConfigNode(std::move(state), std::make_shared<YAML::Node>(root), "");
}

bool ConfigNode::has(const std::string& key) const {
  {
    std::lock_guard lock(state_->mutex);
    state_->looked_up[path_].insert(key);
  }
  return find_child(*node_, key).has_value();
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  if (!node_->IsMap() && !node_->IsNull())
    fail("expected a mapping with key '" + key + "', got " + describe(*node_));
  if (auto child = optional(key)) return *child;
  std::string reason = "required key is missing";
  const auto suggestions = close_matches(key, keys(), 1);
  if (!suggestions.empty()) reason += " (did you mean '" + suggestions[0] + "'?)";
  throw_at(state_->source, child_path(path_, key), reason, node_->Mark());
}

std::optional<ConfigNode> ConfigNode::optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return ConfigNode(state_, std::make_shared<YAML::Node>(*find_child(*node_, key)), child_path(path_, key));
}

bool ConfigNode::is_map() const { return node_->IsMap(); }
bool ConfigNode::is_sequence() const { return node_->IsSequence(); }
bool ConfigNode::is_scalar() const { return node_->IsScalar(); }

std::size_t ConfigNode::size() const {
  if (!node_->IsSequence()) fail("expected a list, got " + describe(*node_));
  return node_->size();
}

ConfigNode ConfigNode::at(std::size_t index) const {
  if (index >= size()) {
    fail("list index " + std::to_string(index) + " is out of range (" + std::to_string(size()) + " entries)");
  }
  const YAML::Node& sequence = *node_;  // const: never let a lookup insert into the document
  return ConfigNode(state_, std::make_shared<YAML::Node>(sequence[index]),
                    path_ + "[" + std::to_string(index) + "]");
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> result;
  if (node_->IsNull()) return result;
  if (!node_->IsMap()) fail("expected a mapping, got " + describe(*node_));
  for (auto it = node_->begin(); it != node_->end(); ++it) result.push_back(it->first.Scalar());
  return result;
}

std::string ConfigNode::as_string() const {
  if (!node_->IsScalar()) fail("expected a string, got " + describe(*node_));
  return node_->Scalar();
}

double ConfigNode::as_double() const {
  if (!node_->IsScalar()) fail("expected a number, got " + describe(*node_));
  const auto value = parse_double(node_->Scalar());
  if (!value) fail("expected a number, got '" + node_->Scalar() + "'");
  return *value;
}

std::int64_t ConfigNode::as_int() const {
  if (!node_->IsScalar()) fail("expected an integer, got " + describe(*node_));
  const auto value = parse_int(node_->Scalar());
  if (!value) fail("expected an integer, got '" + node_->Scalar() + "'");
  return *value;
}

bool ConfigNode::as_bool() const {
  if (!node_->IsScalar()) fail("expected true or false, got " + describe(*node_));
  const auto value = parse_bool(node_->Scalar());
  if (!value) fail("expected true or false, got '" + node_->Scalar() + "'");
  return *value;
}

std::vector<double> ConfigNode::as_doubles() const {
  std::vector<double> values;
  for (std::size_t i = 0, n = size(); i < n; ++i) values.push_back(at(i).as_double());
  return values;
}

std::vector<std::string> ConfigNode::as_strings() const {
  std::vector<std::string> values;
  for (std::size_t i = 0, n = size(); i < n; ++i) values.push_back(at(i).as_string());
  return values;
}

std::string ConfigNode::get_string(const std::string& key, const std::string& fallback) const {
  const auto child = optional(key);
  return child ? child->as_string() : fallback;
}

double ConfigNode::get_double(const std::string& key, double fallback) const {
  const auto child = optional(key);
  return child ? child->as_double() : fallback;
}

std::int64_t ConfigNode::get_int(const std::string& key, std::int64_t fallback) const {
  const auto child = optional(key);
  return child ? child->as_int() : fallback;
}

bool ConfigNode::get_bool(const std::string& key, bool fallback) const {
  const auto child = optional(key);
  return child ? child->as_bool() : fallback;
}

std::string ConfigNode::get_choice(const std::string& key, const std::vector<std::string>& allowed,
                                   const std::string& fallback) const {
  const auto child = optional(key);
  if (!child) return fallback;
  const std::string value = child->as_string();
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return value;
  std::string list;
  for (const auto& option : allowed) list += (list.empty() ? "" : ", ") + option;
  std::string reason = "expected one of " + list + ", got '" + value + "'";
  const auto suggestions = close_matches(value, allowed, 1);
  if (!suggestions.empty()) reason += " (did you mean '" + suggestions[0] + "'?)";
  child->fail(reason);
}

void ConfigNode::reject_unknown() const {
  if (!node_->IsMap()) return;
  std::set<std::string> known;
  {
    std::lock_guard lock(state_->mutex);
    known = state_->looked_up[path_];
  }
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    const std::string key = it->first.Scalar();
    if (known.count(key)) continue;
    const std::vector<std::string> candidates(known.begin(), known.end());
    std::string reason = "unknown key";
    const auto suggestions = close_matches(key, candidates, 1);
    if (!suggestions.empty()) {
      reason += " (did you mean '" + suggestions[0] + "'?)";
    } else if (!candidates.empty()) {
      std::string list;
      for (const auto& candidate : candidates) list += (list.empty() ? "" : ", ") + candidate;
      reason += " (known keys: " + list + ")";
    }
    throw_at(state_->source, child_path(path_, key), reason, it->first.Mark());
  }
}

void ConfigNode::allow(const std::vector<std::string>& keys) const {
  std::lock_guard lock(state_->mutex);
  state_->looked_up[path_].insert(keys.begin(), keys.end());
}

nlohmann::json ConfigNode::to_json() const { return node_to_json(*node_); }

const std::string& ConfigNode::source() const { return state_->source; }

const std::string& ConfigNode::path() const { return path_; }

void ConfigNode::fail(const std::string& reason) const {
  throw_at(state_->source, path_, reason, node_->Mark());
}

std::vector<std::string> close_matches(const std::string& word, const std::vector<std::string>& candidates,
                                       std::size_t max_results) {
  const std::string target = lower(word);
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& candidate : candidates) {
    const std::size_t distance = levenshtein(target, lower(candidate));
    if (distance <= limit) scored.emplace_back(distance, candidate);
  }
  std::sort(scored.begin(), scored.end());
  scored.erase(std::unique(scored.begin(), scored.end()), scored.end());
  std::vector<std::string> result;
  for (std::size_t i = 0; i < scored.size() && i < max_results; ++i) result.push_back(scored[i].second);
  return result;
}

}  // namespace pr
