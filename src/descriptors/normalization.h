#pragma once
// Descriptor normalisation: feature-wise z-score followed by signed-log compression (paper,
// "Moments and Local Descriptors"). The z-score statistics can be fitted per shape or over a
// whole dataset (METHODS.md §12: the scope is open in the text).
#include <string>

#include "core/types.h"

namespace pr {

struct FeatureStandardizer {
  Vec mean;  // per column
  Vec std;   // per column; columns with std < 1e-12 are left centred (divided by 1)
  static FeatureStandardizer fit(const Mat& X);
  Mat apply(const Mat& X) const;
};

// sign(z)·log(1 + |z|), elementwise.
Mat signed_log(const Mat& Z);
// z-score (statistics of X itself) then signed log.
Mat zscore_signed_log(const Mat& X);

}  // namespace pr
