#pragma once
#include "core/types.h"

namespace pr {
// Global code of one shape: [mean, std (population), max] of each local feature column (3·d).
Vec pool_mean_std_max(const Mat& local);
}  // namespace pr
