#pragma once
// Descriptor normalisation: feature-wise z-score followed by signed-log compression (paper,
// "Moments and Local Descriptors"). The z-score statistics can be fitted per shape or over a
// whole dataset (docs/conventions.md#z-score-scope: open in the text).
#include <string>
#include <vector>

#include "core/types.h"

namespace pr {

struct FeatureStandardizer {
  Vec mean;  // per column
  Vec std;   // per column; columns with std < 1e-12 are left centred (divided by 1)
  static FeatureStandardizer fit(const Mat& X);
  Mat apply(const Mat& X) const;
};

// DGM-Linear (tab:dgm-linear): "PCA whitening of raw moment channels in place of z-score + signed
// log". Fitted once on the pooled raw local descriptors (rows = vertices) of the fitting shapes,
// then applied to every shape: Y = (X − mean) · U · diag(1/sqrt(max(λ_i, floor))), with λ_i, U the
// eigenpairs of the population covariance (ddof 0), sorted by descending λ, all channels kept.
// floor = relative_floor·λ_max (1 if λ_max = 0, i.e. constant data: centred only), so directions
// of (near-)zero variance are not blown up. Each eigenvector's sign is fixed so that its entry of
// largest magnitude is positive (lowest index wins a tie): the output is deterministic.
struct PcaWhitener {
  Vec mean;         // per column
  Mat basis;        // d×d, column i the i-th principal axis
  Vec scale;        // d, 1/sqrt(max(λ_i, floor))
  Vec eigenvalues;  // d, descending (before the floor)
  static constexpr double kDefaultRelativeFloor = 1e-10;
  static PcaWhitener fit(const Mat& X, double relative_floor = kDefaultRelativeFloor);
  // The rows of all blocks pooled (each block one shape's #V×d raw descriptors).
  static PcaWhitener fit(const std::vector<Mat>& blocks, double relative_floor = kDefaultRelativeFloor);
  Mat apply(const Mat& X) const;
};

// sign(z)·log(1 + |z|), elementwise.
Mat signed_log(const Mat& Z);
// z-score (statistics of X itself) then signed log.
Mat zscore_signed_log(const Mat& X);

}  // namespace pr
