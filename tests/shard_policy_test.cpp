// Shard mode (src/repro/shard_policy): which shapes a shard owns, the stand-ins it gives for the
// others, and the cache stages it may write.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <optional>
#include <vector>

#include "core/errors.h"
#include "repro/cache.h"
#include "repro/shard_policy.h"
#include "repro/stages.h"

using namespace pr;

namespace {

// Shape i's "descriptor": rows × 2 with entries 100 i + row, so a stand-in's origin is visible.
Mat shape_rows(std::size_t i, Eigen::Index rows) {
  Mat m(rows, 2);
  for (Eigen::Index r = 0; r < rows; ++r) m.row(r).setConstant(100.0 * static_cast<double>(i) + r);
  return m;
}

}  // namespace

TEST_CASE("shard_policy: shape i belongs to shard i mod n, and an unsharded run owns every shape") {
  const ShardPolicy whole(0, 1);
  CHECK_FALSE(whole.sharded());
  for (std::size_t i = 0; i < 7; ++i) CHECK(whole.owns(i));
  const ShardPolicy second(1, 3);
  CHECK(second.sharded());
  std::vector<std::size_t> owned;
  for (std::size_t i = 0; i < 8; ++i)
    if (second.owns(i)) owned.push_back(i);
  CHECK(owned == std::vector<std::size_t>{1, 4, 7});
}

TEST_CASE("shard_policy: an index outside 0 <= i < n is refused") {
  CHECK_THROWS_AS(ShardPolicy(3, 3), InvalidInputError);
  CHECK_THROWS_AS(ShardPolicy(-1, 2), InvalidInputError);
  CHECK_THROWS_AS(ShardPolicy(0, 0), InvalidInputError);
  CHECK_THROWS_WITH(ShardPolicy(3, 3), "--shard 3/3: expected i/n with 0 <= i < n");
}

TEST_CASE("shard_policy: fill_unowned takes cached entries, else cycles the first owned shape's rows") {
  const ShardPolicy shard(1, 3);  // owns shapes 1 and 4 of 5
  const std::vector<Eigen::Index> rows = {5, 3, 4, 2, 3};
  std::vector<Mat> locals(5);
  locals[1] = shape_rows(1, rows[1]);
  locals[4] = shape_rows(4, rows[4]);
  int computed = 0;
  shard.fill_unowned(
      locals, [&](std::size_t i) { return rows[i]; },
      [&](std::size_t i) -> std::optional<Mat> {
        if (i == 2) return shape_rows(2, rows[2]);  // only shape 2 is in the cache
        return std::nullopt;
      },
      [&](std::size_t i) {
        ++computed;
        return shape_rows(i, rows[i]);
      });
  CHECK(computed == 0);  // a shard with an owned shape computes nothing for the others
  CHECK(locals[2] == shape_rows(2, rows[2]));
  CHECK(locals[1] == shape_rows(1, rows[1]));  // owned shapes are left as computed
  CHECK(locals[4] == shape_rows(4, rows[4]));
  for (const std::size_t i : {std::size_t{0}, std::size_t{3}}) {
    REQUIRE(locals[i].rows() == rows[i]);
    REQUIRE(locals[i].cols() == 2);
    for (Eigen::Index r = 0; r < rows[i]; ++r) CHECK(locals[i](r, 0) == doctest::Approx(100.0 + r % rows[1]));
  }
}

TEST_CASE("shard_policy: a batch with no owned shape computes shape 0 as the stand-ins' model") {
  const ShardPolicy shard(2, 3);  // owns none of shapes 0 and 1
  std::vector<Mat> locals(2);
  std::vector<std::size_t> computed;
  shard.fill_unowned(
      locals, [](std::size_t) { return Eigen::Index{3}; }, [](std::size_t) { return std::optional<Mat>(); },
      [&](std::size_t i) {
        computed.push_back(i);
        return shape_rows(i, 2);
      });
  CHECK(computed == std::vector<std::size_t>{0});
  CHECK(locals[0] == shape_rows(0, 2));
  REQUIRE(locals[1].rows() == 3);
  CHECK(locals[1](2, 1) == doctest::Approx(0.0));  // row 2 cycles back to shape 0's row 0
}

TEST_CASE("shard_policy: a shard writes only shape-level extraction stages to the cache") {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("pr_shard_policy_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  const Mat value = shape_rows(1, 2);
  Cache sharded_cache(root / "sharded");
  ShardPolicy(0, 2).restrict_cache_writes(sharded_cache);
  sharded_cache.store_matrix(stages::kSpectrum, "abcdef", value);
  sharded_cache.store_matrix(descriptor_stage(DescriptorFamily::hks), "abcdef", value);
  sharded_cache.store_matrix(stages::kCodebook, "abcdef", value);
  CHECK(sharded_cache.load_matrix(stages::kSpectrum, "abcdef").has_value());
  CHECK(sharded_cache.load_matrix(descriptor_stage(DescriptorFamily::hks), "abcdef").has_value());
  CHECK_FALSE(sharded_cache.load_matrix(stages::kCodebook, "abcdef").has_value());  // fitted on stand-ins
  Cache whole_cache(root / "whole");
  ShardPolicy(0, 1).restrict_cache_writes(whole_cache);
  whole_cache.store_matrix(stages::kCodebook, "abcdef", value);
  CHECK(whole_cache.load_matrix(stages::kCodebook, "abcdef").has_value());
  std::filesystem::remove_all(root);
}
