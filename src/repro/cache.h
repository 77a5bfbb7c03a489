#pragma once
// Content-addressed cache for meshes, operators, spectra and descriptors.
// key = SHA-256(stage name, stage version, canonical stage config (JSON, sorted keys), upstream keys).
// Entries are files <root>/<stage>/<key[0:2]>/<key>.bin holding a header, the payload and the
// payload's SHA-256; writes are atomic (temp + rename). A corrupt or truncated entry is detected
// on read, reported with a warning, deleted and recomputed.
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.h"
#include "mesh/trimesh.h"

namespace pr {

std::string cache_key(const std::string& stage, int version, const nlohmann::json& config,
                      const std::vector<std::string>& upstream = {});

// Content hashes of computed inputs that have no cache key of their own (a descriptor after a
// table's own transform, a point map): SHA-256 of the exact bytes, so equal inputs share entries.
std::string matrix_content_hash(const Mat& matrix);
std::string ints_content_hash(const std::vector<int>& values);

struct CacheStageStats {
  int hits = 0;
  int misses = 0;
  int corrupt = 0;
  int computed = 0;  // entries computed by matrix()/blob() (a miss of load_* alone is not counted)
  double compute_seconds = 0;
};

class Cache {
 public:
  // enabled = false: every lookup misses and nothing is written (--no-cache).
  explicit Cache(std::filesystem::path root, bool enabled = true);

  std::optional<std::string> load_blob(const std::string& stage, const std::string& key);
  void store_blob(const std::string& stage, const std::string& key, const std::string& bytes);

  std::optional<Mat> load_matrix(const std::string& stage, const std::string& key);
  void store_matrix(const std::string& stage, const std::string& key, const Mat& matrix);

  // Load or compute + store; records hits/misses/compute time per stage. Thread-safe.
  Mat matrix(const std::string& stage, const std::string& key, const std::function<Mat()>& compute);
  std::string blob(const std::string& stage, const std::string& key,
                   const std::function<std::string()>& compute);
  // A small structured result: the same as blob() with the JSON text as payload. Finite doubles
  // round-trip exactly (shortest representation that reads back equal); NaN would become null, so
  // numeric results that may hold NaN are stored with matrix() instead.
  std::optional<nlohmann::json> load_json(const std::string& stage, const std::string& key);
  void store_json(const std::string& stage, const std::string& key, const nlohmann::json& value);
  nlohmann::json json(const std::string& stage, const std::string& key,
                      const std::function<nlohmann::json()>& compute);
  // A mesh (pack_mesh's matrix): a stored matrix of the wrong size is discarded and recomputed.
  TriMesh mesh(const std::string& stage, const std::string& key, const std::function<TriMesh()>& compute);

  // Only stages for which `allow(stage)` is true are written from now on; the others still load.
  // A shard run (`--shard i/n`) keeps everything derived from stand-in data out of the cache.
  void restrict_writes(std::function<bool(const std::string& stage)> allow) {
    write_allowed_ = std::move(allow);
  }

  std::map<std::string, CacheStageStats> stats() const;
  const std::filesystem::path& root() const { return root_; }
  bool enabled() const { return enabled_; }

  // Maintenance for `paper_repro cache`: entry count/bytes per stage, verify all, clear.
  struct Usage {
    std::string stage;
    std::size_t entries = 0;
    std::uintmax_t bytes = 0;
  };
  std::vector<Usage> usage() const;
  std::size_t verify_all(std::vector<std::string>* corrupt_paths = nullptr) const;  // returns #ok
  // Removes the temporary files (<entry>.bin.tmp.<pid>.<n>) of writers that no longer run, i.e.
  // processes killed between writing and renaming; returns how many. Entries themselves are never
  // half-written (rename is atomic), so these are the only debris an interrupted run leaves.
  // Liveness is judged on this host: on a cache shared across machines, run it with no writers.
  std::size_t remove_orphaned_temporaries() const;
  void clear();

 private:
  std::filesystem::path entry_path(const std::string& stage, const std::string& key) const;
  // An intact blob that does not decode as its stage's type: warned, removed, counted as a miss.
  void discard_undecodable(const std::string& stage, const std::string& key, const std::string& reason);
  // Times `compute`, stores its result with `store` and counts it as computed.
  template <typename Value>
  Value compute_and_store(const std::string& stage, const std::function<Value()>& compute,
                          const std::function<void(const Value&)>& store);
  std::filesystem::path root_;
  bool enabled_;
  std::function<bool(const std::string&)> write_allowed_;
  mutable std::mutex mutex_;
  std::map<std::string, CacheStageStats> stats_;
};

// A cache payload of several parts in order: matrices (exact doubles, NaN-safe) and JSON values
// (text, small structured results). Readers take the parts in the order they were written and
// throw CacheCorruptionError on a truncated or mistyped payload.
class PayloadWriter {
 public:
  PayloadWriter& add(const Mat& matrix);
  PayloadWriter& add(const nlohmann::json& value);
  PayloadWriter& add(const std::vector<int>& values);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};
class PayloadReader {
 public:
  explicit PayloadReader(const std::string& bytes) : bytes_(bytes) {}
  Mat matrix();
  nlohmann::json json();
  std::vector<int> ints();
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::string part(char tag);
  const std::string& bytes_;
  std::size_t at_ = 0;
};

// A mesh as one matrix: row 0 = (#V, #F, 0), then the vertices, then the faces (indices are exact in
// a double). unpack_mesh throws CacheCorruptionError when the sizes do not match the matrix.
Mat pack_mesh(const TriMesh& mesh);
TriMesh unpack_mesh(const Mat& packed);

// Matrix <-> bytes (dimensions + little-endian doubles), used by the cache and by tests.
std::string serialize_matrix(const Mat& matrix);
Mat deserialize_matrix(const std::string& bytes);  // throws CacheCorruptionError on malformed input

}  // namespace pr
