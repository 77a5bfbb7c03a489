#include "descriptors/dgm.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "fields/geodesic_fields.h"

namespace pr {

std::string to_string(DgmField field) {
  switch (field) {
    case DgmField::implicit_heat:
      return "implicit_heat";
    case DgmField::graph_geodesic:
      return "graph_geodesic";
    case DgmField::heat_method_geodesic:
      return "heat_method_geodesic";
  }
  return "unknown";
}

DgmField dgm_field_from_string(const std::string& name) {
  for (const DgmField field :
       {DgmField::implicit_heat, DgmField::graph_geodesic, DgmField::heat_method_geodesic}) {
    if (to_string(field) == name) return field;
  }
  throw InvalidInputError("DGM field '" + name +
                          "': expected implicit_heat, graph_geodesic or heat_method_geodesic");
}

std::vector<double> adaptive_scales(const Vec& eigenvalues, int count) {
  if (count < 1)
    throw InvalidInputError("adaptive_scales: count " + std::to_string(count) + " must be at least 1");
  if (eigenvalues.size() == 0) throw InvalidInputError("adaptive_scales: no eigenvalues");
  const double lambda_max = eigenvalues.maxCoeff();
  const double threshold = 1e-8 * lambda_max;
  double lambda_1 = lambda_max;
  int positive = 0;
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    if (eigenvalues(i) > threshold && lambda_max > 0.0) {
      ++positive;
      lambda_1 = std::min(lambda_1, eigenvalues(i));
    }
  }
  if (positive < 2) {
    throw InvalidInputError("adaptive_scales: need at least two positive eigenvalues, got " +
                            std::to_string(positive));
  }
  // pyFM's HKS grid: t = 4 ln 10 / λ makes exp(−λ t) = 1e-4, i.e. the mode λ has decayed away.
  const double log_t_min = std::log(4.0 * std::log(10.0) / lambda_max);
  const double log_t_max = std::log(4.0 * std::log(10.0) / lambda_1);
  if (count == 1) return {std::exp(log_t_max)};
  std::vector<double> scales(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double fraction = static_cast<double>(i) / static_cast<double>(count - 1);
    scales[static_cast<std::size_t>(i)] = std::exp(log_t_min + fraction * (log_t_max - log_t_min));
  }
  return scales;
}

int dgm_channel_count(const DgmOptions& options) {
  const int num_scales = static_cast<int>(options.heat.scales.size());
  return static_cast<int>(options.moments.size()) * num_scales +
         (options.tensor_branch ? kTensorChannels * num_scales : 0);
}

namespace {

// FNV-1a over the coordinates' bytes: mixed into the noise seed so that shapes sharing a topology
// (FAUST-Reg) do not all receive the same noise pattern.
std::uint64_t coordinate_fingerprint(const TriMesh& mesh) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto* bytes = reinterpret_cast<const unsigned char*>(mesh.V.data());
  for (std::size_t i = 0; i < static_cast<std::size_t>(mesh.V.size()) * sizeof(double); ++i) {
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  return h;
}

// Algorithm 1 up to the fields: the scales, the seeds (step 2) and, for the distance modes, the one
// distance matrix per shape; field(j) then gives φ_{s,t_j} for all seeds (steps 3–4). Shared by
// compute_dgm and compute_dgm_fields so both see the same fields bit for bit.
class SeedFieldSource {
 public:
  SeedFieldSource(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass, const EdgeGraph& graph,
                  const DgmOptions& options, const Vec* eigenvalues, const char* caller)
      : options_(options) {
    const std::string name = caller;
    if (options.moments.empty()) throw InvalidInputError(name + ": no moment channels requested");
    if (options.heat.scales.empty()) throw InvalidInputError(name + ": no diffusion scales given");
    if (L.rows() != mesh.num_vertices()) {
      throw InvalidInputError(name + ": L has " + std::to_string(L.rows()) + " rows but the mesh has " +
                              std::to_string(mesh.num_vertices()) + " vertices");
    }
    scales_ = options.heat.scales;
    if (options.scales_from_spectrum) {
      if (eigenvalues == nullptr) {
        throw InvalidInputError(
            name + ": scales_from_spectrum needs the eigenvalues (use the overload taking them)");
      }
      scales_ = adaptive_scales(*eigenvalues, static_cast<int>(options.heat.scales.size()));
    }
    // Algorithm 1, step 2.
    if (options.explicit_seeds.empty()) {
      seeds_ = farthest_point_seeds(mesh, graph, options.seed_count, options.seed_mode, options.random_seed);
    } else {
      seeds_ = options.explicit_seeds;
      for (int s : seeds_)
        if (s < 0 || s >= mesh.num_vertices())
          throw InvalidInputError(name + ": explicit seed " + std::to_string(s) +
                                  " is not a vertex of a mesh with " + std::to_string(mesh.num_vertices()) +
                                  " vertices");
    }
    if (!(options.noise_sigma >= 0)) throw InvalidInputError(name + ": noise_sigma must be >= 0");
    noise_stream_ = options.noise_seed ^ coordinate_fingerprint(mesh);
    // Distance modes: one distance matrix per shape, transformed per scale in field().
    if (options.field == DgmField::graph_geodesic) {
      distances_ = graph_geodesic_distances(graph, seeds_);
    } else if (options.field == DgmField::heat_method_geodesic) {
      HeatMethodSolver solver(mesh, options.heat_method_mode);
      distances_ = solver.distances(seeds_);
    }
    if (options.field != DgmField::implicit_heat && options.noise_sigma > 0) {
      add_column_noise(distances_, noise_stream_);
      distances_ = distances_.cwiseMax(0.0);  // log(1 + d/t) needs d ≥ 0
    }
    if (options.field != DgmField::implicit_heat) distance_stats_ = raw_response_stats(distances_);
    // Implicit heat: the systems of all scales share one pattern, analysed once here.
    if (options.field == DgmField::implicit_heat) {
      HeatResponseOptions heat = options.heat;
      heat.scales = scales_;
      // heat.step_time: each of the `steps` implicit steps at t/steps (the total time stays t).
      if (options.split_step_time)
        for (double& t : heat.scales) t /= options.heat.steps;
      systems_.emplace(L, mass, std::move(heat));
      seed_rhs_ = systems_->seed_rhs(seeds_);  // the same right-hand sides at every scale
    }
  }

  const std::vector<int>& seeds() const { return seeds_; }
  const std::vector<double>& scales() const { return scales_; }

  // φ at scale j, #V×|seeds|; `stats` gets the raw statistics and `solve` how the systems were
  // solved (implicit_heat). Thread-safe across different j: each scale factorises on the shared
  // analysis into its own factor (freed on return: one factor in memory per worker).
  Mat field(std::size_t j, RawResponseStats& stats, HeatSolveReport& solve) const {
    Mat fields;
    if (options_.field == DgmField::implicit_heat) {
      fields = systems_->solve(static_cast<int>(j), seed_rhs_, &solve);
      if (options_.noise_sigma > 0) add_column_noise(fields, noise_stream_ + 1000003ULL * (j + 1));
      varadhan_transform(fields, &stats);  // Eq. 2, and the raw statistics of its input
    } else {
      fields = log_distance_field(distances_, scales_[j]);  // φ = normalised log(1 + d/t)
      stats = distance_stats_;
    }
    return fields;
  }

 private:
  // N(0, (σ·rms of the column)²) per entry; one stream per column so the draw does not depend on threads.
  void add_column_noise(Mat& values, std::uint64_t stream_seed) const {
    const Rng base(stream_seed);
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      Rng rng = base.split(static_cast<std::uint64_t>(c));
      const double rms =
          std::sqrt(values.col(c).squaredNorm() / std::max<double>(1.0, static_cast<double>(values.rows())));
      const double sd = options_.noise_sigma * rms;
      for (Eigen::Index r = 0; r < values.rows(); ++r) values(r, c) += sd * rng.normal();
    }
  }

  const DgmOptions& options_;
  std::optional<HeatSystems> systems_;
  Mat seed_rhs_;
  std::vector<double> scales_;
  std::vector<int> seeds_;
  std::uint64_t noise_stream_ = 0;
  Mat distances_;
  RawResponseStats distance_stats_{};
};

DgmResult compute_dgm_impl(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                           const EdgeGraph& graph, const DgmOptions& options, const Vec* eigenvalues) {
  const SeedFieldSource source(mesh, L, mass, graph, options, eigenvalues, "compute_dgm");
  DgmResult result;
  result.scales = source.scales();
  result.seeds = source.seeds();
  Eigen::MatrixX3d seed_positions(static_cast<Eigen::Index>(result.seeds.size()), 3);
  for (std::size_t s = 0; s < result.seeds.size(); ++s)
    seed_positions.row(static_cast<Eigen::Index>(s)) = mesh.V.row(result.seeds[s]);

  const int num_scales = static_cast<int>(result.scales.size());
  const Eigen::Index channels = static_cast<Eigen::Index>(options.moments.size());
  const Eigen::Index tensor_offset = channels * num_scales;
  result.moments.resize(mesh.num_vertices(),
                        tensor_offset + (options.tensor_branch ? kTensorChannels * num_scales : 0));
  result.raw_stats.resize(static_cast<std::size_t>(num_scales));
  std::vector<HeatSolveReport> solves(static_cast<std::size_t>(num_scales));
  // Steps 3–5 per scale: factorise on the shared analysis, block-solve all seeds, transform, take
  // moments. Each scale writes only its own column block and slots.
  parallel_for(static_cast<std::size_t>(num_scales), [&](std::size_t j) {
    const Mat fields = source.field(j, result.raw_stats[j], solves[j]);
    // Step 6 (concatenation), scale-major: [m_{t0}(mean..max), m_{t1}(...), ...].
    result.moments.middleCols(static_cast<Eigen::Index>(j) * channels, channels) =
        seed_moments(fields, options.moments);
    if (options.tensor_branch) {
      result.moments.middleCols(tensor_offset + static_cast<Eigen::Index>(j) * kTensorChannels,
                                kTensorChannels) =
          seed_covariance_invariants(fields, seed_positions, options.tensor_temperature);
    }
  });
  if (options.field == DgmField::implicit_heat) result.heat_solves = std::move(solves);
  return result;
}

DgmFields compute_dgm_fields_impl(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                                  const EdgeGraph& graph, const DgmOptions& options, const Vec* eigenvalues) {
  const SeedFieldSource source(mesh, L, mass, graph, options, eigenvalues, "compute_dgm_fields");
  DgmFields result;
  result.seeds = source.seeds();
  result.scales = source.scales();
  result.fields.resize(result.scales.size());
  result.raw_stats.resize(result.scales.size());
  std::vector<HeatSolveReport> solves(result.scales.size());
  parallel_for(result.scales.size(),
               [&](std::size_t j) { result.fields[j] = source.field(j, result.raw_stats[j], solves[j]); });
  if (options.field == DgmField::implicit_heat) result.heat_solves = std::move(solves);
  return result;
}

}  // namespace

DgmResult compute_dgm(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass, const EdgeGraph& graph,
                      const DgmOptions& options) {
  return compute_dgm_impl(mesh, L, mass, graph, options, nullptr);
}

DgmResult compute_dgm(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass, const EdgeGraph& graph,
                      const DgmOptions& options, const Vec& eigenvalues) {
  return compute_dgm_impl(mesh, L, mass, graph, options, &eigenvalues);
}

DgmFields compute_dgm_fields(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                             const EdgeGraph& graph, const DgmOptions& options) {
  return compute_dgm_fields_impl(mesh, L, mass, graph, options, nullptr);
}

DgmFields compute_dgm_fields(const TriMesh& mesh, const SparseMatrix& L, const Vec& mass,
                             const EdgeGraph& graph, const DgmOptions& options, const Vec& eigenvalues) {
  return compute_dgm_fields_impl(mesh, L, mass, graph, options, &eigenvalues);
}

}  // namespace pr
