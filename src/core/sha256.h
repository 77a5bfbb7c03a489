#pragma once
// SHA-256 (FIPS 180-4) for content-addressed cache keys, mesh hashes and manifest checksums, computed
// by OpenSSL's libcrypto (EVP): a checksum every cache entry depends on should come from a library
// that is audited and hardware-accelerated, not from a hand-written compression function.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX, kept out of this header

namespace pr {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  Sha256(Sha256&& other) noexcept;
  Sha256& operator=(Sha256&& other) noexcept;

  Sha256& update(const void* data, std::size_t size);
  Sha256& update(std::string_view text) { return update(text.data(), text.size()); }
  // Fixed-width little-endian encoding so hashes are identical on every platform we target.
  Sha256& update_u64(std::uint64_t value);
  Sha256& update_f64(double value);
  // Finalises on the first call (later updates are an error); later calls return the same digest.
  std::string hex_digest();

 private:
  evp_md_ctx_st* context_ = nullptr;
  std::string digest_;  // set once finalised
};

std::string sha256_hex(std::string_view text);
// Hash of a file's bytes; throws DatasetError naming the file if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace pr
