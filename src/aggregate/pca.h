#pragma once
// PCA projection fitted on a set of global codes (rows), applied to any code. Components come
// from a symmetric eigendecomposition of the covariance (or of the Gram matrix when n < d), with
// a deterministic sign (largest-magnitude loading positive).
#include "core/types.h"

namespace pr {

enum class PcaMethod {
  automatic,   // Gram matrix when n < d, covariance otherwise (the cheaper of the two)
  covariance,  // d×d covariance eigendecomposition
  gram,        // n×n Gram eigendecomposition
};

struct PcaOptions {
  int dimensions = 96;                      // paper: PCA target dimension 96 in the fair runs
  bool whiten = false;                      // divide each component by its standard deviation
  PcaMethod method = PcaMethod::automatic;  // both give the same model up to rounding
};

struct PcaModel {
  Vec mean;        // d
  Mat components;  // d×r (r = min(dimensions, n−1, d, rank); a rank cut is logged), orthonormal columns
  Vec variances;   // r, descending
  bool whiten = false;
  Mat transform(const Mat& X) const;  // rows in, rows out (n×r)
};

PcaModel pca_fit(const Mat& X, const PcaOptions& options = {});

}  // namespace pr
