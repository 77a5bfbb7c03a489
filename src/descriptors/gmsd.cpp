#include "descriptors/gmsd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace pr {
namespace {

// Normalised weights over the scale axis (uniform, or trapezoidal in the given scale values).
Vec scale_weights(Eigen::Index num_scales, const GmsdOptions& options) {
  if (options.uniform_in_log_scale) return Vec::Constant(num_scales, 1.0 / static_cast<double>(num_scales));
  const Vec& t = options.scales;
  if (t.size() != num_scales) {
    throw InvalidInputError("gmsd: uniform_in_log_scale=false needs " + std::to_string(num_scales) +
                            " scale values, got " + std::to_string(t.size()));
  }
  if (num_scales == 1) return Vec::Ones(1);
  Vec w(num_scales);
  for (Eigen::Index j = 0; j < num_scales; ++j) {
    const double left = j > 0 ? t(j) - t(j - 1) : 0.0;
    const double right = j + 1 < num_scales ? t(j + 1) - t(j) : 0.0;
    w(j) = 0.5 * (left + right);
  }
  if (!(w.minCoeff() > 0.0)) throw InvalidInputError("gmsd: scales must be strictly increasing");
  return w / w.sum();
}

}  // namespace

Mat gmsd(const Mat& signature, const EdgeGraph& graph, const Vec& mass, const GmsdOptions& options) {
  const Eigen::Index n = signature.rows();
  const Eigen::Index num_scales = signature.cols();
  if (num_scales == 0) throw InvalidInputError("gmsd: signature has no scale samples (0 columns)");
  if (graph.num_vertices() != n || mass.size() != n) {
    throw InvalidInputError("gmsd: signature has " + std::to_string(n) + " rows but the graph has " +
                            std::to_string(graph.num_vertices()) + " vertices and mass " +
                            std::to_string(mass.size()) + " entries");
  }
  if (!signature.allFinite()) throw NumericalError("gmsd: signature has non-finite values");
  if (options.ring_weighting == GmsdRingWeighting::area && !(mass.minCoeff() > 0.0)) {
    throw InvalidInputError("gmsd: area ring weighting needs strictly positive masses");
  }

  Mat values = signature;
  if (options.log_signature) {
    const double floor = options.log_floor;
    values = signature.unaryExpr([floor](double s) { return std::log(std::max(s, floor)); });
  }
  const Vec w = scale_weights(num_scales, options);

  // Temporal moments (paper's first three GMSD terms), weighted population moments.
  const Vec mean = values * w;
  const Mat centered = values.colwise() - mean;
  const Vec m2 = centered.array().square().matrix() * w;
  const Vec m3 = centered.array().cube().matrix() * w;

  Mat out(n, 6);
  out.col(0) = mean;
  out.col(1) = m2;
  for (Eigen::Index v = 0; v < n; ++v) {
    out(v, 2) = m2(v) < 1e-24 ? 0.0 : m3(v) / std::pow(m2(v), 1.5);
  }

  // One-ring conditional statistics of the mean field μ and ring expectation of σ².
  for (Eigen::Index v = 0; v < n; ++v) {
    const int begin = graph.offsets[static_cast<std::size_t>(v)];
    const int end = graph.offsets[static_cast<std::size_t>(v) + 1];
    auto weight_of = [&](Eigen::Index y) {
      return options.ring_weighting == GmsdRingWeighting::area ? mass(y) : 1.0;
    };
    double total = 0.0, sum_mu = 0.0, sum_mu2 = 0.0, sum_var = 0.0;
    auto add = [&](Eigen::Index y) {
      const double rho = weight_of(y);
      total += rho;
      sum_mu += rho * mean(y);
      sum_var += rho * m2(y);
    };
    if (options.include_center) add(v);
    for (int e = begin; e < end; ++e) add(graph.neighbors[static_cast<std::size_t>(e)]);
    if (total <= 0.0) {  // isolated vertex without its centre: fall back to its own values
      out(v, 3) = mean(v);
      out(v, 4) = 0.0;
      out(v, 5) = m2(v);
      continue;
    }
    const double ring_mean = sum_mu / total;
    // Second pass (centred) rather than E[μ²] − E[μ]², which cancels badly for log values.
    auto add_square = [&](Eigen::Index y) {
      const double d = mean(y) - ring_mean;
      sum_mu2 += weight_of(y) * d * d;
    };
    if (options.include_center) add_square(v);
    for (int e = begin; e < end; ++e) add_square(graph.neighbors[static_cast<std::size_t>(e)]);
    out(v, 3) = ring_mean;
    out(v, 4) = sum_mu2 / total;
    out(v, 5) = sum_var / total;
  }
  return out;
}

}  // namespace pr
