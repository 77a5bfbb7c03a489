#include "descriptors/dgm.h"

#include "core/errors.h"
#include "core/parallel.h"

namespace pr {

DgmResult compute_dgm(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass, const EdgeGraph& graph,
                      const DgmOptions& options) {
  if (options.moments.empty()) throw InvalidInputError("compute_dgm: no moment channels requested");
  if (options.heat.scales.empty()) throw InvalidInputError("compute_dgm: no diffusion scales given");
  if (L.rows() != mesh.num_vertices()) {
    throw InvalidInputError("compute_dgm: L has " + std::to_string(L.rows()) + " rows but the mesh has " +
                            std::to_string(mesh.num_vertices()) + " vertices");
  }
  DgmResult result;
  // Algorithm 1, step 2.
  result.seeds = farthest_point_seeds(mesh, graph, options.seed_count, options.seed_mode, options.random_seed);
  const int num_scales = static_cast<int>(options.heat.scales.size());
  const Eigen::Index channels = static_cast<Eigen::Index>(options.moments.size());
  result.moments.resize(mesh.num_vertices(), channels * num_scales);
  result.raw_stats.resize(static_cast<std::size_t>(num_scales));
  // Steps 3–5 per scale: factorise once, block-solve all seeds, transform, take moments. Each scale
  // has its own solver (freed when done: one factor in memory per worker, still in cache for the
  // solve) and writes only its own column block and stats slot.
  parallel_for(static_cast<std::size_t>(num_scales), [&](std::size_t j) {
    HeatResponseOptions single_scale = options.heat;
    single_scale.scales = {options.heat.scales[j]};
    const HeatResponseSolver solver(L, mass, single_scale);
    Mat fields = solver.raw_responses(0, result.seeds);
    result.raw_stats[j] = raw_response_stats(fields);
    varadhan_transform(fields);  // Eq. 2
    // Step 6 (concatenation), scale-major: [m_{t0}(mean..max), m_{t1}(...), ...].
    result.moments.middleCols(static_cast<Eigen::Index>(j) * channels, channels) =
        seed_moments(fields, options.moments);
  });
  return result;
}

}  // namespace pr
