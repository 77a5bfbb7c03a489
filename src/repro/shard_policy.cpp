#include "repro/shard_policy.h"

#include <string>

#include "core/errors.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr {

ShardPolicy::ShardPolicy(int index, int count) : index_(index), count_(count) {
  if (count < 1 || index < 0 || index >= count)
    throw InvalidInputError("--shard " + std::to_string(index) + "/" + std::to_string(count) +
                            ": expected i/n with 0 <= i < n");
}

void ShardPolicy::restrict_cache_writes(Cache& cache) const {
  if (!sharded()) return;
  cache.restrict_writes([](const std::string& stage) {
    return is_descriptor_stage(stage) || stage == stages::kSpectrum || stage == stages::kEigenvalues ||
           stage == stages::kDgmDetails || stage == stages::kPerturbedMesh;
  });
}

void ShardPolicy::fill_unowned(std::vector<Mat>& locals,
                               const std::function<Eigen::Index(std::size_t)>& rows_of,
                               const std::function<std::optional<Mat>(std::size_t)>& cached,
                               const std::function<Mat(std::size_t)>& compute) const {
  std::optional<std::size_t> model;
  for (std::size_t i = 0; i < locals.size() && !model; ++i)
    if (owns(i)) model = i;
  if (!model && !locals.empty()) {
    locals[0] = compute(0);
    model = 0;
  }
  for (std::size_t i = 0; i < locals.size(); ++i) {
    if (owns(i) || (model && i == *model)) continue;
    if (std::optional<Mat> hit = cached(i)) {
      locals[i] = std::move(*hit);
      continue;
    }
    const Mat& source = locals[*model];
    const Eigen::Index rows = rows_of(i);
    Mat stand_in(rows, source.cols());
    for (Eigen::Index r = 0; r < rows; ++r) stand_in.row(r) = source.row(r % source.rows());
    locals[i] = std::move(stand_in);
  }
}

}  // namespace pr
