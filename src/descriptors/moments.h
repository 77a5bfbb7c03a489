#pragma once
// DGM moments over the seed axis (paper, "Moments and Local Descriptors").
#include <string>
#include <vector>

#include "core/types.h"

namespace pr {

enum class Moment { mean, variance, skewness, kurtosis, min, max };
std::string to_string(Moment moment);
Moment moment_from_string(const std::string& name);
inline const std::vector<Moment> kAllMoments = {Moment::mean,     Moment::variance, Moment::skewness,
                                                Moment::kurtosis, Moment::min,      Moment::max};

// fields: #V×k (one column per seed). Returns #V×|moments|, each row the statistics of that
// vertex's k values. Population moments (ddof 0); skewness m3/m2^{3/2} and excess kurtosis
// m4/m2² − 3 are defined as 0 where the variance is below 1e-24 (scipy's convention for
// constant samples is NaN, which would poison the normalisation).
Mat seed_moments(const Mat& fields, const std::vector<Moment>& moments = kAllMoments);

}  // namespace pr
