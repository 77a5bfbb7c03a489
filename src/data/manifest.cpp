#include "data/manifest.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "core/fs.h"
#include "core/parallel.h"
#include "core/sha256.h"
#include "mesh/io.h"

namespace pr {
namespace {

// Leading comment block of every manifest: a reader of the file should not need the source.
constexpr const char* kManifestHeader =
    "# paper_repro dataset manifest.\n"
    "#   name            dataset name (folder name under the data root)\n"
    "#   description     where the shapes come from and how the ground truth is defined\n"
    "#   label_kind      what `label` means: 'subject' (FAUST), 'class' (TOSCA), ...\n"
    "#   synthetic       true for the built-in benchmark (no published value applies)\n"
    "#   paper_dataset   which of the paper's datasets this is (written by `data prepare` only)\n"
    "#   reference_id    shape whose vertices the correspondence files index into\n"
    "#   reference_file  reference mesh (OFF, relative) when it is not one of the shapes\n"
    "#   generator       program, version and options that produced these files\n"
    "#   shapes          one entry per processed shape:\n"
    "#     id            unique shape id\n"
    "#     file          processed OFF (centred, area 1), relative to this manifest\n"
    "#     label, split  retrieval label and split (fit / eval / all)\n"
    "#     sha256        checksum of the processed file's bytes (verified on load)\n"
    "#     vertices, faces                 counts of the processed mesh\n"
    "#     correspondence_file, side_file  optional per-vertex integer files (one per line)\n"
    "#     source        raw file the shape was prepared from (informational)\n";

class ManifestReader {
 public:
  explicit ManifestReader(std::filesystem::path path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw DatasetError(path_.string() + ": " + (where.empty() ? "" : where + ": ") + reason);
  }

  // Returns the scalar under `key`, or `fallback` when the key is optional and absent.
  std::string string_at(const YAML::Node& node, const std::string& key, const std::string& where,
                        bool required, const std::string& fallback = "") const {
    const YAML::Node value = node[key];
    if (!value) {
      if (required) fail(where, "missing key '" + key + "'");
      return fallback;
    }
    if (value.IsNull()) return fallback;
    if (!value.IsScalar()) fail(where, "key '" + key + "': expected a scalar");
    return value.Scalar();
  }

  int int_at(const YAML::Node& node, const std::string& key, const std::string& where, bool required) const {
    const std::string text = string_at(node, key, where, required, "0");
    int result = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), result);
    if (ec != std::errc() || end != text.data() + text.size() || result < 0)
      fail(where, "key '" + key + "': expected a non-negative integer, got '" + text + "'");
    return result;
  }

  bool bool_at(const YAML::Node& node, const std::string& key, const std::string& where) const {
    const std::string text = string_at(node, key, where, false, "false");
    if (text == "true") return true;
    if (text == "false") return false;
    fail(where, "key '" + key + "': expected true or false, got '" + text + "'");
  }

 private:
  std::filesystem::path path_;
};

// Strings that YAML 1.1 readers (e.g. PyYAML) would turn into booleans, nulls or numbers are
// double-quoted, so labels like "yes" or "007" survive any reader; yaml-cpp leaves them plain.
bool needs_quotes(const std::string& text) {
  static const std::set<std::string> special = {"y",     "n",  "yes", "no",   "true",
                                                "false", "on", "off", "null", "~"};
  std::string lower;
  for (const char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (text.empty() || special.count(lower) > 0) return true;
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() || lower.rfind("0x", 0) == 0 || lower.rfind(".inf", 1) <= 1 ||
         lower == ".nan";
}

void emit(YAML::Emitter& out, const char* key, const std::string& value) {
  out << YAML::Key << key << YAML::Value;
  if (needs_quotes(value)) out << YAML::DoubleQuoted;
  out << value;
}

}  // namespace

std::vector<int> Manifest::label_indices() const {
  std::set<std::string> unique;
  for (const ShapeEntry& shape : shapes) unique.insert(shape.label);
  std::map<std::string, int> index_of;
  int next = 0;
  for (const std::string& label : unique) index_of[label] = next++;
  std::vector<int> indices;
  indices.reserve(shapes.size());
  for (const ShapeEntry& shape : shapes) indices.push_back(index_of[shape.label]);
  return indices;
}

int Manifest::num_classes() const {
  std::set<std::string> unique;
  for (const ShapeEntry& shape : shapes) unique.insert(shape.label);
  return static_cast<int>(unique.size());
}

Manifest read_manifest(const std::filesystem::path& manifest_path) {
  namespace fs = std::filesystem;
  if (!fs::exists(manifest_path)) throw DatasetError(manifest_path.string() + ": manifest not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(manifest_path.string());
  } catch (const YAML::Exception& e) {
    throw DatasetError(manifest_path.string() + ": invalid YAML: " + e.what());
  }
  const ManifestReader reader(manifest_path);
  if (!root.IsMap()) reader.fail("", "expected a mapping at the top level");

  Manifest manifest;
  manifest.name = reader.string_at(root, "name", "", true);
  manifest.description = reader.string_at(root, "description", "", false);
  manifest.label_kind = reader.string_at(root, "label_kind", "", false);
  manifest.synthetic = reader.bool_at(root, "synthetic", "");
  manifest.paper_dataset = reader.string_at(root, "paper_dataset", "", false);
  manifest.reference_id = reader.string_at(root, "reference_id", "", false);
  manifest.reference_file = reader.string_at(root, "reference_file", "", false);
  manifest.generator = reader.string_at(root, "generator", "", false);

  const YAML::Node shapes = root["shapes"];
  if (!shapes) reader.fail("", "missing key 'shapes'");
  if (!shapes.IsSequence() && !shapes.IsNull()) reader.fail("", "key 'shapes': expected a list");
  std::set<std::string> seen_ids;
  for (std::size_t i = 0; shapes.IsSequence() && i < shapes.size(); ++i) {
    const std::string where = "shapes[" + std::to_string(i) + "]";
    const YAML::Node node = shapes[i];
    if (!node.IsMap()) reader.fail(where, "expected a mapping");
    ShapeEntry entry;
    entry.id = reader.string_at(node, "id", where, true);
    entry.file = reader.string_at(node, "file", where, true);
    entry.label = reader.string_at(node, "label", where, true);
    entry.split = reader.string_at(node, "split", where, false, "all");
    entry.sha256 = reader.string_at(node, "sha256", where, true);
    entry.vertices = reader.int_at(node, "vertices", where, false);
    entry.faces = reader.int_at(node, "faces", where, false);
    entry.correspondence_file = reader.string_at(node, "correspondence_file", where, false);
    entry.side_file = reader.string_at(node, "side_file", where, false);
    entry.source = reader.string_at(node, "source", where, false);
    if (entry.split != "fit" && entry.split != "eval" && entry.split != "all")
      reader.fail(where, "key 'split': expected fit, eval or all, got '" + entry.split + "'");
    if (!seen_ids.insert(entry.id).second) reader.fail(where, "duplicate id '" + entry.id + "'");
    manifest.shapes.push_back(std::move(entry));
  }
  manifest.folder = manifest_path.parent_path();
  return manifest;
}

void write_manifest(const std::filesystem::path& manifest_path, const Manifest& manifest) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit(out, "name", manifest.name);
  emit(out, "description", manifest.description);
  emit(out, "label_kind", manifest.label_kind);
  out << YAML::Key << "synthetic" << YAML::Value << manifest.synthetic;
  if (!manifest.paper_dataset.empty()) emit(out, "paper_dataset", manifest.paper_dataset);
  emit(out, "reference_id", manifest.reference_id);
  emit(out, "reference_file", manifest.reference_file);
  emit(out, "generator", manifest.generator);
  out << YAML::Key << "shapes" << YAML::Value << YAML::BeginSeq;
  for (const ShapeEntry& shape : manifest.shapes) {
    out << YAML::BeginMap;
    emit(out, "id", shape.id);
    emit(out, "file", shape.file);
    emit(out, "label", shape.label);
    emit(out, "split", shape.split);
    emit(out, "sha256", shape.sha256);
    out << YAML::Key << "vertices" << YAML::Value << shape.vertices;
    out << YAML::Key << "faces" << YAML::Value << shape.faces;
    if (!shape.correspondence_file.empty()) emit(out, "correspondence_file", shape.correspondence_file);
    if (!shape.side_file.empty()) emit(out, "side_file", shape.side_file);
    if (!shape.source.empty()) emit(out, "source", shape.source);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  if (!out.good()) throw DatasetError(manifest_path.string() + ": cannot emit YAML: " + out.GetLastError());
  std::string text = kManifestHeader;
  text += out.c_str();
  text += "\n";
  write_file_atomic(manifest_path, text);
}

std::vector<ManifestProblem> check_manifest_files(const Manifest& manifest) {
  namespace fs = std::filesystem;
  const fs::path manifest_path = manifest.folder / "manifest.yaml";
  std::vector<std::string> found(manifest.shapes.size());
  parallel_for(manifest.shapes.size(), [&](std::size_t i) {
    const ShapeEntry& shape = manifest.shapes[i];
    const std::string where =
        " (shapes[" + std::to_string(i) + "] '" + shape.id + "' of " + manifest_path.string() + ")";
    const auto regular_file = [&](const fs::path& path, const std::string& what) {
      std::error_code ec;
      const fs::file_status status = fs::status(path, ec);
      if (!fs::exists(status))
        found[i] = path.string() + ": " + what + " missing" + where;
      else if (fs::is_directory(status))
        found[i] = path.string() + ": " + what + " is a directory, not a file" + where;
      else if (!fs::is_regular_file(status))
        found[i] = path.string() + ": " + what + " is not a regular file" + where;
      return found[i].empty();
    };
    const fs::path mesh = manifest.mesh_path(shape);
    if (!regular_file(mesh, "mesh")) return;
    std::string actual;
    try {
      actual = sha256_file(mesh);
    } catch (const DatasetError& error) {
      found[i] = error.what() + where;
      return;
    }
    if (actual != shape.sha256) {
      found[i] = mesh.string() + ": checksum mismatch: manifest says " + shape.sha256 + ", file has " +
                 actual + where;
      return;
    }
    if (!shape.correspondence_file.empty() &&
        !regular_file(manifest.folder / shape.correspondence_file, "correspondence file"))
      return;
    if (!shape.side_file.empty()) regular_file(manifest.folder / shape.side_file, "side file");
  });
  std::vector<ManifestProblem> problems;
  for (std::size_t i = 0; i < found.size(); ++i)
    if (!found[i].empty()) problems.push_back({i, found[i]});
  return problems;
}

void drop_shapes(Manifest& manifest, const std::vector<ManifestProblem>& problems) {
  std::vector<bool> drop(manifest.shapes.size(), false);
  for (const ManifestProblem& problem : problems) {
    if (problem.index >= drop.size() || drop[problem.index]) continue;
    drop[problem.index] = true;
    manifest.skipped.push_back("shapes[" + std::to_string(problem.index) + "] '" +
                               manifest.shapes[problem.index].id + "': " + problem.message);
  }
  std::vector<ShapeEntry> kept;
  for (std::size_t i = 0; i < manifest.shapes.size(); ++i)
    if (!drop[i]) kept.push_back(std::move(manifest.shapes[i]));
  manifest.shapes = std::move(kept);
}

TriMesh load_shape(const Manifest& manifest, std::size_t index) {
  if (index >= manifest.shapes.size())
    throw DatasetError(manifest.name + ": shape index " + std::to_string(index) + " out of range (" +
                       std::to_string(manifest.shapes.size()) + " shapes)");
  const ShapeEntry& shape = manifest.shapes[index];
  const std::filesystem::path path = manifest.mesh_path(shape);
  if (!std::filesystem::exists(path))
    throw DatasetError(path.string() + ": missing (listed in the manifest of '" + manifest.name +
                       "'; re-run data prepare)");
  const std::string actual = sha256_file(path);
  if (actual != shape.sha256)
    throw DatasetError(path.string() + ": checksum mismatch: manifest says " + shape.sha256 + ", file has " +
                       actual);
  return load_mesh(path);
}

std::vector<int> read_vertex_ints(const std::filesystem::path& path, int expected_count) {
  std::ifstream in(path);
  if (!in) throw DatasetError(path.string() + ": cannot open per-vertex file");
  std::vector<int> values;
  if (expected_count > 0) values.reserve(static_cast<std::size_t>(expected_count));
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;  // tolerate blank lines (e.g. a trailing one)
    const auto last = line.find_last_not_of(" \t\r");
    int value = 0;
    const char* begin = line.data() + first;
    const char* end = line.data() + last + 1;
    const auto [stop, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || stop != end)
      throw DatasetError(path.string() + ": line " + std::to_string(line_number) +
                         ": expected one integer, got '" + line.substr(first, last + 1 - first) + "'");
    values.push_back(value);
  }
  if (expected_count >= 0 && static_cast<int>(values.size()) != expected_count)
    throw DatasetError(path.string() + ": expected " + std::to_string(expected_count) +
                       " values (one per vertex), found " + std::to_string(values.size()));
  return values;
}

void write_vertex_ints(const std::filesystem::path& path, const std::vector<int>& values) {
  std::string text;
  text.reserve(values.size() * 6);
  for (const int value : values) {
    text += std::to_string(value);
    text += '\n';
  }
  write_file_atomic(path, text);
}

}  // namespace pr
