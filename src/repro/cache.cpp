#include "repro/cache.h"

#include <signal.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"
#include "core/sha256.h"

namespace pr {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr char kMagic[] = "PRCACHE1";
constexpr std::size_t kMagicSize = 8;
constexpr std::size_t kHeaderSize = kMagicSize + 8;  // magic + u64 payload size
constexpr std::size_t kDigestSize = 64;              // hex SHA-256 of the payload

// One canonical form per value: integral doubles become integers (16 and 16.0 hash alike),
// -0 becomes 0, non-finite numbers become strings (JSON has none and dump() would write null).
json canonical(const json& value) {
  if (value.is_object()) {
    json out = json::object();
    for (const auto& [key, item] : value.items()) out[key] = canonical(item);
    return out;
  }
  if (value.is_array()) {
    json out = json::array();
    for (const auto& item : value) out.push_back(canonical(item));
    return out;
  }
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == std::trunc(v) && std::fabs(v) < 9.007199254740992e15) {
      return static_cast<std::int64_t>(v);
    }
    return v;
  }
  if (value.is_number_unsigned() &&
      value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return static_cast<std::int64_t>(value.get<std::uint64_t>());
  }
  return value;
}

void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

std::uint64_t get_u64(const char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// Names become path components: no separators, no "..", nothing a shell would trip over.
void check_name(const std::string& what, const std::string& name) {
  bool ok = !name.empty() && name.size() <= 128 && name[0] != '.';
  for (const char c : name) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  }
  if (!ok) throw InvalidInputError("cache: invalid " + what + " name '" + name + "'");
}

// Parses a blob file; returns the payload or sets `reason`.
std::optional<std::string> decode_entry(const std::string& bytes, std::string& reason) {
  if (bytes.size() < kHeaderSize + kDigestSize) {
    reason = "truncated: " + std::to_string(bytes.size()) + " bytes";
    return std::nullopt;
  }
  if (std::memcmp(bytes.data(), kMagic, kMagicSize) != 0) {
    reason = "bad magic";
    return std::nullopt;
  }
  const std::uint64_t size = get_u64(bytes.data() + kMagicSize);
  if (size != bytes.size() - kHeaderSize - kDigestSize) {
    reason = "size mismatch: header says " + std::to_string(size) + " payload bytes, file has " +
             std::to_string(bytes.size() - kHeaderSize - kDigestSize);
    return std::nullopt;
  }
  std::string payload = bytes.substr(kHeaderSize, size);
  if (sha256_hex(payload) != bytes.substr(kHeaderSize + size)) {
    reason = "checksum mismatch";
    return std::nullopt;
  }
  return payload;
}

std::optional<std::string> read_if_exists(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool is_entry_file(const fs::directory_entry& entry) {
  return entry.is_regular_file() && entry.path().extension() == ".bin";
}

}  // namespace

std::string cache_key(const std::string& stage, int version, const nlohmann::json& config,
                      const std::vector<std::string>& upstream) {
  const std::string canonical_config = canonical(config).dump(-1, ' ', false, json::error_handler_t::replace);
  // Length-prefixed fields, so ("ab","c") and ("a","bc") never collide.
  Sha256 hash;
  hash.update("paper_repro cache key v1");
  hash.update_u64(stage.size()).update(stage);
  hash.update_u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(version)));
  hash.update_u64(canonical_config.size()).update(canonical_config);
  hash.update_u64(upstream.size());
  for (const auto& key : upstream) hash.update_u64(key.size()).update(key);
  return hash.hex_digest();
}

std::string matrix_content_hash(const Mat& matrix) {
  Sha256 hash;
  hash.update("matrix");
  hash.update_u64(static_cast<std::uint64_t>(matrix.rows()))
      .update_u64(static_cast<std::uint64_t>(matrix.cols()));
  // The exact bytes (little-endian doubles, as serialize_matrix writes them on the hosts we target).
  hash.update(matrix.data(), sizeof(double) * static_cast<std::size_t>(matrix.size()));
  return hash.hex_digest();
}

std::string ints_content_hash(const std::vector<int>& values) {
  Sha256 hash;
  hash.update("ints");
  hash.update_u64(values.size());
  hash.update(values.data(), sizeof(int) * values.size());
  return hash.hex_digest();
}

Cache::Cache(std::filesystem::path root, bool enabled) : root_(std::move(root)), enabled_(enabled) {}

std::filesystem::path Cache::entry_path(const std::string& stage, const std::string& key) const {
  check_name("stage", stage);
  check_name("key", key);
  return root_ / stage / key.substr(0, 2) / (key + ".bin");
}

std::optional<std::string> Cache::load_blob(const std::string& stage, const std::string& key) {
  const fs::path path = entry_path(stage, key);
  std::optional<std::string> payload;
  bool corrupt = false;
  if (enabled_) {
    if (const auto bytes = read_if_exists(path)) {
      std::string reason;
      payload = decode_entry(*bytes, reason);
      if (!payload) {
        corrupt = true;
        log_warning("cache entry " + path.string() + " is corrupt (" + reason + "); recomputing");
        std::error_code ec;
        fs::remove(path, ec);
      }
    }
  }
  std::lock_guard lock(mutex_);
  CacheStageStats& stats = stats_[stage];
  if (payload) {
    ++stats.hits;
  } else {
    ++stats.misses;
  }
  if (corrupt) ++stats.corrupt;
  return payload;
}

void Cache::store_blob(const std::string& stage, const std::string& key, const std::string& bytes) {
  const fs::path path = entry_path(stage, key);
  if (!enabled_ || (write_allowed_ && !write_allowed_(stage))) return;
  std::string entry;
  entry.reserve(kHeaderSize + bytes.size() + kDigestSize);
  entry.append(kMagic, kMagicSize);
  put_u64(entry, bytes.size());
  entry += bytes;
  entry += sha256_hex(bytes);
  // Temp + rename: concurrent writers of one key each rename a complete file; the last one wins.
  write_file_atomic(path, entry);
}

std::optional<Mat> Cache::load_matrix(const std::string& stage, const std::string& key) {
  auto bytes = load_blob(stage, key);
  if (!bytes) return std::nullopt;
  try {
    return deserialize_matrix(*bytes);
  } catch (const CacheCorruptionError& error) {
    // Intact blob but not a matrix (e.g. a stage that changed its payload without a version bump).
    discard_undecodable(stage, key, error.what());
    return std::nullopt;
  }
}

void Cache::discard_undecodable(const std::string& stage, const std::string& key, const std::string& reason) {
  const fs::path path = entry_path(stage, key);
  log_warning("cache entry " + path.string() + " is corrupt (" + reason + "); recomputing");
  std::error_code ec;
  fs::remove(path, ec);
  std::lock_guard lock(mutex_);
  CacheStageStats& stats = stats_[stage];
  --stats.hits;
  ++stats.misses;
  ++stats.corrupt;
}

template <typename Value>
Value Cache::compute_and_store(const std::string& stage, const std::function<Value()>& compute,
                               const std::function<void(const Value&)>& store) {
  const auto start = std::chrono::steady_clock::now();
  Value result = compute();
  const double elapsed = seconds_since(start);
  store(result);
  std::lock_guard lock(mutex_);
  stats_[stage].compute_seconds += elapsed;
  ++stats_[stage].computed;
  return result;
}

void Cache::store_matrix(const std::string& stage, const std::string& key, const Mat& matrix) {
  store_blob(stage, key, serialize_matrix(matrix));
}

Mat Cache::matrix(const std::string& stage, const std::string& key, const std::function<Mat()>& compute) {
  if (auto cached = load_matrix(stage, key)) return std::move(*cached);
  return compute_and_store<Mat>(stage, compute, [&](const Mat& value) { store_matrix(stage, key, value); });
}

std::string Cache::blob(const std::string& stage, const std::string& key,
                        const std::function<std::string()>& compute) {
  if (auto cached = load_blob(stage, key)) return std::move(*cached);
  return compute_and_store<std::string>(stage, compute,
                                        [&](const std::string& value) { store_blob(stage, key, value); });
}

std::optional<nlohmann::json> Cache::load_json(const std::string& stage, const std::string& key) {
  auto bytes = load_blob(stage, key);
  if (!bytes) return std::nullopt;
  try {
    return nlohmann::json::parse(*bytes);
  } catch (const nlohmann::json::exception& error) {
    // Intact blob but not JSON (a payload change without a version bump): recompute it.
    discard_undecodable(stage, key, error.what());
    return std::nullopt;
  }
}

void Cache::store_json(const std::string& stage, const std::string& key, const nlohmann::json& value) {
  store_blob(stage, key, value.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict));
}

nlohmann::json Cache::json(const std::string& stage, const std::string& key,
                           const std::function<nlohmann::json()>& compute) {
  if (auto cached = load_json(stage, key)) return std::move(*cached);
  return compute_and_store<nlohmann::json>(
      stage, compute, [&](const nlohmann::json& value) { store_json(stage, key, value); });
}

TriMesh Cache::mesh(const std::string& stage, const std::string& key,
                    const std::function<TriMesh()>& compute) {
  if (auto cached = load_matrix(stage, key)) {
    try {
      return unpack_mesh(*cached);
    } catch (const CacheCorruptionError& error) {
      discard_undecodable(stage, key, error.what());
    }
  }
  return unpack_mesh(compute_and_store<Mat>(
      stage, [&] { return pack_mesh(compute()); },
      [&](const Mat& value) { store_matrix(stage, key, value); }));
}

Mat pack_mesh(const TriMesh& mesh) {
  Mat packed(1 + mesh.num_vertices() + mesh.num_faces(), 3);
  packed.row(0) << mesh.num_vertices(), mesh.num_faces(), 0;
  packed.middleRows(1, mesh.num_vertices()) = mesh.V;
  packed.bottomRows(mesh.num_faces()) = mesh.F.cast<double>();
  return packed;
}

TriMesh unpack_mesh(const Mat& packed) {
  if (packed.rows() < 1 || packed.cols() != 3)
    throw CacheCorruptionError("packed mesh is not a (1 + #V + #F) x 3 matrix");
  const double vertices = packed(0, 0), faces = packed(0, 1);
  if (!(vertices >= 0 && faces >= 0) || vertices != std::floor(vertices) || faces != std::floor(faces) ||
      static_cast<double>(packed.rows()) != 1 + vertices + faces)
    throw CacheCorruptionError("packed mesh has the wrong size");
  TriMesh mesh;
  mesh.V = packed.middleRows(1, static_cast<Eigen::Index>(vertices));
  mesh.F = packed.bottomRows(static_cast<Eigen::Index>(faces)).cast<int>();
  return mesh;
}

std::map<std::string, CacheStageStats> Cache::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::vector<Cache::Usage> Cache::usage() const {
  std::vector<Usage> result;
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) return result;
  std::map<std::string, Usage> by_stage;
  for (const auto& stage_dir : fs::directory_iterator(root_)) {
    if (!stage_dir.is_directory()) continue;
    Usage usage;
    usage.stage = stage_dir.path().filename().string();
    for (const auto& entry : fs::recursive_directory_iterator(stage_dir.path())) {
      if (!is_entry_file(entry)) continue;
      ++usage.entries;
      usage.bytes += entry.file_size();
    }
    if (usage.entries > 0) by_stage[usage.stage] = usage;
  }
  for (auto& [stage, usage] : by_stage) result.push_back(usage);
  return result;
}

std::size_t Cache::verify_all(std::vector<std::string>* corrupt_paths) const {
  std::size_t ok = 0;
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) return 0;
  std::vector<fs::path> entries;
  for (const auto& entry : fs::recursive_directory_iterator(root_)) {
    if (is_entry_file(entry)) entries.push_back(entry.path());
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& path : entries) {
    std::string reason = "unreadable";
    const auto bytes = read_if_exists(path);
    if (bytes && decode_entry(*bytes, reason)) {
      ++ok;
    } else if (corrupt_paths) {
      corrupt_paths->push_back(path.string() + " (" + reason + ")");
    }
  }
  return ok;
}

std::size_t Cache::remove_orphaned_temporaries() const {
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) return 0;
  std::vector<fs::path> orphans;
  for (const auto& entry : fs::recursive_directory_iterator(root_)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    const std::size_t marker = name.find(".bin.tmp.");
    if (marker == std::string::npos) continue;
    const std::string rest = name.substr(marker + 9);  // "<pid>.<n>"
    long long pid = 0;
    const auto [end, parse_error] = std::from_chars(rest.data(), rest.data() + rest.size(), pid);
    if (parse_error != std::errc() || end == rest.data() || *end != '.' || pid <= 0) continue;
    const bool alive = ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
    if (!alive) orphans.push_back(entry.path());
  }
  std::size_t removed = 0;
  for (const auto& path : orphans)
    if (fs::remove(path, ec)) ++removed;
  return removed;
}

void Cache::clear() {
  // Only our own files (<stage>/<xx>/<key>.bin and leftover temp files) are removed, so a cache
  // root pointed at a shared folder by mistake loses nothing else.
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) return;
  for (const auto& stage_dir : fs::directory_iterator(root_)) {
    if (!stage_dir.is_directory()) continue;
    for (const auto& shard : fs::directory_iterator(stage_dir.path())) {
      if (!shard.is_directory()) continue;
      for (const auto& entry : fs::directory_iterator(shard.path())) {
        const std::string name = entry.path().filename().string();
        if (entry.is_regular_file() &&
            (entry.path().extension() == ".bin" || name.find(".bin.tmp.") != std::string::npos)) {
          fs::remove(entry.path(), ec);
        }
      }
      if (fs::is_empty(shard.path(), ec)) fs::remove(shard.path(), ec);
    }
    if (fs::is_empty(stage_dir.path(), ec)) fs::remove(stage_dir.path(), ec);
  }
  std::lock_guard lock(mutex_);
  stats_.clear();
}

namespace {

void append_part(std::string& out, char tag, const std::string& part) {
  out += tag;
  put_u64(out, part.size());
  out += part;
}

}  // namespace

PayloadWriter& PayloadWriter::add(const Mat& matrix) {
  append_part(bytes_, 'M', serialize_matrix(matrix));
  return *this;
}

PayloadWriter& PayloadWriter::add(const nlohmann::json& value) {
  append_part(bytes_, 'J', value.dump(-1, ' ', false, json::error_handler_t::replace));
  return *this;
}

PayloadWriter& PayloadWriter::add(const std::vector<int>& values) {
  std::string part;
  part.reserve(8 * values.size());
  for (const int v : values) put_u64(part, static_cast<std::uint64_t>(static_cast<std::int64_t>(v)));
  append_part(bytes_, 'I', part);
  return *this;
}

std::string PayloadReader::part(char tag) {
  if (at_ + 9 > bytes_.size() || bytes_[at_] != tag)
    throw CacheCorruptionError(std::string("payload: expected a part of type '") + tag + "' at byte " +
                               std::to_string(at_));
  const std::uint64_t size = get_u64(bytes_.data() + at_ + 1);
  if (size > bytes_.size() - at_ - 9)
    throw CacheCorruptionError("payload: truncated part at byte " + std::to_string(at_));
  std::string out = bytes_.substr(at_ + 9, size);
  at_ += 9 + size;
  return out;
}

Mat PayloadReader::matrix() { return deserialize_matrix(part('M')); }

nlohmann::json PayloadReader::json() {
  try {
    return nlohmann::json::parse(part('J'));
  } catch (const nlohmann::json::exception& error) {
    throw CacheCorruptionError(std::string("payload: bad JSON part: ") + error.what());
  }
}

std::vector<int> PayloadReader::ints() {
  const std::string bytes = part('I');
  if (bytes.size() % 8 != 0) throw CacheCorruptionError("payload: integer part is not a multiple of 8 bytes");
  std::vector<int> values(bytes.size() / 8);
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = static_cast<int>(static_cast<std::int64_t>(get_u64(bytes.data() + 8 * i)));
  return values;
}

std::string serialize_matrix(const Mat& matrix) {
  std::string out;
  out.reserve(16 + 8 * static_cast<std::size_t>(matrix.size()));
  put_u64(out, static_cast<std::uint64_t>(matrix.rows()));
  put_u64(out, static_cast<std::uint64_t>(matrix.cols()));
  for (Eigen::Index i = 0; i < matrix.size(); ++i) {
    std::uint64_t bits;
    const double value = matrix.data()[i];
    std::memcpy(&bits, &value, sizeof bits);
    put_u64(out, bits);
  }
  return out;
}

Mat deserialize_matrix(const std::string& bytes) {
  if (bytes.size() < 16) throw CacheCorruptionError("matrix payload shorter than its 16-byte header");
  const std::uint64_t rows = get_u64(bytes.data());
  const std::uint64_t cols = get_u64(bytes.data() + 8);
  const std::uint64_t available = (bytes.size() - 16) / 8;
  if ((bytes.size() - 16) % 8 != 0 || (cols != 0 && rows > available / cols) || rows * cols != available) {
    throw CacheCorruptionError("matrix payload of " + std::to_string(bytes.size()) + " bytes does not hold " +
                               std::to_string(rows) + "x" + std::to_string(cols) + " doubles");
  }
  Mat matrix(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (Eigen::Index i = 0; i < matrix.size(); ++i) {
    const std::uint64_t bits = get_u64(bytes.data() + 16 + 8 * i);
    std::memcpy(matrix.data() + i, &bits, sizeof bits);
  }
  return matrix;
}

}  // namespace pr
