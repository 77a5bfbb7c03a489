// Readers of the providers' raw files: TOSCA's ASCII (.vert/.tri) and MATLAB (.mat) releases and
// the remeshed datasets' .vts correspondences.
#include "data/raw_readers.h"

#include <matio.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "core/errors.h"
#include "core/fs.h"

namespace pr {
namespace fs = std::filesystem;
namespace {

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
void for_each_nonblank_line(const std::string& text,
                            const std::function<void(int, std::string_view)>& visit) {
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
    case MAT_C_DOUBLE:
      convert(static_cast<const double*>(var->data));
      break;
    case MAT_C_SINGLE:
      convert(static_cast<const float*>(var->data));
      break;
    case MAT_C_INT8:
      convert(static_cast<const std::int8_t*>(var->data));
      break;
    case MAT_C_UINT8:
      convert(static_cast<const std::uint8_t*>(var->data));
      break;
    case MAT_C_INT16:
      convert(static_cast<const std::int16_t*>(var->data));
      break;
    case MAT_C_UINT16:
      convert(static_cast<const std::uint16_t*>(var->data));
      break;
    case MAT_C_INT32:
      convert(static_cast<const std::int32_t*>(var->data));
      break;
    case MAT_C_UINT32:
      convert(static_cast<const std::uint32_t*>(var->data));
      break;
    case MAT_C_INT64:
      convert(static_cast<const std::int64_t*>(var->data));
      break;
    case MAT_C_UINT64:
      convert(static_cast<const std::uint64_t*>(var->data));
      break;
    default:
      throw DatasetError(path.string() + ": " + what + ": expected a numeric array");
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
  std::function<void(std::size_t, std::size_t, int)> walk = [&](std::size_t begin, std::size_t end,
                                                                int depth) {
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
        if (size > 4)
          throw DatasetError(path.string() + ": malformed small data element at byte " + std::to_string(at));
        next = at + 8;
      } else {
        size = u32(at + 4);
        if (size > end - data)
          throw DatasetError(path.string() + ": data element at byte " + std::to_string(at) + " declares " +
                             std::to_string(size) + " bytes, more than its container holds");
        next = data + (type == kCompressed ? size : (size + 7) / 8 * 8);
      }
      if (depth > 0 && sub_element == 0 &&
          (type != 6 || size != 8))  // array flags: two uint32, as matio reads them
        throw DatasetError(path.string() + ": malformed array flags at byte " + std::to_string(at));
      if (depth > 0 && sub_element == 1) {  // dimensions: their product is bounded by the array's bytes
        if (type != kInt32 || size % 4 != 0 || size < 8)
          throw DatasetError(path.string() + ": malformed array dimensions at byte " + std::to_string(at));
        std::uint64_t elements = 1;
        for (std::size_t d = 0; d < size / 4; ++d) {
          elements *= u32(data + 4 * d);
          if (elements > end - begin)
            throw DatasetError(path.string() + ": array at byte " + std::to_string(begin) +
                               " declares more elements than its " + std::to_string(end - begin) +
                               " bytes can hold");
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

// ---- .vts (remeshed datasets) ------------------------------------------------------------------

// A raw .vts file: one 1-based raw vertex index per non-blank line (integral values written as
// floats, e.g. MATLAB's "1.2300000e+02", are accepted). Returns 0-based raw indices.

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

}  // namespace pr
