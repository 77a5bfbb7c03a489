// The pipeline every dataset goes through: each raw shape read, validated, normalised and written
// as OFF; the ground truth; the manifest last. Also the file-finding and naming helpers the
// recipes share.
#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "core/errors.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "data/prepare/internal.h"
#include "data/raw_readers.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "mesh/validate.h"

#ifndef PR_VERSION_STRING
#define PR_VERSION_STRING "unknown"
#endif

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;
namespace {

struct PreparedShape {
  ShapeEntry entry;
  int raw_vertex_count = 0;
  // Raw vertex index of every kept vertex (validation may drop unreferenced vertices and small
  // components, which shifts the numbering that the ground truth relies on).
  std::vector<int> raw_index;
  // Remeshed shapes: template vertex → processed vertex (−1 = removed by validation).
  std::vector<int> template_map;
};

TriMesh read_raw(const RawShape& raw) {
  switch (raw.format) {
    case RawFormat::tosca_mat:
      return read_tosca_mat(raw.source);
    case RawFormat::tosca_ascii:
      return read_tosca_ascii(raw.source, raw.triangles);
    case RawFormat::mesh_file:
      break;
  }
  return read_mesh(raw.source);
}

int raw_index_of(const PreparedShape& shape, std::size_t kept_vertex) {
  return shape.raw_index.empty() ? static_cast<int>(kept_vertex) : shape.raw_index[kept_vertex];
}

}  // namespace

PreparedMesh prepare_mesh(TriMesh raw, const std::string& source, bool normalize) {
  PreparedMesh prepared;
  prepared.raw_vertex_count = raw.num_vertices();
  ValidationOptions validation;
  validation.components = ComponentPolicy::keep_largest;
  prepared.report = validate_mesh(raw, source, validation);
  for (const std::string& warning : prepared.report.warnings) log_warning(warning);
  prepared.raw_index = prepared.report.kept_vertices;
  if (normalize) center_and_normalize_area(raw);
  prepared.mesh = std::move(raw);
  return prepared;
}

PreparedMesh prepare_mesh_file(const fs::path& path, bool normalize) {
  return prepare_mesh(read_mesh(path), path.string(), normalize);
}

namespace {

// Template vertex → processed vertex, following the vertices validation kept.
std::vector<int> template_map_after_validation(const PreparedShape& prepared,
                                               const std::vector<int>& raw_targets) {
  std::vector<int> kept_of_raw(static_cast<std::size_t>(prepared.raw_vertex_count), -1);
  for (int v = 0; v < prepared.entry.vertices; ++v) {
    const int raw_index = raw_index_of(prepared, static_cast<std::size_t>(v));
    if (raw_index >= 0) kept_of_raw[static_cast<std::size_t>(raw_index)] = v;
  }
  std::vector<int> map(raw_targets.size());
  for (std::size_t t = 0; t < raw_targets.size(); ++t)
    map[t] = kept_of_raw[static_cast<std::size_t>(raw_targets[t])];
  return map;
}

PreparedShape prepare_one(const RawShape& raw, const fs::path& dataset_dir) {
  PreparedMesh processed = prepare_mesh(read_raw(raw), raw.source.string());
  TriMesh& mesh = processed.mesh;
  PreparedShape prepared;
  prepared.raw_vertex_count = processed.raw_vertex_count;
  if (processed.removed_vertices())
    prepared.raw_index = std::move(processed.raw_index);  // else identity, implicit

  ShapeEntry& entry = prepared.entry;
  entry.id = raw.id;
  entry.file = "meshes/" + raw.id + ".off";
  entry.label = raw.label;
  entry.split = "all";
  const fs::path mesh_path = dataset_dir / entry.file;
  write_off(mesh_path, mesh);
  entry.sha256 = sha256_file(mesh_path);
  entry.vertices = mesh.num_vertices();
  entry.faces = mesh.num_faces();
  entry.source = raw.source.string();
  if (!raw.vts.empty())
    prepared.template_map =
        template_map_after_validation(prepared, read_vts(raw.vts, prepared.raw_vertex_count, raw.source));
  return prepared;
}

// Ground truth by shared raw numbering: vertex j of a shape corresponds to the reference vertex
// that has the same raw index (−1 when that vertex was removed from the reference).
void write_shared_topology_gt(std::vector<PreparedShape>& shapes, const std::vector<RawShape>& raws,
                              const fs::path& dataset_dir) {
  std::map<std::string, std::size_t> index_of_id;
  for (std::size_t i = 0; i < shapes.size(); ++i) index_of_id[shapes[i].entry.id] = i;
  std::map<std::string, std::vector<int>> reference_lookup;  // raw index → reference vertex
  std::set<std::string> warned_missing;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const std::string& reference_id = raws[i].reference_id;
    if (reference_id.empty()) continue;
    const auto ref = index_of_id.find(reference_id);
    if (ref == index_of_id.end()) {
      if (warned_missing.insert(reference_id).second)
        log_warning("reference shape '" + reference_id +
                    "' not found: no ground truth for shapes labelled '" + raws[i].label + "'");
      continue;
    }
    const PreparedShape& reference = shapes[ref->second];
    PreparedShape& shape = shapes[i];
    if (shape.raw_vertex_count != reference.raw_vertex_count) {
      log_warning(shape.entry.source + ": " + std::to_string(shape.raw_vertex_count) +
                  " raw vertices but reference '" + reference_id + "' has " +
                  std::to_string(reference.raw_vertex_count) + ": no shared numbering, no ground truth");
      continue;
    }
    auto [lookup, inserted] = reference_lookup.try_emplace(reference_id);
    if (inserted) {
      lookup->second.assign(static_cast<std::size_t>(reference.raw_vertex_count), -1);
      for (int v = 0; v < reference.entry.vertices; ++v) {
        const int raw_index = raw_index_of(reference, static_cast<std::size_t>(v));
        if (raw_index >= 0) lookup->second[static_cast<std::size_t>(raw_index)] = v;
      }
    }
    std::vector<int> correspondence(static_cast<std::size_t>(shape.entry.vertices), -1);
    for (std::size_t v = 0; v < correspondence.size(); ++v) {
      const int raw_index = raw_index_of(shape, v);
      if (raw_index >= 0) correspondence[v] = lookup->second[static_cast<std::size_t>(raw_index)];
    }
    shape.entry.correspondence_file = "gt/" + shape.entry.id + ".txt";
    write_vertex_ints(dataset_dir / shape.entry.correspondence_file, correspondence);
  }
}

// Remeshed datasets: every .vts must have the dataset's template size T (the most common line
// count); then vts/<id>.txt (template → shape) and gt/<id>.txt (shape → template) are written.
void write_template_gt(std::vector<PreparedShape>& shapes, const std::vector<RawShape>& raws,
                       const fs::path& dataset_dir) {
  std::map<std::size_t, std::size_t> frequency;  // line count → number of files
  for (const PreparedShape& shape : shapes) ++frequency[shape.template_map.size()];
  std::size_t template_size = 0, best = 0;
  for (const auto& [size, count] : frequency)
    if (count > best) template_size = size, best = count;
  std::size_t example = 0;
  while (shapes[example].template_map.size() != template_size) ++example;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].template_map.size() != template_size)
      throw DatasetError(raws[i].vts.string() + ": " + std::to_string(shapes[i].template_map.size()) +
                         " vertex indices, but " + raws[example].vts.filename().string() + " and " +
                         std::to_string(best - 1) + " other .vts files have " +
                         std::to_string(template_size) + " (one line per template vertex)");
  for (PreparedShape& shape : shapes) {
    std::vector<int> template_of_vertex(static_cast<std::size_t>(shape.entry.vertices), -1);
    for (std::size_t t = shape.template_map.size(); t-- > 0;)  // descending: the smallest t wins
      if (shape.template_map[t] >= 0)
        template_of_vertex[static_cast<std::size_t>(shape.template_map[t])] = static_cast<int>(t);
    write_vertex_ints(dataset_dir / ("vts/" + shape.entry.id + ".txt"), shape.template_map);
    shape.entry.correspondence_file = "gt/" + shape.entry.id + ".txt";
    write_vertex_ints(dataset_dir / shape.entry.correspondence_file, template_of_vertex);
  }
}

// Returns the manifest path, or nullopt when the dataset must be (re)built.
std::optional<fs::path> existing_manifest(const fs::path& dataset_dir, const PrepareOptions& options) {
  const fs::path manifest_path = dataset_dir / "manifest.yaml";
  if (!fs::exists(manifest_path)) return std::nullopt;
  if (!options.overwrite) {
    log_info(manifest_path.string() + ": already prepared (pass overwrite to rebuild)");
    return manifest_path;
  }
  // Remove the manifest first: if this run is interrupted, nothing claims the half-rebuilt files.
  fs::remove(manifest_path);
  fs::remove_all(dataset_dir / "meshes");
  fs::remove_all(dataset_dir / "gt");
  fs::remove_all(dataset_dir / "vts");
  return std::nullopt;
}

}  // namespace

namespace prepare_detail {

std::string generator_string(const std::string& what) {
  return std::string("paper_repro ") + PR_VERSION_STRING + " " + what;
}

std::string lowercase_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

fs::path run_preparation(Manifest manifest, const std::vector<RawShape>& raws, const PrepareOptions& options,
                         GroundTruth ground_truth) {
  const fs::path dataset_dir = options.data_root / manifest.name;
  if (auto existing = existing_manifest(dataset_dir, options)) return *existing;
  fs::create_directories(dataset_dir / "meshes");
  std::vector<PreparedShape> prepared(raws.size());
  {
    Progress progress("data:prepare " + manifest.name, raws.size(), "shapes");
    // Each shape writes only its own files and slot, so the output does not depend on threads.
    parallel_for(raws.size(), [&](std::size_t i) {
      prepared[i] = prepare_one(raws[i], dataset_dir);
      progress.tick();
    });
  }
  if (ground_truth == GroundTruth::shared_topology) write_shared_topology_gt(prepared, raws, dataset_dir);
  if (ground_truth == GroundTruth::template_vts) write_template_gt(prepared, raws, dataset_dir);
  for (PreparedShape& shape : prepared) manifest.shapes.push_back(std::move(shape.entry));
  const fs::path manifest_path = dataset_dir / "manifest.yaml";
  write_manifest(manifest_path, manifest);  // last, atomically
  log_info(manifest_path.string() + ": " + std::to_string(manifest.shapes.size()) + " shapes, " +
           std::to_string(manifest.num_classes()) + " labels");
  return manifest_path;
}

void require_directory(const fs::path& dir, const std::string& expected) {
  if (!fs::is_directory(dir))
    throw DatasetError(dir.string() + ": " + (fs::exists(dir) ? "not a directory" : "does not exist") +
                       " (expected " + expected + ")");
}

std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& item :
       fs::recursive_directory_iterator(dir, fs::directory_options::follow_directory_symlink))
    if (item.is_regular_file()) files.push_back(item.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> mesh_files_under(const fs::path& dir, const fs::path& dataset_dir) {
  const fs::path output_dir = fs::weakly_canonical(dataset_dir);
  std::vector<fs::path> meshes;
  for (const fs::path& path : files_under(dir)) {
    const std::string ext = lowercase_extension(path);
    if (ext != ".off" && ext != ".ply" && ext != ".obj") continue;
    const fs::path canonical = fs::weakly_canonical(path);
    const auto [mismatch, unused] =
        std::mismatch(output_dir.begin(), output_dir.end(), canonical.begin(), canonical.end());
    if (mismatch != output_dir.end()) meshes.push_back(path);
  }
  return meshes;
}

StemParts split_trailing_number(const std::string& stem) {
  std::size_t digits = stem.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
  StemParts parts{stem.substr(0, digits), -1};
  // More than 18 digits is no pose number; keep it in the prefix rather than overflow.
  if (digits < stem.size() && stem.size() - digits <= 18)
    parts.number = std::stoll(stem.substr(digits));
  else
    parts.prefix = stem;
  return parts;
}

std::string trim_separators(std::string text) {
  while (!text.empty() && (text.back() == '_' || text.back() == '-' || text.back() == ' ')) text.pop_back();
  return text;
}

void sort_by_stem(std::vector<RawShape>& raws) {
  std::stable_sort(raws.begin(), raws.end(), [](const RawShape& a, const RawShape& b) {
    const StemParts pa = split_trailing_number(a.id), pb = split_trailing_number(b.id);
    return std::tie(pa.prefix, pa.number, a.id) < std::tie(pb.prefix, pb.number, b.id);
  });
}

void require_unique_ids(const std::vector<RawShape>& raws) {
  std::map<std::string, const RawShape*> seen;
  for (const RawShape& raw : raws) {
    const auto [previous, inserted] = seen.emplace(raw.id, &raw);
    if (!inserted)
      throw DatasetError(raw.source.string() + ": shape id '" + raw.id + "' also used by " +
                         previous->second->source.string());
  }
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

}  // namespace prepare_detail
}  // namespace pr
