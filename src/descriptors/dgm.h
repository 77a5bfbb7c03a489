#pragma once
// Diffused Geodesic Moments (Algorithm 1): seeds → implicit responses (Eq. 1) → distance-like
// fields (Eq. 2) → moments over seeds per scale → concatenation over scales.
#include <cstdint>
#include <vector>

#include "descriptors/moments.h"
#include "fields/heat_response.h"
#include "fields/seeds.h"
#include "mesh/trimesh.h"
#include "operators/laplacian.h"

namespace pr {

struct DgmOptions {
  HeatResponseOptions heat;  // scales, ε, system sign, steps
  int seed_count = 24;       // paper: k = 24
  SeedMode seed_mode = SeedMode::euclidean_deterministic;
  std::uint64_t random_seed = 13;  // used by euclidean_random only
  std::vector<Moment> moments = kAllMoments;
};

struct DgmResult {
  Mat moments;                             // #V×(|moments|·|scales|), raw (not normalised)
  std::vector<int> seeds;
  std::vector<RawResponseStats> raw_stats;  // one per scale, before clipping
};

// Column order: scale-major, i.e. [m_{t0}(mean..max), m_{t1}(...), ...].
DgmResult compute_dgm(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                      const EdgeGraph& graph, const DgmOptions& options);

}  // namespace pr
