#pragma once
// Shard mode (`--shard i/n`): which shapes a run computes, and the stand-ins a batch gives for the
// others. A shard run exists only to fill the shared cache with its part of the extraction work.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "core/types.h"

namespace pr {

class Cache;

class ShardPolicy {
 public:
  // Shard `index` of `count`; InvalidInputError unless 0 <= index < count.
  ShardPolicy(int index, int count);

  bool sharded() const { return count_ > 1; }
  // Shape `index` belongs to shard index mod count.
  bool owns(std::size_t index) const {
    return !sharded() || static_cast<int>(index % static_cast<std::size_t>(count_)) == index_;
  }

  // A shard's models (codebooks, ...) may be fitted on stand-ins: only real extractions (shape-level
  // stages) may be written to the cache. No-op when not sharded.
  void restrict_cache_writes(Cache& cache) const;

  // Fills the non-owned shapes of a batch (empty matrices) with cached entries where they exist
  // (`cached(i)`), else with stand-ins: an owned shape's rows, cycled to `rows_of(i)` rows. Stand-ins
  // are never cached. A batch with no owned shape computes shape 0 (`compute(0)`).
  void fill_unowned(std::vector<Mat>& locals, const std::function<Eigen::Index(std::size_t)>& rows_of,
                    const std::function<std::optional<Mat>(std::size_t)>& cached,
                    const std::function<Mat(std::size_t)>& compute) const;

 private:
  int index_;
  int count_;
};

}  // namespace pr
