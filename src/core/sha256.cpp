#include "core/sha256.h"

#include <openssl/evp.h>

#include <bit>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace pr {

namespace {
// A libcrypto call that fails means a broken installation, not bad input.
void require(int ok, const char* what) {
  if (ok != 1) throw ExternalToolError(std::string("Sha256: OpenSSL ") + what + " failed");
}
}  // namespace

Sha256::Sha256() : context_(EVP_MD_CTX_new()) {
  if (context_ == nullptr) throw ExternalToolError("Sha256: OpenSSL EVP_MD_CTX_new failed");
  require(EVP_DigestInit_ex(context_, EVP_sha256(), nullptr), "EVP_DigestInit_ex");
}

Sha256::~Sha256() { EVP_MD_CTX_free(context_); }

Sha256::Sha256(Sha256&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)), digest_(std::move(other.digest_)) {}

Sha256& Sha256::operator=(Sha256&& other) noexcept {
  if (this != &other) {
    EVP_MD_CTX_free(context_);
    context_ = std::exchange(other.context_, nullptr);
    digest_ = std::move(other.digest_);
  }
  return *this;
}

Sha256& Sha256::update(const void* data, std::size_t size) {
  if (!digest_.empty()) throw std::logic_error("Sha256::update after hex_digest");
  require(EVP_DigestUpdate(context_, data, size), "EVP_DigestUpdate");
  return *this;
}

Sha256& Sha256::update_u64(std::uint64_t value) {
  std::uint8_t le[8];
  for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(value >> (8 * i));
  return update(le, 8);
}

Sha256& Sha256::update_f64(double value) {
  if (value == 0.0) value = 0.0;  // -0.0 and 0.0 hash alike
  return update_u64(std::bit_cast<std::uint64_t>(value));
}

std::string Sha256::hex_digest() {
  if (digest_.empty()) {
    unsigned char bytes[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    require(EVP_DigestFinal_ex(context_, bytes, &length), "EVP_DigestFinal_ex");
    static const char* digits = "0123456789abcdef";
    digest_.reserve(2 * length);
    for (unsigned int i = 0; i < length; ++i) {
      digest_.push_back(digits[bytes[i] >> 4]);
      digest_.push_back(digits[bytes[i] & 0xf]);
    }
  }
  return digest_;
}

std::string sha256_hex(std::string_view text) { return Sha256().update(text).hex_digest(); }

std::string sha256_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DatasetError(path.string() + ": cannot open file for checksum");
  Sha256 hasher;
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    hasher.update(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw DatasetError(path.string() + ": read error while computing its checksum");
  return hasher.hex_digest();
}

}  // namespace pr
