#include "mesh/io.h"

// docs/design.md#toolchain-notes: MeshIO.hh must come before any OpenMesh kernel header.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"

namespace pr {
namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3d;
using OpenMesh::Vec3f;
using OpenMesh::Vec3uc;
using OpenMesh::Vec4f;
using OpenMesh::Vec4uc;
using OpenMesh::VertexHandle;
using OpenMesh::Attributes::StatusInfo;

// Collects the vertex and polygon records exactly as the OpenMesh reader emits them, with no
// kernel behind it: nothing is merged, repaired or dropped (ImporterT would drop complex edges).
class RawImporter final : public OpenMesh::IO::BaseImporter {
 public:
  // Every real record takes at least one byte of the file. OpenMesh's OFF reader loops to the
  // header's face count even after its stream failed, so a corrupt count would otherwise make it
  // emit billions of empty faces; exceeding this limit aborts the read (the exception passes
  // through OpenMesh's reader, which holds its resources in RAII objects).
  RawImporter(std::string source, std::size_t record_limit)
      : source_(std::move(source)), record_limit_(record_limit) {}

  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> polygons;

  VertexHandle add_vertex(const Vec3f& p) override { return push_point(p[0], p[1], p[2]); }
  VertexHandle add_vertex(const Vec3d& p) override { return push_point(p[0], p[1], p[2]); }
  VertexHandle add_vertex() override { return push_point(0, 0, 0); }  // PLY: set_point follows
  void set_point(VertexHandle vh, const Vec3f& p) override {
    if (vh.idx() >= 0 && static_cast<std::size_t>(vh.idx()) < points.size())
      points[static_cast<std::size_t>(vh.idx())] = {p[0], p[1], p[2]};
  }
  FaceHandle add_face(const VHandles& corners) override {
    check_record_limit();
    std::vector<int> polygon;
    polygon.reserve(corners.size());
    for (const VertexHandle& vh : corners) polygon.push_back(vh.idx());
    polygons.push_back(std::move(polygon));
    return FaceHandle(static_cast<int>(polygons.size()) - 1);
  }
  void reserve(unsigned int n_vertices, unsigned int, unsigned int n_faces) override {
    // Header counts can be garbage in a malformed file; cap what we pre-allocate.
    points.reserve(std::min(n_vertices, 1u << 24));
    polygons.reserve(std::min(n_faces, 1u << 24));
  }
  std::size_t n_vertices() const override { return points.size(); }
  std::size_t n_faces() const override { return polygons.size(); }
  std::size_t n_edges() const override { return 0; }

  // Connectivity-building and attribute calls: only the OM format and attribute readers use
  // them, and a TriMesh has no attributes.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  std::string source_;
  std::size_t record_limit_;

  void check_record_limit() const {
    if (points.size() + polygons.size() >= record_limit_)
      throw MeshError(source_,
                      "OpenMesh emitted more records than the file can hold (corrupt vertex or face count?)");
  }
  VertexHandle push_point(double x, double y, double z) {
    check_record_limit();
    points.push_back({x, y, z});
    return VertexHandle(static_cast<int>(points.size()) - 1);
  }
};

// ---- Independent text pass -----------------------------------------------------------------
// OpenMesh 9.0's readers parse coordinates as float, and on a token they cannot parse ("nan",
// a comment line) they carry on with a failed stream and still report success (verified: the
// OFF reader then emits uninitialised face indices; the OBJ reader silently skips the vertex
// line and removes repeated face corners). So for ASCII files we re-read the records ourselves,
// require them to agree with what OpenMesh emitted, and keep the full double coordinates.

struct TextCursor {
  std::string_view text;
  std::size_t pos = 0;
  int line = 1;

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  // Next whitespace-separated token, crossing line breaks; empty at the end of the text.
  std::string_view token() {
    while (pos < text.size() && (is_blank(text[pos]) || text[pos] == '\n')) {
      if (text[pos] == '\n') ++line;
      ++pos;
    }
    return rest_of_token();
  }
  // Next token on the current line; empty when the line has no more.
  std::string_view token_on_line() {
    while (pos < text.size() && is_blank(text[pos])) ++pos;
    return rest_of_token();
  }
  void skip_line() {
    while (pos < text.size() && text[pos] != '\n') ++pos;
    if (pos < text.size()) {
      ++pos;
      ++line;
    }
  }
  bool at_end() const { return pos >= text.size(); }

 private:
  std::string_view rest_of_token() {
    const std::size_t start = pos;
    while (pos < text.size() && !is_blank(text[pos]) && text[pos] != '\n') ++pos;
    return text.substr(start, pos - start);
  }
};

template <class Number>
std::optional<Number> parse_number(std::string_view token) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);  // from_chars rejects '+'
  Number value{};
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

std::string line_prefix(int line) { return "line " + std::to_string(line) + ": "; }

// Parses one coordinate token of vertex `vertex`; when `openmesh_value` is given, OpenMesh's
// float for the same token (when given) must match (either rounding path: strtof, or double then float).
double checked_coordinate(std::string_view token, int line, int vertex, const std::string& source,
                          const double* openmesh_value) {
  if (token.empty())
    throw MeshError(source, line_prefix(line) + "unexpected end of file in vertex " + std::to_string(vertex));
  if (token[0] == '#')
    throw MeshError(source,
                    line_prefix(line) + "comment inside the vertex list (OpenMesh's reader cannot skip it)");
  const std::optional<double> value = parse_number<double>(token);
  if (!value)
    throw MeshError(source, line_prefix(line) + "cannot parse coordinate '" + std::string(token) +
                                "' of vertex " + std::to_string(vertex));
  if (!std::isfinite(*value))
    throw MeshError(source, line_prefix(line) + "vertex " + std::to_string(vertex) +
                                " has a non-finite coordinate '" + std::string(token) + "'");
  if (openmesh_value) {
    const float via_double = static_cast<float>(*value);
    const std::optional<float> direct = parse_number<float>(token);
    const auto seen = static_cast<float>(*openmesh_value);
    const bool agrees =
        std::bit_cast<std::uint32_t>(seen) == std::bit_cast<std::uint32_t>(via_double) ||
        (direct && std::bit_cast<std::uint32_t>(seen) == std::bit_cast<std::uint32_t>(*direct));
    if (!agrees)
      throw MeshError(source, line_prefix(line) + "OpenMesh read coordinate '" + std::string(token) +
                                  "' of vertex " + std::to_string(vertex) + " as " + std::to_string(seen) +
                                  " (malformed file?)");
  }
  return *value;
}

int checked_count(std::string_view token, int line, const std::string& what, const std::string& source) {
  if (token.empty())
    throw MeshError(source, line_prefix(line) + "unexpected end of file, expected the " + what);
  const std::optional<long long> value = parse_number<long long>(token);
  if (!value || *value < 0 || *value > INT_MAX)
    throw MeshError(source,
                    line_prefix(line) + "expected the " + what + ", got '" + std::string(token) + "'");
  return static_cast<int>(*value);
}

void require_vertex_count(const RawImporter& raw, int expected, const std::string& source) {
  if (raw.points.size() != static_cast<std::size_t>(expected))
    throw MeshError(source, "OpenMesh read " + std::to_string(raw.points.size()) +
                                " vertices but the file declares " + std::to_string(expected));
}

void require_face_count(const RawImporter& raw, int expected, const std::string& source) {
  if (raw.polygons.size() != static_cast<std::size_t>(expected))
    throw MeshError(source, "OpenMesh read " + std::to_string(raw.polygons.size()) +
                                " faces but the file declares " + std::to_string(expected));
}

// ASCII OFF: "[ST][C][N]OFF", then "#V #F #E", #V vertex lines, #F lines "n i1 .. in [colour]".
// With raw == nullptr it only validates, before OpenMesh runs: OpenMesh's OFF reader hangs or
// allocates without bound on malformed faces (libFuzzer findings), so it only sees files that parse.
void check_off_text(std::string_view text, RawImporter* raw, const std::string& source) {
  TextCursor cursor{text};
  const std::string_view header = cursor.token_on_line();
  const std::string_view after_header = cursor.token_on_line();
  if (!after_header.empty() && after_header[0] != '#')
    throw MeshError(source, "line 1: counts on the header line are not supported by OpenMesh's OFF reader");
  const std::size_t off_at = header.find("OFF");
  const std::string_view prefix = header.substr(0, off_at == std::string_view::npos ? 0 : off_at);
  const bool has_normals = prefix.find('N') != std::string_view::npos;
  const bool has_colours = prefix.find('C') != std::string_view::npos;
  cursor.skip_line();  // OpenMesh ignores the rest of the header line

  std::string_view token = cursor.token();
  const int num_vertices = checked_count(token, cursor.line, "vertex count", source);
  token = cursor.token();
  const int num_faces = checked_count(token, cursor.line, "face count", source);
  token = cursor.token();
  checked_count(token, cursor.line, "edge count", source);
  if (raw) require_vertex_count(*raw, num_vertices, source);

  for (int v = 0; v < num_vertices; ++v) {
    std::array<double, 3> scratch{};
    auto& point = raw ? raw->points[static_cast<std::size_t>(v)] : scratch;
    for (int c = 0; c < 3; ++c) {
      token = cursor.token();
      point[static_cast<std::size_t>(c)] = checked_coordinate(
          token, cursor.line, v, source, raw ? &point[static_cast<std::size_t>(c)] : nullptr);
    }
    if (has_normals)
      for (int c = 0; c < 3; ++c) cursor.token();
    cursor.skip_line();  // colours / texture coordinates
  }

  if (raw) require_face_count(*raw, num_faces, source);
  for (int f = 0; f < num_faces; ++f) {
    token = cursor.token();
    const int line = cursor.line;
    const int corners = checked_count(token, line, "corner count of face " + std::to_string(f), source);
    std::vector<int> polygon;
    for (int c = 0; c < corners; ++c) {
      token = cursor.token();
      const std::optional<long long> index = parse_number<long long>(token);
      if (!index || *index < 0 || *index > INT_MAX)
        throw MeshError(source, line_prefix(cursor.line) + "face " + std::to_string(f) +
                                    " has an invalid vertex index '" + std::string(token) + "'");
      polygon.push_back(static_cast<int>(*index));
    }
    if (!has_colours) {
      token = cursor.token_on_line();
      if (!token.empty() && token[0] != '#')
        throw MeshError(source, line_prefix(cursor.line) + "unexpected value '" + std::string(token) +
                                    "' after face " + std::to_string(f) +
                                    " (face colours need a COFF header)");
    }
    cursor.skip_line();
    if (raw && polygon != raw->polygons[static_cast<std::size_t>(f)])
      throw MeshError(source, line_prefix(line) + "OpenMesh read face " + std::to_string(f) +
                                  " differently (malformed file?)");
  }
}

std::size_t ply_type_size(std::string_view type);

// OpenMesh's readers trust the counts a file declares (a 15-byte OFF made it reserve 1 GiB for
// one face's corners), so before OpenMesh runs every count is bounded by what the bytes can hold.
void require_fits(long long count, std::size_t min_bytes_each, std::size_t bytes_left,
                  const std::string& what, const std::string& source) {
  if (count > 0 && static_cast<std::size_t>(count) > bytes_left / min_bytes_each)
    throw MeshError(source, "declares " + std::to_string(count) + " " + what + ", more than its remaining " +
                                std::to_string(bytes_left) + " bytes can hold (truncated or malformed file)");
}

void precheck_off_counts(std::string_view text, const std::string& source) {
  TextCursor cursor{text};
  const std::string_view header = cursor.token_on_line();
  if (header.find("OFF") == std::string_view::npos)
    throw MeshError(source,
                    "line 1: expected an OFF header, got '" + std::string(header.substr(0, 32)) + "'");
  const std::string_view after_header = cursor.token_on_line();
  if (after_header == "BINARY")
    throw MeshError(source,
                    "binary OFF is not supported (its counts cannot be checked; convert it to ASCII OFF)");
  if (!after_header.empty() && after_header[0] != '#')
    throw MeshError(source, "line 1: counts on the header line are not supported by OpenMesh's OFF reader");
  cursor.skip_line();
  const int num_vertices = checked_count(cursor.token(), cursor.line, "vertex count", source);
  const int num_faces = checked_count(cursor.token(), cursor.line, "face count", source);
  require_fits(num_vertices, 6, text.size() - cursor.pos, "vertices", source);  // "0 0 0\n"
  require_fits(num_faces, 8, text.size() - cursor.pos, "faces", source);        // "3 0 1 2\n"
  cursor.skip_line();
  for (int v = 0; v < num_vertices; ++v) {
    cursor.token();  // crosses blank lines, as OpenMesh does
    cursor.skip_line();
  }
  for (int f = 0; f < num_faces; ++f) {
    const std::string_view token = cursor.token();
    if (token.empty()) return;  // the full check after OpenMesh reports the missing faces
    const int corners =
        checked_count(token, cursor.line, "corner count of face " + std::to_string(f), source);
    require_fits(corners, 2, text.size() - cursor.pos, "corners in face " + std::to_string(f), source);
    cursor.skip_line();
  }
}

// PLY: every element count against the bytes after the header (a record takes at least one byte
// in binary, two in ASCII), and list-valued properties only with a one-byte count (uchar/char/
// uint8/int8), so no list can declare more entries than a record can carry.
void precheck_ply_counts(std::string_view text, const std::string& source) {
  TextCursor cursor{text};
  if (cursor.token_on_line() != "ply") throw MeshError(source, "line 1: expected 'ply'");
  struct Field {
    std::size_t size = 0;  // scalar, or a list's entry size
    bool is_list = false;
  };
  std::vector<long long> counts;
  std::vector<std::string> element_names;
  std::vector<std::vector<Field>> fields;  // per element
  bool ascii = true;
  bool has_format = false;
  bool ended = false;
  while (!cursor.at_end()) {
    const std::string_view keyword = cursor.token_on_line();
    if (keyword == "end_header") {
      cursor.skip_line();
      ended = true;
      break;
    }
    if (keyword == "format") {
      const std::string_view format = cursor.token_on_line();
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw MeshError(source,
                        line_prefix(cursor.line) + "unknown PLY format '" + std::string(format) + "'");
      ascii = format == "ascii";
      has_format = true;
      if (cursor.token_on_line() != "1.0")
        throw MeshError(source, line_prefix(cursor.line) + "expected PLY version 1.0");
    } else if (keyword == "element") {
      element_names.emplace_back(cursor.token_on_line());
      const std::string_view count = cursor.token_on_line();
      const std::optional<long long> value = parse_number<long long>(count);
      if (!value || *value < 0 || *value > INT_MAX)
        throw MeshError(source,
                        line_prefix(cursor.line) + "invalid element count '" + std::string(count) + "'");
      counts.push_back(*value);
      fields.emplace_back();
    } else if (keyword == "property") {
      if (counts.empty()) throw MeshError(source, line_prefix(cursor.line) + "property before any element");
      const std::string_view type = cursor.token_on_line();
      if (type == "list") {
        const std::string_view count_type = cursor.token_on_line();
        if (ply_type_size(count_type) != 1)
          throw MeshError(source, line_prefix(cursor.line) + "list property with a '" +
                                      std::string(count_type) +
                                      "' length (only one-byte lengths such as uchar are supported)");
        const std::size_t entry_size = ply_type_size(cursor.token_on_line());
        if (entry_size == 0)
          throw MeshError(source, line_prefix(cursor.line) + "list property with an unknown entry type");
        fields.back().push_back({entry_size, true});
      } else if (ply_type_size(type) == 0) {
        throw MeshError(source,
                        line_prefix(cursor.line) + "property of unknown type '" + std::string(type) + "'");
      } else {
        fields.back().push_back({ply_type_size(type), false});
      }
    } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      // OpenMesh's PLY reader hangs on some malformed headers (a libFuzzer finding), so the header
      // is held to the grammar before it runs.
      throw MeshError(source, line_prefix(cursor.line) + "unexpected '" + std::string(keyword.substr(0, 32)) +
                                  "' in the PLY header");
    }
    cursor.skip_line();
  }
  if (!ended) throw MeshError(source, "no end_header line");
  if (!has_format) throw MeshError(source, "no format line in the PLY header");
  if (std::find(element_names.begin(), element_names.end(), "vertex") == element_names.end() ||
      std::find(element_names.begin(), element_names.end(), "face") == element_names.end())
    throw MeshError(source, "the PLY header declares no vertex or no face element");
  long long records = 0;
  for (const long long count : counts) records += count;
  require_fits(records, ascii ? 2 : 1, text.size() - cursor.pos, "element records", source);

  // The body, record by record, so OpenMesh never reads past the end or parses a non-number
  // (it loops forever on some malformed bodies: libFuzzer findings).
  for (std::size_t e = 0; e < counts.size(); ++e)
    for (long long r = 0; r < counts[e]; ++r)
      for (const Field& field : fields[e]) {
        const std::string where = "element '" + element_names[e] + "' record " + std::to_string(r);
        if (ascii) {
          long long entries = 1;
          if (field.is_list) {
            const std::optional<long long> n = parse_number<long long>(cursor.token());
            if (!n || *n < 0 || *n > 255)
              throw MeshError(source, line_prefix(cursor.line) + where + ": invalid list length");
            entries = *n;
          }
          for (long long i = 0; i < entries; ++i)
            if (!parse_number<double>(cursor.token()))
              throw MeshError(source, line_prefix(cursor.line) + where + ": expected a number");
        } else {
          std::size_t bytes = field.size;
          if (field.is_list) {
            if (cursor.pos >= text.size()) throw MeshError(source, where + ": binary data ends early");
            bytes = 1 + static_cast<unsigned char>(text[cursor.pos]) * field.size;
          }
          if (bytes > text.size() - cursor.pos) throw MeshError(source, where + ": binary data ends early");
          cursor.pos += bytes;
        }
      }
}

// OBJ: "v x y z [...]" and "f a[/t[/n]] b ..." (1-based, negative = relative to the last vertex).
// With raw == nullptr it only validates (before OpenMesh runs: OpenMesh's OBJ reader crashes on a
// face that references a vertex not yet declared, a libFuzzer finding); with raw it also compares.
void check_obj_text(std::string_view text, RawImporter* raw, const std::string& source) {
  TextCursor cursor{text};
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> polygons;
  while (!cursor.at_end()) {
    const std::string_view keyword = cursor.token_on_line();
    const int line = cursor.line;
    if (keyword == "v") {
      const int v = static_cast<int>(points.size());
      std::array<double, 3> point{};
      for (int c = 0; c < 3; ++c) {
        const double* openmesh_value =
            raw && static_cast<std::size_t>(v) < raw->points.size()
                ? &raw->points[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)]
                : nullptr;
        point[static_cast<std::size_t>(c)] =
            checked_coordinate(cursor.token_on_line(), line, v, source, openmesh_value);
      }
      points.push_back(point);
    } else if (keyword == "f") {
      const int f = static_cast<int>(polygons.size());
      std::vector<int> polygon;
      for (std::string_view corner = cursor.token_on_line(); !corner.empty();
           corner = cursor.token_on_line()) {
        const std::string_view position = corner.substr(0, corner.find('/'));
        const std::optional<long long> index = parse_number<long long>(position);
        // Only vertices declared above: OpenMesh reads past its vertex list on a forward reference.
        if (!index || *index == 0 || *index > static_cast<long long>(points.size()) ||
            *index < -static_cast<long long>(points.size()))
          throw MeshError(source, line_prefix(line) + "face " + std::to_string(f) +
                                      " has an invalid vertex reference '" + std::string(corner) + "'");
        const long long zero_based = *index > 0 ? *index - 1 : static_cast<long long>(points.size()) + *index;
        const int vertex = static_cast<int>(zero_based);
        // OpenMesh would silently drop the repeated corner.
        if (std::find(polygon.begin(), polygon.end(), vertex) != polygon.end())
          throw MeshError(source, line_prefix(line) + "face " + std::to_string(f) + " repeats vertex " +
                                      std::to_string(vertex));
        polygon.push_back(vertex);
      }
      if (polygon.size() < 3)
        throw MeshError(source, line_prefix(line) + "face " + std::to_string(f) + " has " +
                                    std::to_string(polygon.size()) + " corners (a face needs at least 3)");
      polygons.push_back(std::move(polygon));
    }
    cursor.skip_line();
  }
  if (!raw) return;
  require_vertex_count(*raw, static_cast<int>(points.size()), source);
  require_face_count(*raw, static_cast<int>(polygons.size()), source);
  if (polygons != raw->polygons)
    throw MeshError(source, "OpenMesh read the faces differently (malformed file?)");
  raw->points = std::move(points);
}

// Size in bytes of a PLY scalar type, 0 when unknown.
std::size_t ply_type_size(std::string_view type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// PLY: checks the declared element counts. When the first element is a vertex with scalar
// properties, re-reads x, y, z in full precision: ASCII tokens always, binary only for double
// properties (OpenMesh stores them as float; binary floats are already exact).
void check_ply_text(std::string_view text, RawImporter& raw, const std::string& source) {
  struct Property {
    std::string name, type;
    bool is_list = false;
  };
  struct Element {
    std::string name;
    long long count = 0;
    std::vector<Property> properties;
  };
  TextCursor cursor{text};
  std::vector<Element> elements;
  std::string format;
  while (!cursor.at_end()) {
    const std::string_view keyword = cursor.token_on_line();
    if (keyword == "end_header") {
      cursor.skip_line();
      break;
    }
    if (keyword == "format") {
      format = std::string(cursor.token_on_line());
    } else if (keyword == "element") {
      Element element;
      element.name = std::string(cursor.token_on_line());
      element.count = parse_number<long long>(cursor.token_on_line()).value_or(-1);
      elements.push_back(std::move(element));
    } else if (keyword == "property" && !elements.empty()) {
      Property property;
      property.type = std::string(cursor.token_on_line());
      if (property.type == "list") {
        property.is_list = true;
        cursor.token_on_line();
        cursor.token_on_line();
      }
      property.name = std::string(cursor.token_on_line());
      elements.back().properties.push_back(std::move(property));
    }
    cursor.skip_line();
  }
  for (const Element& element : elements) {
    if (element.name == "vertex") require_vertex_count(raw, static_cast<int>(element.count), source);
    if (element.name == "face") require_face_count(raw, static_cast<int>(element.count), source);
  }
  if (elements.empty() || elements[0].name != "vertex") return;
  const std::vector<Property>& properties = elements[0].properties;
  std::size_t record_size = 0;
  for (const Property& property : properties) {
    if (property.is_list || ply_type_size(property.type) == 0) return;  // cannot locate the coordinates
    record_size += ply_type_size(property.type);
  }
  std::array<std::size_t, 3> column{};
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t c = 0; c < 3; ++c) {
    const auto it = std::find_if(properties.begin(), properties.end(),
                                 [&](const Property& property) { return property.name == names[c]; });
    if (it == properties.end())
      throw MeshError(source, std::string("vertex element has no '") + names[c] + "' property");
    column[c] = static_cast<std::size_t>(it - properties.begin());
  }

  if (format == "ascii") {
    for (std::size_t v = 0; v < raw.points.size(); ++v)
      for (std::size_t p = 0; p < properties.size(); ++p) {
        const std::string_view token = cursor.token();
        for (std::size_t c = 0; c < 3; ++c)
          if (column[c] == p)
            raw.points[v][c] =
                checked_coordinate(token, cursor.line, static_cast<int>(v), source, &raw.points[v][c]);
      }
    return;
  }
  const bool big_endian = format == "binary_big_endian";
  if (!big_endian && format != "binary_little_endian") return;
  if (cursor.pos + record_size * raw.points.size() > text.size())
    throw MeshError(source, "binary vertex data is shorter than the header declares");
  std::array<std::size_t, 3> byte_offset{};
  for (std::size_t c = 0; c < 3; ++c) {
    for (std::size_t p = 0; p < column[c]; ++p) byte_offset[c] += ply_type_size(properties[p].type);
    if (ply_type_size(properties[column[c]].type) != 8) return;  // only doubles lose precision in OpenMesh
  }
  for (std::size_t v = 0; v < raw.points.size(); ++v)
    for (std::size_t c = 0; c < 3; ++c) {
      std::array<unsigned char, 8> bytes;
      std::memcpy(bytes.data(), text.data() + cursor.pos + v * record_size + byte_offset[c], 8);
      if (big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes.begin(), bytes.end());
      const double value = std::bit_cast<double>(bytes);
      const auto seen = static_cast<float>(raw.points[v][c]);
      if (std::isfinite(value) &&
          std::bit_cast<std::uint32_t>(seen) != std::bit_cast<std::uint32_t>(static_cast<float>(value)))
        throw MeshError(source, "OpenMesh read coordinate " + std::to_string(c) + " of vertex " +
                                    std::to_string(v) +
                                    " differently from the binary data (malformed file?)");
      raw.points[v][c] = value;  // a NaN is kept for validate_mesh to reject
    }
}

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace

TriMesh read_mesh(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string source = path.string();
  std::error_code error;
  if (!fs::exists(path, error)) throw MeshError(source, "file not found");
  if (!fs::is_regular_file(path, error)) throw MeshError(source, "not a regular file");
  const std::string extension = lowercase_extension(path);
  if (extension != ".off" && extension != ".ply" && extension != ".obj")
    throw MeshError(source, "unsupported file extension '" + extension + "' (expected .off, .ply or .obj)");

  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception&) {
    throw MeshError(source, "cannot read the file");
  }
  if (text.empty()) throw MeshError(source, "file is empty");

  if (extension == ".off") {
    precheck_off_counts(text, source);
    check_off_text(text, nullptr, source);
  }
  if (extension == ".ply") precheck_ply_counts(text, source);
  if (extension == ".obj") check_obj_text(text, nullptr, source);

  RawImporter raw(source, text.size());
  {
    // OpenMesh's IOManager is a singleton whose reader modules keep per-read state in mutable
    // members, so concurrent reads (e.g. a parallel dataset load) must not overlap.
    static std::mutex openmesh_mutex;
    const std::lock_guard<std::mutex> lock(openmesh_mutex);
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::IOManager().read(source, raw, options))
      throw MeshError(source, "OpenMesh cannot read the file (malformed or unsupported " +
                                  extension.substr(1) + " content)");
  }
  if (extension == ".off") check_off_text(text, &raw, source);
  if (extension == ".obj") check_obj_text(text, &raw, source);
  if (extension == ".ply") check_ply_text(text, raw, source);

  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(raw.points.size()), 3);
  for (std::size_t v = 0; v < raw.points.size(); ++v)
    for (int c = 0; c < 3; ++c)
      mesh.V(static_cast<Eigen::Index>(v), c) = raw.points[v][static_cast<std::size_t>(c)];
  std::size_t num_triangles = 0;
  for (std::size_t f = 0; f < raw.polygons.size(); ++f) {
    if (raw.polygons[f].size() < 3)
      throw MeshError(source, "face " + std::to_string(f) + " has " + std::to_string(raw.polygons[f].size()) +
                                  " corners (a face needs at least 3)");
    num_triangles += raw.polygons[f].size() - 2;
  }
  if (num_triangles == 0) throw MeshError(source, "no faces (empty mesh or point cloud)");
  mesh.F.resize(static_cast<Eigen::Index>(num_triangles), 3);
  Eigen::Index row = 0;
  for (const std::vector<int>& polygon : raw.polygons)
    for (std::size_t c = 1; c + 1 < polygon.size(); ++c)  // fan around the first corner
      mesh.F.row(row++) << polygon[0], polygon[c], polygon[c + 1];
  return mesh;
}

TriMesh load_mesh(const std::filesystem::path& path, const ValidationOptions& options,
                  ValidationReport* report) {
  TriMesh mesh = read_mesh(path);
  ValidationReport local_report = validate_mesh(mesh, path.string(), options);
  for (const std::string& warning : local_report.warnings) log_warning(warning);
  if (report) *report = std::move(local_report);
  return mesh;
}

void write_off(const std::filesystem::path& path, const TriMesh& mesh) {
  std::string out;
  out.reserve(static_cast<std::size_t>(mesh.num_vertices()) * 72 +
              static_cast<std::size_t>(mesh.num_faces()) * 24 + 64);
  out += "OFF\n" + std::to_string(mesh.num_vertices()) + " " + std::to_string(mesh.num_faces()) + " 0\n";
  char buffer[128];
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    // %.17g: 17 significant digits round-trip every double exactly.
    const int n =
        std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g\n", mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
    out.append(buffer, static_cast<std::size_t>(n));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int n =
        std::snprintf(buffer, sizeof buffer, "3 %d %d %d\n", mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
    out.append(buffer, static_cast<std::size_t>(n));
  }
  write_file_atomic(path, out);
}

}  // namespace pr
