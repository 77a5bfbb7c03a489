// src/core: known-answer tests for SHA-256 (FIPS 180-2 appendix vectors) and the seeded generator,
// the union-find every component count depends on, and the glog capture of library messages.
#include <doctest/doctest.h>

#include <glog/logging.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/library_log.h"
#include "core/recent_cache.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "core/union_find.h"

namespace {

// Runs `body` with the process's stderr (fd 2) redirected to a file; returns what was written.
template <typename Body>
std::string captured_stderr(Body body) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("pr_core_test_stderr." + std::to_string(::getpid()));
  std::fflush(stderr);
  const int saved = ::dup(2);
  FILE* sink = std::fopen(file.c_str(), "w");
  REQUIRE(sink != nullptr);
  ::dup2(::fileno(sink), 2);
  body();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(sink);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(file);
  return text.str();
}

long count_of(const std::string& message) {
  for (const pr::LibraryLogEntry& entry : pr::library_log())
    if (entry.message == message) return entry.count;
  return 0;
}

}  // namespace

TEST_CASE("glog warnings are counted by message, never printed, and glog is initialised once") {
  pr::init_library_logging();
  pr::init_library_logging();  // idempotent
  CHECK(google::IsGoogleLoggingInitialized());
  const std::string printed = captured_stderr([] {
    for (int i = 0; i < 3; ++i) LOG(WARNING) << "Trying to extract roots from a constant polynomial.";
    LOG(ERROR) << "a solver error";
    LOG(INFO) << "an info line";
  });
  CHECK(printed.empty());
  CHECK(count_of("Trying to extract roots from a constant polynomial.") == 3);
  CHECK(count_of("a solver error") == 1);
  CHECK(count_of("an info line") == 0);  // below WARNING: neither printed nor kept
  bool found = false;
  for (const pr::LibraryLogEntry& entry : pr::library_log())
    if (entry.message == "a solver error") {
      found = true;
      CHECK(entry.severity == "ERROR");
      CHECK(entry.where.find("core_test.cpp:") == 0);
    }
  CHECK(found);
}

TEST_CASE("distinct library messages beyond the cap are counted in one entry") {
  pr::init_library_logging();
  for (std::size_t i = 0; i < 2 * pr::kMaxLibraryLogEntries; ++i) LOG(WARNING) << "distinct message " << i;
  const auto entries = pr::library_log();
  CHECK(entries.size() <= pr::kMaxLibraryLogEntries);
  CHECK(entries.back().where == "(other)");
  CHECK(entries.back().count > 0);
}

TEST_CASE("SHA-256 of the FIPS 180-2 test messages") {
  CHECK(pr::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(pr::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(pr::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a' (1 MB), fed in uneven pieces so block boundaries fall inside updates.
  pr::Sha256 hasher;
  const std::string piece(997, 'a');
  std::size_t fed = 0;
  while (fed + piece.size() <= 1000000) {
    hasher.update(piece);
    fed += piece.size();
  }
  hasher.update(std::string(1000000 - fed, 'a'));
  CHECK(hasher.hex_digest() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  CHECK(hasher.hex_digest() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");  // stable
}

TEST_CASE("SHA-256 of a file equals the hash of its bytes, and a missing file names itself") {
  const auto path =
      std::filesystem::temp_directory_path() / ("pr_core_test_" + std::to_string(::getpid()) + ".bin");
  { std::ofstream(path, std::ios::binary) << "abc"; }
  CHECK(pr::sha256_file(path) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(pr::sha256_file(path), doctest::Contains(path.string().c_str()));
}

TEST_CASE("fixed-width encodings: u64 little-endian, -0.0 hashes as 0.0") {
  CHECK(pr::Sha256().update_u64(0x0102030405060708ULL).hex_digest() ==
        pr::sha256_hex(std::string("\x08\x07\x06\x05\x04\x03\x02\x01", 8)));
  CHECK(pr::Sha256().update_f64(-0.0).hex_digest() == pr::Sha256().update_f64(0.0).hex_digest());
  CHECK(pr::Sha256().update_f64(1.0).hex_digest() != pr::Sha256().update_f64(0.0).hex_digest());
  pr::Sha256 finalised;
  finalised.hex_digest();
  CHECK_THROWS_AS(finalised.update("late"), std::logic_error);  // a finalised hash cannot grow
}

TEST_CASE("Rng(13): xoshiro256** seeded by splitmix64, first outputs") {
  // Reference values from an independent implementation of Vigna's splitmix64 (checked against its
  // published vector for seed 1234567) and xoshiro256**.
  pr::Rng rng(13);
  CHECK(rng.next_u64() == 0x3e0712664d19f162ULL);
  CHECK(rng.next_u64() == 0xc865b20546892b77ULL);
  CHECK(rng.next_u64() == 0xf68146bd1fb14ff8ULL);
  pr::Rng uniform(13);
  CHECK(uniform.uniform() == 0.24229540822589235);
  CHECK(uniform.uniform() == 0.7828017485503876);
  pr::Rng a(13), b(13);
  CHECK(a.split(7).next_u64() == b.split(7).next_u64());
  CHECK(a.split(7).next_u64() != a.split(8).next_u64());
}

TEST_CASE("UnionFind: components and deterministic roots") {
  pr::UnionFind sets(6);
  CHECK(sets.unite(4, 2));
  CHECK(sets.unite(2, 5));
  CHECK_FALSE(sets.unite(5, 4));
  CHECK(sets.find(5) == 2);  // the smallest index is the root whatever the call order
  CHECK(sets.find(0) == 0);
  CHECK(sets.find(1) != sets.find(3));
  sets.attach(sets.find(1), sets.find(3));
  CHECK(sets.find(1) == 3);
}

TEST_CASE(
    "RecentCache: hits return the stored value, the least recent entry goes first past the byte bound") {
  int computed = 0;
  pr::RecentCache<std::string> memo(10, [](const std::string& value) { return value.size(); });
  auto make = [&](const std::string& value) {
    return [&computed, value] {
      ++computed;
      return value;
    };
  };
  CHECK(*memo.get("a", make("aaaa")) == "aaaa");
  CHECK(*memo.get("b", make("bbbb")) == "bbbb");
  CHECK(*memo.get("a", make("xxxx")) == "aaaa");  // a hit: not recomputed, now most recent
  CHECK(computed == 2);
  CHECK(*memo.get("c", make("cccc")) == "cccc");  // 12 bytes > 10: "b", the least recent, goes
  CHECK(memo.stats().entries == 2);
  CHECK(memo.stats().bytes == 8);
  CHECK(*memo.get("a", make("xxxx")) == "aaaa");
  CHECK(*memo.get("b", make("BBBB")) == "BBBB");  // recomputed after eviction
  CHECK(computed == 4);
  CHECK(memo.stats().hits == 2);
  CHECK(memo.stats().misses == 4);
  // A value larger than the bound is still kept (alone), so the caller's next use hits.
  CHECK(*memo.get("big", make(std::string(64, 'z'))) == std::string(64, 'z'));
  CHECK(memo.stats().entries == 1);
  CHECK(memo.get("big", make("no"))->size() == 64);
}
