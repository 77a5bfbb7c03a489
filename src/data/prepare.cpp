#include "data/prepare.h"
#include "data/raw_readers.h"

#include <matio.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <string_view>
#include <tuple>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "mesh/validate.h"

#ifndef PR_VERSION_STRING
#define PR_VERSION_STRING "unknown"
#endif

namespace pr {
namespace fs = std::filesystem;
namespace {

enum class RawFormat { mesh_file, tosca_mat, tosca_ascii };

// One raw shape to prepare: where it comes from and what it will be called.
struct RawShape {
  std::string id;
  std::string label;
  RawFormat format = RawFormat::mesh_file;
  fs::path source;     // mesh file, .mat, or .vert
  fs::path triangles;  // .tri for the ASCII TOSCA release
  std::string reference_id;  // ground-truth target ("" = no ground truth)
  fs::path vts;        // template correspondence of a remeshed shape ("" = none)
};

struct PreparedShape {
  ShapeEntry entry;
  int raw_vertex_count = 0;
  // Raw vertex index of every kept vertex (validation may drop unreferenced vertices and small
  // components, which shifts the numbering that the ground truth relies on).
  std::vector<int> raw_index;
  // Remeshed shapes: template vertex → processed vertex (−1 = removed by validation).
  std::vector<int> template_map;
};

// How a dataset's gt/<id>.txt files are obtained.
enum class GroundTruth {
  none,
  shared_topology,  // raw vertex numbering shared with RawShape::reference_id
  template_vts,     // per-shape .vts files onto a common template (remeshed datasets)
};

std::string generator_string(const std::string& what) {
  return std::string("paper_repro ") + PR_VERSION_STRING + " " + what;
}

std::string lowercase_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// ---- ASCII TOSCA (.vert / .tri) ----------------------------------------------------------------

// The text of a raw data file; a read failure is a DatasetError naming the file.
std::string read_raw_text(const fs::path& path, const std::string& what) {
  try {
    return read_file(path);
  } catch (const InvalidInputError&) {
    throw DatasetError(path.string() + ": cannot open " + what);
  }
}

// Calls visit(line_number, line) for every line of `text` with something other than blanks
// (line numbers are 1-based, so errors can point at the line).
void for_each_nonblank_line(const std::string& text, const std::function<void(int, std::string_view)>& visit) {
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line_number;
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (line.find_first_not_of(" \t\r") != std::string_view::npos) visit(line_number, line);
  }
}

// Parses every non-blank line of `path` as exactly `columns` numbers.
std::vector<double> read_number_rows(const fs::path& path, int columns) {
  std::vector<double> values;
  for_each_nonblank_line(read_raw_text(path, "file"), [&](int line_number, std::string_view line) {
    const char* cursor = line.data();
    const char* line_end = line.data() + line.size();
    int found = 0;
    while (true) {
      while (cursor < line_end && (*cursor == ' ' || *cursor == '\t' || *cursor == '\r')) ++cursor;
      if (cursor >= line_end) break;
      double value = 0;
      const auto [next, ec] = std::from_chars(cursor, line_end, value);
      if (ec != std::errc())
        throw DatasetError(path.string() + ": line " + std::to_string(line_number) + ": not a number");
      values.push_back(value);
      ++found;
      cursor = next;
    }
    if (found != columns)
      throw DatasetError(path.string() + ": line " + std::to_string(line_number) + ": expected " +
                         std::to_string(columns) + " numbers, found " + std::to_string(found));
  });
  return values;
}

// 1-based triangle indices (as stored by both TOSCA releases) → 0-based faces.
Eigen::MatrixX3i one_based_faces(const std::vector<double>& values, std::size_t rows, bool column_major,
                                 const fs::path& source) {
  Eigen::MatrixX3i faces(static_cast<Eigen::Index>(rows), 3);
  for (std::size_t r = 0; r < rows; ++r)
    for (int c = 0; c < 3; ++c) {
      const double value = column_major ? values[static_cast<std::size_t>(c) * rows + r] : values[r * 3 + c];
      if (!(value >= 1 && value <= 2147483647.0) || value != std::floor(value))  // range first: no UB cast
        throw DatasetError(source.string() + ": triangle " + std::to_string(r) +
                           ": expected 1-based integer vertex indices, got " + std::to_string(value));
      faces(static_cast<Eigen::Index>(r), c) = static_cast<int>(value) - 1;
    }
  return faces;
}

}  // namespace

TriMesh read_tosca_ascii(const fs::path& vert_path, const fs::path& tri_path) {
  const std::vector<double> coords = read_number_rows(vert_path, 3);
  const std::vector<double> tris = read_number_rows(tri_path, 3);
  if (coords.empty()) throw DatasetError(vert_path.string() + ": no vertices");
  if (tris.empty()) throw DatasetError(tri_path.string() + ": no triangles");
  TriMesh mesh;
  const std::size_t n = coords.size() / 3;
  mesh.V.resize(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) mesh.V(static_cast<Eigen::Index>(i), c) = coords[i * 3 + c];
  mesh.F = one_based_faces(tris, tris.size() / 3, false, tri_path);
  return mesh;
}

namespace {

// ---- .mat TOSCA (matio) ------------------------------------------------------------------------

// matio keeps no documented thread-safety guarantee; reading is a small part of preparation.
std::mutex g_matio_mutex;

struct MatFileCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct MatVarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};

// Element values of a real numeric MATLAB array, converted to double (column-major order).
std::vector<double> mat_numeric_values(const matvar_t* var, const fs::path& path, const std::string& what) {
  if (var->isComplex) throw DatasetError(path.string() + ": " + what + ": complex data is not supported");
  // The dimensions are the file's claim; the element count must fit the bytes matio actually read
  // (a fuzzed header declaring 2^40 elements would otherwise be read far past its buffer).
  std::size_t count = 1;
  for (int d = 0; d < var->rank; ++d) {
    if (var->dims[d] != 0 && count > std::numeric_limits<std::size_t>::max() / var->dims[d])
      throw DatasetError(path.string() + ": " + what + ": dimensions overflow");
    count *= var->dims[d];
  }
  if (count > 0 && var->data == nullptr) throw DatasetError(path.string() + ": " + what + ": no data");
  if (count > 0 && (var->data_size <= 0 || count > var->nbytes / static_cast<std::size_t>(var->data_size)))
    throw DatasetError(path.string() + ": " + what + ": declares " + std::to_string(count) +
                       " elements but holds only " + std::to_string(var->nbytes) + " bytes");
  std::vector<double> values(count);
  auto convert = [&](const auto* data) {
    if (static_cast<std::size_t>(var->data_size) != sizeof(*data))
      throw DatasetError(path.string() + ": " + what + ": element size " + std::to_string(var->data_size) +
                         " does not match its class");
    for (std::size_t i = 0; i < count; ++i) values[i] = static_cast<double>(data[i]);
  };
  switch (var->class_type) {
    case MAT_C_DOUBLE: convert(static_cast<const double*>(var->data)); break;
    case MAT_C_SINGLE: convert(static_cast<const float*>(var->data)); break;
    case MAT_C_INT8: convert(static_cast<const std::int8_t*>(var->data)); break;
    case MAT_C_UINT8: convert(static_cast<const std::uint8_t*>(var->data)); break;
    case MAT_C_INT16: convert(static_cast<const std::int16_t*>(var->data)); break;
    case MAT_C_UINT16: convert(static_cast<const std::uint16_t*>(var->data)); break;
    case MAT_C_INT32: convert(static_cast<const std::int32_t*>(var->data)); break;
    case MAT_C_UINT32: convert(static_cast<const std::uint32_t*>(var->data)); break;
    case MAT_C_INT64: convert(static_cast<const std::int64_t*>(var->data)); break;
    case MAT_C_UINT64: convert(static_cast<const std::uint64_t*>(var->data)); break;
    default: throw DatasetError(path.string() + ": " + what + ": expected a numeric array");
  }
  return values;
}

}  // namespace

// MAT-file level 5 structure, checked before matio parses it: every data element (and, inside an
// uncompressed array, every sub-element) must fit in its parent, and an array may not declare more
// elements than it has bytes. matio trusts these sizes (a fuzzed 640-byte file made it allocate
// 8.5 GB). Compressed elements are checked only at the top level; matio inflates them itself.
void check_mat5_structure(const std::string& bytes, const fs::path& path) {
  if (bytes.size() < 128) throw DatasetError(path.string() + ": too short for a MATLAB 5 .mat file");
  if (bytes[124] == 0 && bytes[125] == 0 && bytes[126] == 0 && bytes[127] == 0)
    throw DatasetError(path.string() + ": MATLAB 4 .mat files are not supported (save with -v6 or -v7)");
  const bool swap = bytes[126] == 'M' && bytes[127] == 'I';
  if (!swap && !(bytes[126] == 'I' && bytes[127] == 'M'))
    throw DatasetError(path.string() + ": not a MATLAB 5/7 .mat file (no endian indicator)");
  auto u32 = [&](std::size_t at) {
    std::uint32_t value = 0;
    std::memcpy(&value, bytes.data() + at, 4);
    return swap ? __builtin_bswap32(value) : value;
  };
  constexpr std::uint32_t kMatrix = 14, kCompressed = 15, kInt32 = 5;
  std::function<void(std::size_t, std::size_t, int)> walk = [&](std::size_t begin, std::size_t end, int depth) {
    if (depth > 16) throw DatasetError(path.string() + ": arrays nested deeper than 16 levels");
    std::size_t at = begin;
    int sub_element = 0;
    while (at + 8 <= end) {
      const std::uint32_t word = u32(at);
      std::uint32_t type = word, size = 0;
      std::size_t data = at + 8, next = 0;
      if (word >> 16) {  // small data element: size and type in one word, data in the next four bytes
        type = word & 0xffff;
        size = word >> 16;
        data = at + 4;
        if (size > 4) throw DatasetError(path.string() + ": malformed small data element at byte " + std::to_string(at));
        next = at + 8;
      } else {
        size = u32(at + 4);
        if (size > end - data)
          throw DatasetError(path.string() + ": data element at byte " + std::to_string(at) + " declares " +
                             std::to_string(size) + " bytes, more than its container holds");
        next = data + (type == kCompressed ? size : (size + 7) / 8 * 8);
      }
      if (depth > 0 && sub_element == 0 && (type != 6 || size != 8))  // array flags: two uint32, as matio reads them
        throw DatasetError(path.string() + ": malformed array flags at byte " + std::to_string(at));
      if (depth > 0 && sub_element == 1) {  // dimensions: their product is bounded by the array's bytes
        if (type != kInt32 || size % 4 != 0 || size < 8)
          throw DatasetError(path.string() + ": malformed array dimensions at byte " + std::to_string(at));
        std::uint64_t elements = 1;
        for (std::size_t d = 0; d < size / 4; ++d) {
          elements *= u32(data + 4 * d);
          if (elements > end - begin)
            throw DatasetError(path.string() + ": array at byte " + std::to_string(begin) +
                               " declares more elements than its " + std::to_string(end - begin) + " bytes can hold");
        }
      }
      if (type == kMatrix) walk(data, data + size, depth + 1);
      ++sub_element;
      at = std::min(next, end);
    }
  };
  walk(128, bytes.size(), 0);
}

TriMesh read_tosca_mat(const fs::path& path) {
  check_mat5_structure(read_raw_text(path, ".mat file"), path);
  std::lock_guard lock(g_matio_mutex);
  std::unique_ptr<mat_t, MatFileCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw DatasetError(path.string() + ": cannot open as a MATLAB .mat file");
  std::unique_ptr<matvar_t, MatVarFreer> surface(Mat_VarRead(mat.get(), "surface"));
  if (!surface) {
    // Some re-packaged copies use another variable name: take the first struct with the fields.
    Mat_Rewind(mat.get());
    while (matvar_t* var = Mat_VarReadNext(mat.get())) {
      std::unique_ptr<matvar_t, MatVarFreer> candidate(var);
      if (candidate->class_type == MAT_C_STRUCT &&
          Mat_VarGetStructFieldByName(candidate.get(), "TRIV", 0) != nullptr) {
        surface = std::move(candidate);
        break;
      }
    }
  }
  if (!surface)
    throw DatasetError(path.string() + ": no struct 'surface' with fields X, Y, Z, TRIV (TOSCA .mat layout)");
  if (surface->class_type != MAT_C_STRUCT)
    throw DatasetError(path.string() + ": variable 'surface' is not a struct");
  auto field = [&](const char* name) {
    const matvar_t* var = Mat_VarGetStructFieldByName(surface.get(), name, 0);
    if (!var) throw DatasetError(path.string() + ": struct 'surface' has no field '" + name + "'");
    return var;
  };
  const std::vector<double> x = mat_numeric_values(field("X"), path, "surface.X");
  const std::vector<double> y = mat_numeric_values(field("Y"), path, "surface.Y");
  const std::vector<double> z = mat_numeric_values(field("Z"), path, "surface.Z");
  if (x.empty() || x.size() != y.size() || x.size() != z.size())
    throw DatasetError(path.string() + ": surface.X/Y/Z must be non-empty and of equal length (" +
                       std::to_string(x.size()) + ", " + std::to_string(y.size()) + ", " +
                       std::to_string(z.size()) + ")");
  const matvar_t* triv = field("TRIV");
  const std::vector<double> tri_values = mat_numeric_values(triv, path, "surface.TRIV");
  if (triv->rank != 2 || (triv->dims[1] != 3 && triv->dims[0] != 3) || tri_values.empty())
    throw DatasetError(path.string() + ": surface.TRIV: expected an m×3 array");
  // MATLAB arrays are column-major; accept the transposed 3×m layout too.
  const bool rows_are_triangles = triv->dims[1] == 3;
  const std::size_t m = rows_are_triangles ? triv->dims[0] : triv->dims[1];
  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(x.size()), 3);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    mesh.V(row, 0) = x[i];
    mesh.V(row, 1) = y[i];
    mesh.V(row, 2) = z[i];
  }
  mesh.F = one_based_faces(tri_values, m, rows_are_triangles, path);
  return mesh;
}

namespace {

TriMesh read_raw(const RawShape& raw) {
  switch (raw.format) {
    case RawFormat::tosca_mat: return read_tosca_mat(raw.source);
    case RawFormat::tosca_ascii: return read_tosca_ascii(raw.source, raw.triangles);
    case RawFormat::mesh_file: break;
  }
  return read_mesh(raw.source);
}

// ---- shared pipeline ---------------------------------------------------------------------------

int raw_index_of(const PreparedShape& shape, std::size_t kept_vertex) {
  return shape.raw_index.empty() ? static_cast<int>(kept_vertex) : shape.raw_index[kept_vertex];
}

// A raw .vts file: one 1-based raw vertex index per non-blank line (integral values written as
// floats, e.g. MATLAB's "1.2300000e+02", are accepted). Returns 0-based raw indices.
}  // namespace

std::vector<int> read_vts(const fs::path& path, int raw_vertex_count, const fs::path& mesh_path) {
  std::vector<int> indices;
  for_each_nonblank_line(read_raw_text(path, ".vts file"), [&](int line_number, std::string_view line) {
    const auto first = line.find_first_not_of(" \t\r");
    const auto last = line.find_last_not_of(" \t\r");
    const std::string_view token = line.substr(first, last + 1 - first);
    double value = 0;
    const auto [stop, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || stop != token.data() + token.size() || value != std::floor(value))
      throw DatasetError(path.string() + ": line " + std::to_string(line_number) +
                         ": expected one integer vertex index, got '" + std::string(token) + "'");
    if (value < 1 || value > raw_vertex_count)
      throw DatasetError(path.string() + ": line " + std::to_string(line_number) + ": vertex index " +
                         std::string(token) + " out of range 1.." + std::to_string(raw_vertex_count) +
                         " (1-based index into " + mesh_path.filename().string() + ")");
    indices.push_back(static_cast<int>(value) - 1);
  });
  if (indices.empty()) throw DatasetError(path.string() + ": empty (expected one line per template vertex)");
  return indices;
}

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
std::vector<int> template_map_after_validation(const PreparedShape& prepared, const std::vector<int>& raw_targets) {
  std::vector<int> kept_of_raw(static_cast<std::size_t>(prepared.raw_vertex_count), -1);
  for (int v = 0; v < prepared.entry.vertices; ++v) {
    const int raw_index = raw_index_of(prepared, static_cast<std::size_t>(v));
    if (raw_index >= 0) kept_of_raw[static_cast<std::size_t>(raw_index)] = v;
  }
  std::vector<int> map(raw_targets.size());
  for (std::size_t t = 0; t < raw_targets.size(); ++t) map[t] = kept_of_raw[static_cast<std::size_t>(raw_targets[t])];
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
    prepared.template_map = template_map_after_validation(prepared, read_vts(raw.vts, prepared.raw_vertex_count, raw.source));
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
        log_warning("reference shape '" + reference_id + "' not found: no ground truth for shapes labelled '" +
                    raws[i].label + "'");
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
                         std::to_string(best - 1) + " other .vts files have " + std::to_string(template_size) +
                         " (one line per template vertex)");
  for (PreparedShape& shape : shapes) {
    std::vector<int> template_of_vertex(static_cast<std::size_t>(shape.entry.vertices), -1);
    for (std::size_t t = shape.template_map.size(); t-- > 0;)  // descending: the smallest t wins
      if (shape.template_map[t] >= 0) template_of_vertex[static_cast<std::size_t>(shape.template_map[t])] = static_cast<int>(t);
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

// Files under `dir` (recursively), sorted by path so the order never depends on the file system.
std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& item : fs::recursive_directory_iterator(dir, fs::directory_options::follow_directory_symlink))
    if (item.is_regular_file()) files.push_back(item.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Meshes (.off/.ply/.obj) under `dir`, sorted, never including our own output folder when it lies
// inside `dir`.
std::vector<fs::path> mesh_files_under(const fs::path& dir, const fs::path& dataset_dir) {
  const fs::path output_dir = fs::weakly_canonical(dataset_dir);
  std::vector<fs::path> meshes;
  for (const fs::path& path : files_under(dir)) {
    const std::string ext = lowercase_extension(path);
    if (ext != ".off" && ext != ".ply" && ext != ".obj") continue;
    const fs::path canonical = fs::weakly_canonical(path);
    const auto [mismatch, unused] = std::mismatch(output_dir.begin(), output_dir.end(), canonical.begin(), canonical.end());
    if (mismatch != output_dir.end()) meshes.push_back(path);
  }
  return meshes;
}

// "tr_reg_042" → {"tr_reg_", 42}; no trailing digits → {stem, -1}.
struct StemParts {
  std::string prefix;
  long long number = -1;
};
StemParts split_trailing_number(const std::string& stem) {
  std::size_t digits = stem.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
  StemParts parts{stem.substr(0, digits), -1};
  // More than 18 digits is no pose number; keep it in the prefix rather than overflow.
  if (digits < stem.size() && stem.size() - digits <= 18) parts.number = std::stoll(stem.substr(digits));
  else parts.prefix = stem;
  return parts;
}

std::string trim_separators(std::string text) {
  while (!text.empty() && (text.back() == '_' || text.back() == '-' || text.back() == ' ')) text.pop_back();
  return text;
}

// Natural order (prefix, then trailing number, then the stem itself) so that cat2 < cat10.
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

}  // namespace

fs::path default_data_root() {
  const char* env = std::getenv("PAPER_REPRO_DATA");
  if (env != nullptr && *env != '\0') return fs::path(env);
  return fs::path("data");
}

fs::path prepare_faust_reg(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the MPI-FAUST download";
  require_directory(raw_dir, expected);
  // Accept the MPI-FAUST root, its parent (the unpacked zip) or the registrations folder itself.
  const std::regex pattern(R"(tr_reg_(\d+)\.ply)", std::regex::icase);
  std::vector<std::pair<int, fs::path>> found;
  for (const fs::path& candidate : {raw_dir / "training" / "registrations", raw_dir / "MPI-FAUST" / "training" / "registrations", raw_dir}) {
    if (!fs::is_directory(candidate)) continue;
    for (const auto& item : fs::directory_iterator(candidate)) {
      std::smatch match;
      const std::string filename = item.path().filename().string();
      if (item.is_regular_file() && std::regex_match(filename, match, pattern))
        found.emplace_back(std::stoi(match[1].str()), item.path());
    }
    if (!found.empty()) break;
  }
  if (found.empty())
    throw DatasetError(raw_dir.string() + ": no training/registrations/tr_reg_*.ply files found (expected " +
                       expected + ")");
  std::sort(found.begin(), found.end());
  for (std::size_t i = 1; i < found.size(); ++i)
    if (found[i].first == found[i - 1].first)
      throw DatasetError(found[i].second.string() + ": duplicates " + found[i - 1].second.string());
  if (found.size() != 100)
    log_warning(raw_dir.string() + ": found " + std::to_string(found.size()) +
                " FAUST registrations (the paper uses all 100)");

  std::vector<RawShape> raws;
  char id[32];
  std::snprintf(id, sizeof id, "tr_reg_%03d", found.front().first);
  const std::string reference_id = id;
  for (const auto& [index, path] : found) {
    RawShape raw;
    std::snprintf(id, sizeof id, "tr_reg_%03d", index);
    raw.id = id;
    raw.label = "subject_" + std::to_string(index / 10);  // FAUST: 10 subjects × 10 poses, in order
    raw.source = path;
    raw.reference_id = reference_id;
    raws.push_back(std::move(raw));
  }

  Manifest manifest;
  manifest.name = "faust_reg";
  manifest.paper_dataset = "faust_reg";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "MPI-FAUST registered training meshes (Bogo et al. 2014), labels = subject (index / 10); "
      "ground truth = identity through the shared registration template, indexing " + reference_id;
  manifest.label_kind = "subject";
  manifest.reference_id = reference_id;
  manifest.generator = generator_string("prepare_faust_reg");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::shared_topology);
}

fs::path prepare_tosca(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the TOSCA high-resolution download: <name>.mat or <name>.vert + <name>.tri";
  require_directory(raw_dir, expected);
  std::map<std::string, RawShape> by_stem;
  for (const fs::path& path : files_under(raw_dir)) {
    const std::string ext = lowercase_extension(path);
    if (ext != ".mat" && ext != ".vert") continue;
    RawShape raw;
    raw.id = path.stem().string();
    raw.source = path;
    if (ext == ".mat") {
      raw.format = RawFormat::tosca_mat;
    } else {
      raw.format = RawFormat::tosca_ascii;
      raw.triangles = fs::path(path).replace_extension(".tri");
      if (!fs::exists(raw.triangles))
        throw DatasetError(path.string() + ": no matching " + raw.triangles.filename().string() + " beside it");
    }
    const auto existing = by_stem.find(raw.id);
    if (existing != by_stem.end()) {
      // Both releases unpacked side by side: prefer the .mat (binary doubles, no text rounding).
      if (existing->second.format == RawFormat::tosca_mat || raw.format != RawFormat::tosca_mat) continue;
    }
    by_stem[raw.id] = std::move(raw);
  }
  if (by_stem.empty())
    throw DatasetError(raw_dir.string() + ": no TOSCA shapes found (expected " + expected + ")");

  // Order: by class, then by the numeric suffix (cat2 before cat10).
  std::vector<std::pair<std::pair<std::string, long>, RawShape>> ordered;
  for (auto& [stem, raw] : by_stem) {
    std::size_t digits = stem.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
    if (digits == 0) throw DatasetError(raw.source.string() + ": file name has no class prefix (expected e.g. cat0)");
    raw.label = stem.substr(0, digits);
    raw.reference_id = raw.label + "0";  // the class's null shape
    const long number = digits < stem.size() ? std::stol(stem.substr(digits)) : -1;
    ordered.push_back({{raw.label, number}, std::move(raw)});
  }
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<RawShape> raws;
  for (auto& item : ordered) raws.push_back(std::move(item.second));

  Manifest manifest;
  manifest.name = "tosca";
  manifest.paper_dataset = "tosca";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "TOSCA high-resolution (Bronstein et al. 2008), labels = class (file stem without trailing "
      "digits); ground truth per class: gt/<id>.txt indexes the vertices of the class's null shape "
      "'<class>0' (shared vertex numbering), so reference_id is per class, not global";
  manifest.label_kind = "class";
  manifest.generator = generator_string("prepare_tosca");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::shared_topology);
}

fs::path import_dataset(const std::string& name, const fs::path& dir, const std::string& label_regex,
                        const PrepareOptions& options) {
  static const std::regex valid_name(R"([A-Za-z0-9][A-Za-z0-9_.-]*)");
  if (!std::regex_match(name, valid_name) || name == "raw")
    throw InvalidInputError("dataset name '" + name + "': expected letters, digits, '_', '-' or '.' (not 'raw')");
  std::regex label_pattern;
  try {
    label_pattern = std::regex(label_regex);
  } catch (const std::regex_error& e) {
    throw InvalidInputError("label regex '" + label_regex + "': " + e.what());
  }
  require_directory(dir, "a folder of .off/.ply/.obj meshes");
  const fs::path dataset_dir = options.data_root / name;
  const fs::path output_dir = fs::weakly_canonical(dataset_dir);

  std::vector<RawShape> raws;
  std::map<std::string, fs::path> seen_ids;
  for (const fs::path& path : files_under(dir)) {
    const std::string ext = lowercase_extension(path);
    if (ext != ".off" && ext != ".ply" && ext != ".obj") continue;
    // Never re-import our own output when the output folder lies inside the input folder.
    const fs::path canonical = fs::weakly_canonical(path);
    const auto [mismatch, unused] = std::mismatch(output_dir.begin(), output_dir.end(), canonical.begin(), canonical.end());
    if (mismatch == output_dir.end()) continue;

    const std::string stem = path.stem().string();
    std::smatch match;
    if (!std::regex_search(stem, match, label_pattern))
      throw DatasetError(path.string() + ": file stem '" + stem + "' does not match label regex '" + label_regex + "'");
    const std::string label = match.size() > 1 ? match[1].str() : match[0].str();
    if (label.empty())
      throw DatasetError(path.string() + ": label regex '" + label_regex + "' gives an empty label for '" + stem + "'");
    RawShape raw;
    std::string id = fs::relative(path, dir).replace_extension().generic_string();
    std::replace(id.begin(), id.end(), '/', '_');
    const auto [previous, inserted] = seen_ids.emplace(id, path);
    if (!inserted)
      throw DatasetError(path.string() + ": shape id '" + id + "' also used by " + previous->second.string());
    raw.id = id;
    raw.label = label;
    raw.source = path;
    raws.push_back(std::move(raw));
  }
  if (raws.empty()) throw DatasetError(dir.string() + ": no .off/.ply/.obj files found");

  Manifest manifest;
  manifest.name = name;
  manifest.description = "imported from " + dir.string() + ", labels from regex '" + label_regex +
                         "' on the file stem; no ground-truth correspondence";
  manifest.label_kind = "class";
  manifest.generator = generator_string("import_dataset --label-regex '" + label_regex + "'");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::none);
}

fs::path prepare_kids(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the Kids download from https://cvg.cit.tum.de/data/datasets/kids: OFF meshes";
  require_directory(raw_dir, expected);
  const fs::path dataset_dir = options.data_root / "kids";
  const std::vector<fs::path> files = mesh_files_under(raw_dir, dataset_dir);
  if (files.empty())
    throw DatasetError(raw_dir.string() + ": no .off/.ply/.obj meshes found (expected " + expected + ")");
  std::set<fs::path> folders;
  std::set<std::string> prefixes;
  long long smallest_number = -1;
  for (const fs::path& path : files) {
    folders.insert(path.parent_path());
    const StemParts parts = split_trailing_number(path.stem().string());
    prefixes.insert(trim_separators(parts.prefix));
    if (parts.number >= 0 && (smallest_number < 0 || parts.number < smallest_number)) smallest_number = parts.number;
  }
  // The label rule (prepare.h): folders, else stem prefixes, else the pose number's half.
  const bool by_folder = folders.size() > 1;
  const bool by_prefix = !by_folder && prefixes.size() > 1;
  const long long first_number = smallest_number == 1 ? 1 : 0;
  std::vector<RawShape> raws;
  for (const fs::path& path : files) {
    RawShape raw;
    raw.source = path;
    const StemParts parts = split_trailing_number(path.stem().string());
    if (by_folder) {
      std::string folder = fs::relative(path.parent_path(), raw_dir).generic_string();
      std::replace(folder.begin(), folder.end(), '/', '_');
      raw.label = folder == "." ? std::string("kids") : folder;
      std::string id = fs::relative(path, raw_dir).replace_extension().generic_string();
      std::replace(id.begin(), id.end(), '/', '_');
      raw.id = id;
    } else if (by_prefix) {
      raw.label = trim_separators(parts.prefix);
      raw.id = path.stem().string();
    } else {
      if (parts.number < 0)
        throw DatasetError(path.string() + ": file stem has no trailing pose number (expected e.g. kid00 … kid31, "
                           "or the two subjects in separate folders)");
      raw.label = "subject_" + std::to_string((parts.number - first_number) / 16);
      raw.id = path.stem().string();
    }
    if (raw.label.empty())
      throw DatasetError(path.string() + ": no subject name before the trailing number");
    raws.push_back(std::move(raw));
  }
  sort_by_stem(raws);
  std::stable_sort(raws.begin(), raws.end(), [](const RawShape& a, const RawShape& b) { return a.label < b.label; });
  require_unique_ids(raws);

  Manifest manifest;
  manifest.name = "kids";
  manifest.paper_dataset = "kids";  // the paper's own dataset: verify compares its cells
  manifest.description =
      std::string("Kids (Rodola et al. 2014), labels = subject (") +
      (by_folder ? "the mesh's folder" : by_prefix ? "file stem without its trailing number"
                                                   : "subject_<n / 16>, n = trailing number counted from " +
                                                         std::to_string(first_number)) +
      "); no ground-truth correspondence";
  manifest.label_kind = "subject";
  manifest.generator = generator_string("prepare_kids");
  std::set<std::string> labels;
  for (const RawShape& raw : raws) labels.insert(raw.label);
  if (raws.size() != 32 || labels.size() != 2)
    log_warning(raw_dir.string() + ": " + std::to_string(raws.size()) + " Kids shapes with " +
                std::to_string(labels.size()) + " labels (the paper has 32 shapes, 2 labels)");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::none);
}

fs::path prepare_shrec20b(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected =
      "the SHREC'20 track B high-resolution models from http://robertodyke.com/shrec2020/ (<class>[_<letter>].obj)";
  require_directory(raw_dir, expected);
  const std::vector<fs::path> all_files = mesh_files_under(raw_dir, options.data_root / "shrec20b");
  auto low_resolution = [&](const fs::path& path) {
    for (const auto& part : fs::relative(path, raw_dir).parent_path())
      if (lowercase(part.string()).find("lores") != std::string::npos) return true;
    return false;
  };
  std::vector<fs::path> files;
  for (const fs::path& path : all_files)
    if (!low_resolution(path)) files.push_back(path);
  if (files.empty()) files = all_files;  // only the low-resolution release: use it (warned below)
  else if (files.size() < all_files.size())
    log_warning(raw_dir.string() + ": skipped " + std::to_string(all_files.size() - files.size()) +
                " meshes under 'lores' folders (the paper uses the high-resolution models)");
  if (files.empty())
    throw DatasetError(raw_dir.string() + ": no .obj/.ply/.off meshes found (expected " + expected + ")");
  if (files.size() == all_files.size() && std::any_of(files.begin(), files.end(), low_resolution))
    log_warning(raw_dir.string() + ": only low-resolution ('lores') models found; the paper uses the high-resolution ones");

  static const std::regex variant(R"((.+)_[a-z])");
  std::vector<RawShape> raws;
  for (const fs::path& path : files) {
    RawShape raw;
    raw.source = path;
    raw.id = path.stem().string();
    const std::string stem = lowercase(raw.id);
    std::smatch match;
    raw.label = std::regex_match(stem, match, variant) ? match[1].str() : stem;
    raws.push_back(std::move(raw));
  }
  std::sort(raws.begin(), raws.end(), [](const RawShape& a, const RawShape& b) { return a.id < b.id; });
  require_unique_ids(raws);

  Manifest manifest;
  manifest.name = "shrec20b";
  manifest.paper_dataset = "shrec20b";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "SHREC'20 track B non-isometric correspondence benchmark, high-resolution models (Dyke et al. 2020); "
      "labels = class (lower-case stem without a trailing _<letter> variant suffix); no dense ground truth";
  manifest.label_kind = "class";
  manifest.generator = generator_string("prepare_shrec20b");
  std::set<std::string> labels;
  for (const RawShape& raw : raws) labels.insert(raw.label);
  if (raws.size() != 14 || labels.size() != 11)
    log_warning(raw_dir.string() + ": " + std::to_string(raws.size()) + " SHREC'20 shapes with " +
                std::to_string(labels.size()) + " classes (the paper has 14 shapes, 11 classes)");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::none);
}

fs::path prepare_scape(const fs::path& raw_dir, const PrepareOptions& options) {
  const std::string expected = "the SCAPE registered meshes mesh000 … mesh070 (.ply or .off)";
  require_directory(raw_dir, expected);
  static const std::regex pattern(R"(mesh(\d{1,9}))", std::regex::icase);
  std::vector<RawShape> raws;
  for (const fs::path& path : mesh_files_under(raw_dir, options.data_root / "scape")) {
    const std::string ext = lowercase_extension(path);
    std::smatch match;
    const std::string stem = path.stem().string();
    if ((ext != ".ply" && ext != ".off") || !std::regex_match(stem, match, pattern)) continue;
    char id[32];
    std::snprintf(id, sizeof id, "mesh%03d", std::stoi(match[1].str()));
    RawShape raw;
    raw.id = id;
    raw.label = "scape";  // one subject; the paper: one-label manifest, no class retrieval
    raw.source = path;
    raws.push_back(std::move(raw));
  }
  if (raws.empty())
    throw DatasetError(raw_dir.string() + ": no mesh###.ply / mesh###.off files found (expected " + expected + ")");
  sort_by_stem(raws);
  require_unique_ids(raws);
  if (raws.size() != 71)
    log_warning(raw_dir.string() + ": found " + std::to_string(raws.size()) + " SCAPE meshes (the paper has 71)");
  const std::string reference_id = raws.front().id;
  for (RawShape& raw : raws) raw.reference_id = reference_id;

  Manifest manifest;
  manifest.name = "scape";
  manifest.paper_dataset = "scape";  // the paper's own dataset: verify compares its cells
  manifest.description =
      "SCAPE registered meshes (Anguelov et al. 2005), one label 'scape' (not used for class retrieval); "
      "ground truth = identity through the shared template topology, indexing " + reference_id;
  manifest.label_kind = "subject";
  manifest.reference_id = reference_id;
  manifest.generator = generator_string("prepare_scape");
  return run_preparation(std::move(manifest), raws, options, GroundTruth::shared_topology);
}

fs::path prepare_remeshed(const std::string& requested_name, const fs::path& raw_dir, const PrepareOptions& options) {
  std::string name = lowercase(requested_name);
  std::replace(name.begin(), name.end(), '-', '_');
  if (name != "faust_r" && name != "scape_r" && name != "tosca_r")
    throw UnknownNameError("remeshed dataset '" + requested_name + "': expected faust_r, scape_r or tosca_r");
  const std::string expected = "the " + name + " remeshed meshes (.off, e.g. under shapes/ or off/) with one .vts "
                               "file per shape (e.g. under corres/ or vts/)";
  require_directory(raw_dir, expected);
  std::map<std::string, fs::path> vts_by_stem;
  for (const fs::path& path : files_under(raw_dir)) {
    if (lowercase_extension(path) != ".vts") continue;
    const auto [previous, inserted] = vts_by_stem.emplace(path.stem().string(), path);
    if (!inserted) throw DatasetError(path.string() + ": duplicates " + previous->second.string());
  }
  std::vector<RawShape> raws;
  std::set<std::string> used_vts;
  for (const fs::path& path : mesh_files_under(raw_dir, options.data_root / name)) {
    RawShape raw;
    raw.id = path.stem().string();
    raw.source = path;
    const auto vts = vts_by_stem.find(raw.id);
    if (vts == vts_by_stem.end())
      throw DatasetError(path.string() + ": no matching " + raw.id + ".vts under " + raw_dir.string() +
                         " (expected one .vts correspondence file per shape)");
    raw.vts = vts->second;
    used_vts.insert(raw.id);
    const StemParts parts = split_trailing_number(raw.id);
    if (name == "faust_r") {
      if (parts.number < 0)
        throw DatasetError(path.string() + ": file stem has no trailing shape number (expected e.g. tr_reg_042)");
      raw.label = "subject_" + std::to_string(parts.number / 10);  // 10 subjects × 10 poses, in order
    } else if (name == "scape_r") {
      raw.label = "scape";
    } else {
      raw.label = parts.prefix;
      if (parts.number < 0 || raw.label.empty())
        throw DatasetError(path.string() + ": file stem is not <class><number> (expected e.g. cat0)");
    }
    raws.push_back(std::move(raw));
  }
  if (raws.empty())
    throw DatasetError(raw_dir.string() + ": no .off/.ply/.obj meshes found (expected " + expected + ")");
  for (const auto& [stem, path] : vts_by_stem)
    if (used_vts.count(stem) == 0) log_warning(path.string() + ": no mesh with this stem; ignored");
  sort_by_stem(raws);
  require_unique_ids(raws);

  Manifest manifest;
  manifest.name = name;
  manifest.description =
      name + " (remeshed; labels = " +
      (name == "faust_r" ? "subject_<n / 10>" : name == "scape_r" ? "one label 'scape'" : "class = stem without digits") +
      "); gt/<id>.txt: per processed vertex, the 0-based template vertex (smallest t with vts[t] = v, -1 none); "
      "vts/<id>.txt: per template vertex t, the 0-based processed vertex (-1 = removed by validation)";
  manifest.label_kind = name == "tosca_r" ? "class" : "subject";
  manifest.generator = generator_string("prepare_remeshed " + name);
  return run_preparation(std::move(manifest), raws, options, GroundTruth::template_vts);
}

fs::path template_correspondence_path(const Manifest& manifest, const ShapeEntry& shape) {
  return manifest.folder / "vts" / (shape.id + ".txt");
}

std::vector<int> read_template_correspondence(const Manifest& manifest, const ShapeEntry& shape) {
  const fs::path path = template_correspondence_path(manifest, shape);
  if (!fs::exists(path))
    throw DatasetError(path.string() + ": missing (shape '" + shape.id + "' of '" + manifest.name +
                       "' has no template correspondence; prepared by prepare_remeshed?)");
  std::vector<int> map = read_vertex_ints(path, -1);
  for (std::size_t t = 0; t < map.size(); ++t)
    if (map[t] < -1 || map[t] >= shape.vertices)
      throw DatasetError(path.string() + ": value " + std::to_string(t + 1) + ": vertex " + std::to_string(map[t]) +
                         " out of range -1.." + std::to_string(shape.vertices - 1));
  return map;
}

const char* to_string(DatasetState state) {
  switch (state) {
    case DatasetState::missing: return "missing";
    case DatasetState::raw_present: return "raw_present";
    case DatasetState::prepared: return "prepared";
  }
  return "unknown";
}

std::vector<DatasetStatus> dataset_status(const fs::path& data_root) {
  // Paper, Data availability paragraph (sources), Table tab:datasets (roles).
  const std::vector<std::pair<std::string, std::string>> known = {
      {"faust_reg",
       "MPI-FAUST from http://faust.is.tue.mpg.de (registration required); unpack into raw/faust_reg, then "
       "`paper_repro data prepare faust-reg --raw <dir>`"},
      {"tosca",
       "TOSCA high-resolution (.mat or ASCII .vert/.tri) from http://tosca.cs.technion.ac.il/book/resources_data.html; "
       "unpack into raw/tosca, then `paper_repro data prepare tosca --raw <dir>`"},
      {"kids",
       "Kids (Rodola et al. 2014) from the TUM Computer Vision Group page https://cvg.cit.tum.de/data/datasets/kids "
       "(OFF meshes); unpack into raw/kids, then `paper_repro data prepare kids --raw <dir>`; 32 shapes, 2 labels "
       "(subjects) in the paper"},
      {"shrec20b",
       "SHREC'20 non-isometric correspondence benchmark, subset B, high-resolution models, from "
       "http://robertodyke.com/shrec2020/; unpack into raw/shrec20b, then `paper_repro data prepare shrec20b --raw "
       "<dir>`; 14 shapes, 11 labels in the paper"},
      {"scape",
       "SCAPE registered meshes mesh000-mesh070 (Anguelov et al. 2005; the paper names no download site); unpack into "
       "raw/scape, then `paper_repro data prepare scape --raw <dir>`; not used for class retrieval: a single label, "
       "correspondence-oriented use only"},
      {"faust_r",
       "FAUST_r, remeshed FAUST with .vts template correspondences (functional-map literature, e.g. Ren et al. 2018; "
       "not used by the paper); unpack into raw/faust_r, then `paper_repro data prepare faust_r --raw <dir>`"},
      {"scape_r",
       "SCAPE_r, remeshed SCAPE with .vts template correspondences (functional-map literature; not used by the "
       "paper); unpack into raw/scape_r, then `paper_repro data prepare scape_r --raw <dir>`"},
      {"tosca_r",
       "TOSCA_r, remeshed TOSCA with .vts template correspondences (functional-map literature; not used by the "
       "paper); unpack into raw/tosca_r, then `paper_repro data prepare tosca_r --raw <dir>`"},
  };
  std::vector<DatasetStatus> result;
  for (const auto& [name, hint] : known) {
    DatasetStatus status;
    status.name = name;
    status.download_hint = hint;
    const fs::path manifest_path = data_root / name / "manifest.yaml";
    const fs::path raw_dir = data_root / "raw" / name;
    if (fs::exists(manifest_path)) {
      status.state = DatasetState::prepared;
      status.where = manifest_path;
      try {
        status.shapes = static_cast<int>(read_manifest(manifest_path).shapes.size());
      } catch (const std::exception& e) {
        status.problem = e.what();
      }
    } else if (fs::is_directory(raw_dir)) {
      status.state = DatasetState::raw_present;
      status.where = raw_dir;
    } else {
      status.state = DatasetState::missing;
      status.where = raw_dir;
    }
    result.push_back(std::move(status));
  }
  return result;
}

}  // namespace pr
