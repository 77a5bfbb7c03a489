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
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "an empty value";
    case YAML::NodeType::Undefined: return "nothing";
    case YAML::NodeType::Scalar: break;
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
  if (first >= text.size() || !(std::isdigit(static_cast<unsigned char>(text[first])) || text[first] == '.')) {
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
      if (!seen.insert(key).second) throw_at(source, child_path(path, key), "duplicate key", it->first.Mark());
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
      for (auto it = node.begin(); it != node.end(); ++it) object[it->first.Scalar()] = node_to_json(it->second);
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
    case YAML::NodeType::Undefined: break;
  }
  return nullptr;
}

}  // namespace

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
                                       ", column " + std::to_string(error.mark.column + 1) + ": " + error.msg);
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
  if (!node_->IsMap() && !node_->IsNull()) fail("expected a mapping with key '" + key + "', got " + describe(*node_));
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

void ConfigNode::fail(const std::string& reason) const { throw_at(state_->source, path_, reason, node_->Mark()); }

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
