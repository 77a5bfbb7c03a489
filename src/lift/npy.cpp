#include "lift/npy.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "core/fs.h"

namespace pr {
namespace {

static_assert(std::endian::native == std::endian::little, "the .npy reader assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLength = 6;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& reason) {
  throw DatasetError(path.string() + ": " + reason);
}

// The value text of `'key': <value>` in a .npy header dict, up to the next top-level comma.
std::string header_value(const std::filesystem::path& path, const std::string& header,
                         const std::string& key) {
  const std::string quoted = "'" + key + "'";
  const auto at = header.find(quoted);
  if (at == std::string::npos) fail(path, "npy header has no '" + key + "' entry");
  auto colon = header.find(':', at + quoted.size());
  if (colon == std::string::npos) fail(path, "npy header entry '" + key + "' has no value");
  std::size_t begin = colon + 1;
  while (begin < header.size() && header[begin] == ' ') ++begin;
  std::size_t end = begin;
  int depth = 0;
  while (end < header.size()) {
    const char c = header[end];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if ((c == ',' && depth == 0) || (c == '}' && depth == 0)) break;
    ++end;
  }
  std::string value = header.substr(begin, end - begin);
  while (!value.empty() && value.back() == ' ') value.pop_back();
  return value;
}

}  // namespace

Mat read_npy_matrix(const std::filesystem::path& path, Eigen::Index expected_rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the feature file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kMagicLength + 4 || bytes.compare(0, kMagicLength, kMagic, kMagicLength) != 0)
    fail(path, "not a NumPy .npy file (bad magic)");
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_length = 0, header_start = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) |
                    (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail(path, "truncated npy header");
    for (int k = 0; k < 4; ++k)
      header_length |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
    header_start = 12;
  } else {
    fail(path, "unsupported npy format version " + std::to_string(major));
  }
  if (bytes.size() < header_start + header_length) fail(path, "truncated npy header");
  const std::string header = bytes.substr(header_start, header_length);
  const std::string descr = header_value(path, header, "descr");
  std::size_t item = 0;
  if (descr == "'<f4'")
    item = 4;
  else if (descr == "'<f8'")
    item = 8;
  else
    fail(path, "dtype " + descr + " is not little-endian float32 '<f4' or float64 '<f8'");
  const std::string fortran = header_value(path, header, "fortran_order");
  if (fortran == "True") fail(path, "fortran_order True: save a C-order array (np.ascontiguousarray)");
  if (fortran != "False") fail(path, "npy header fortran_order is '" + fortran + "'");
  const std::string shape_text = header_value(path, header, "shape");
  static const std::regex shape_2d(R"(\(\s*(\d+)\s*,\s*(\d+)\s*,?\s*\))");
  std::smatch match;
  if (!std::regex_match(shape_text, match, shape_2d))
    fail(path, "shape " + shape_text + " is not 2-D (#vertices, channels)");
  const auto rows = static_cast<Eigen::Index>(std::stoll(match[1].str()));
  const auto cols = static_cast<Eigen::Index>(std::stoll(match[2].str()));
  if (expected_rows >= 0 && rows != expected_rows)
    fail(path, "shape " + shape_text + " has " + std::to_string(rows) + " rows, the mesh has " +
                   std::to_string(expected_rows) + " vertices");
  if (cols < 1) fail(path, "shape " + shape_text + " has no channels");
  const std::size_t data_start = header_start + header_length;
  const std::size_t count = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (bytes.size() != data_start + count * item)
    fail(path, "data has " + std::to_string(bytes.size() - data_start) + " bytes, shape " + shape_text +
                   " needs " + std::to_string(count * item));
  Mat values(rows, cols);
  const char* data = bytes.data() + data_start;
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) {
      const std::size_t at =
          (static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)) * item;
      double value;
      if (item == 4) {
        float f;
        std::memcpy(&f, data + at, 4);
        value = f;
      } else {
        std::memcpy(&value, data + at, 8);
      }
      if (!std::isfinite(value))
        fail(path, "non-finite value at row " + std::to_string(r) + ", column " + std::to_string(c));
      values(r, c) = value;
    }
  return values;
}

void write_npy_matrix(const std::filesystem::path& path, const Mat& values, bool float32) {
  std::string header = "{'descr': '" + std::string(float32 ? "<f4" : "<f8") +
                       "', 'fortran_order': False, 'shape': (" + std::to_string(values.rows()) + ", " +
                       std::to_string(values.cols()) + "), }";
  // NumPy pads the header with spaces and a final newline so the data starts 64-byte aligned.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string bytes(kMagic, kMagicLength);
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  bytes.push_back(static_cast<char>(header.size() & 0xff));
  bytes.push_back(static_cast<char>((header.size() >> 8) & 0xff));
  bytes += header;
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      char buffer[8];
      if (float32) {
        const auto f = static_cast<float>(values(r, c));
        std::memcpy(buffer, &f, 4);
        bytes.append(buffer, 4);
      } else {
        const double d = values(r, c);
        std::memcpy(buffer, &d, 8);
        bytes.append(buffer, 8);
      }
    }
  write_file_atomic(path, bytes);
}

std::filesystem::path external_feature_path(const std::filesystem::path& dataset_folder,
                                            const std::string& feature_name, const std::string& shape_id) {
  return dataset_folder / "features" / feature_name / (shape_id + ".npy");
}

}  // namespace pr
