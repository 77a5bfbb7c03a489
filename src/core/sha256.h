#pragma once
// SHA-256 (FIPS 180-4) for content-addressed cache keys, mesh hashes and manifest checksums.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace pr {

class Sha256 {
 public:
  Sha256();
  Sha256& update(const void* data, std::size_t size);
  Sha256& update(std::string_view text) { return update(text.data(), text.size()); }
  // Fixed-width little-endian encoding so hashes are identical on every platform we target.
  Sha256& update_u64(std::uint64_t value);
  Sha256& update_f64(double value);
  std::string hex_digest();  // finalises; the object must not be updated afterwards

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
  bool finished_ = false;
};

std::string sha256_hex(std::string_view text);
// Hash of a file's bytes; throws DatasetError naming the file if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace pr
