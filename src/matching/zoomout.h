#pragma once
// ZoomOut (Melzi et al. 2019) as in pyFM refine/zoomout.py (docs/methods.md#zoomout): alternate point map
// and functional map while the basis grows by `step`. Direction conventions as in functional_map.h
// (C: k_target × k_source, source → target coefficients; point maps indexed by target vertex).
#include <functional>
#include <vector>

#include "core/types.h"
#include "operators/spectrum.h"

namespace pr {

struct ZoomOutOptions {
  int k_init = 0;    // 0: start from C_init as given; else its top-left k_init × k_init block
  int k_final = 80;  // both sizes grow to k_final (needs k_final eigenpairs on both shapes)
  int step = 1;      // growth per iteration (pyFM step); the last step is clamped to k_final
  // Called after each iteration with (iterations done, iterations in all), e.g. to tick a Progress.
  std::function<void(int, int)> on_iteration;
};

struct ZoomOutResult {
  Mat C;                       // k_final × k_final
  std::vector<int> point_map;  // #V_target, point_map_from_fmap(C) of the final C
  int iterations = 0;          // number of point-map → functional-map updates performed
};

// Each iteration: p2p = point_map_from_fmap(C); (k_t, k_s) += step (clamped to k_final);
// C = fmap_from_point_map(p2p, ..., k_s, k_t). pyFM's zoomout_refine(nit, step) with
// nit = ceil((k_final − k_init)/step) is the same sequence. Throws InvalidInputError if k_final is
// smaller than C's size, exceeds a basis, or step < 1.
ZoomOutResult zoomout(const Mat& C_init, const Spectrum& source, const Spectrum& target,
                      const Vec& target_mass, const ZoomOutOptions& options);

}  // namespace pr
