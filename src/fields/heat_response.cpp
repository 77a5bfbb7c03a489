#include "fields/heat_response.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"

namespace pr {
namespace {

bool is_ldlt(FactorizationKind kind) {
  return kind == FactorizationKind::cholmod_ldlt || kind == FactorizationKind::eigen_ldlt;
}

std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// One scale: its matrix, its factor (the configured one, or LU once the check rejected it) and the
// factorisation half of its report.
struct FactoredScale {
  SparseMatrix A;
  std::optional<SparseFactorization> factor;
  HeatSolveReport report;
};

}  // namespace

std::string to_string(HeatSystem system) {
  switch (system) {
    case HeatSystem::as_written:
      return "as_written";
    case HeatSystem::paper:
      return "paper";
  }
  return "unknown";
}

HeatSystem heat_system_from_string(const std::string& name) {
  if (name == "as_written") return HeatSystem::as_written;
  if (name == "paper") return HeatSystem::paper;
  throw InvalidInputError("heat system '" + name + "': expected as_written or paper");
}

struct HeatSystems::Impl {
  HeatResponseOptions options;
  Vec mass;
  FactorizationKind kind = FactorizationKind::umfpack_lu;
  SparseMatrix stiffness;              // L on the shared pattern: every diagonal entry present
  std::vector<Eigen::Index> diagonal;  // position of entry (i, i) in the value arrays
  std::optional<SymbolicAnalysis> analysis;

  // Eq. 1 matrix: M ± t·L + εI (docs/conventions.md#sign-of-l: the sign decides SPD vs
  // indefinite), written into the shared pattern: the same arithmetic as diag(m + ε) + (±t)·L.
  SparseMatrix matrix(std::size_t j) const {
    const double scaled = (options.system == HeatSystem::as_written ? 1.0 : -1.0) * options.scales[j];
    SparseMatrix A = stiffness;
    const double* l = stiffness.valuePtr();
    double* a = A.valuePtr();
    for (Eigen::Index k = 0; k < stiffness.nonZeros(); ++k) a[k] = scaled * l[k];
    for (Eigen::Index i = 0; i < mass.size(); ++i)
      a[diagonal[static_cast<std::size_t>(i)]] += mass(i) + options.epsilon;
    return A;
  }

  void fall_back(FactoredScale& scale, const std::string& reason) const {
    scale.report.lu_fallback = true;
    scale.report.fallback_reason = to_string(kind) + ": " + reason;
    scale.report.factorization = FactorizationKind::umfpack_lu;
    scale.factor.reset();
    scale.factor.emplace(scale.A, FactorizationKind::umfpack_lu);
  }

  // The factorisation half of the check: a failed factorisation or a near-zero LDLᵀ pivot → LU.
  FactoredScale factorize(std::size_t j) const {
    FactoredScale scale;
    scale.A = matrix(j);
    scale.report.factorization = kind;
    if (kind == FactorizationKind::umfpack_lu) {
      scale.factor.emplace(scale.A, kind);
      return scale;
    }
    try {
      if (analysis)
        scale.factor.emplace(*analysis, scale.A);
      else
        scale.factor.emplace(scale.A, kind);
    } catch (const NumericalError& error) {
      fall_back(scale, error.what());
      return scale;
    }
    if (is_ldlt(kind)) {
      double largest_diagonal = 0.0;
      for (const Eigen::Index at : diagonal)
        largest_diagonal = std::max(largest_diagonal, std::abs(scale.A.valuePtr()[at]));
      const double ratio = scale.factor->ldlt_pivots().cwiseAbs().minCoeff() / largest_diagonal;
      scale.report.smallest_pivot = ratio;
      if (!(ratio > options.pivot_tolerance))
        fall_back(scale, "near-zero pivot, min |d| / max |A_ii| = " + scientific(ratio) +
                             " <= " + scientific(options.pivot_tolerance));
    } else if (kind == FactorizationKind::mumps_ldlt && scale.factor->null_pivots() > 0) {
      fall_back(scale, std::to_string(scale.factor->null_pivots()) +
                           " near-zero pivot(s), pivot row norm <= " + scientific(options.pivot_tolerance) +
                           " ||A||_inf");
    }
    return scale;
  }

  // `steps` solves with `factor`, each checked; nullopt (and the reason) when a solve with a
  // checked factorisation fails or its backward error exceeds the tolerance.
  std::optional<Mat> solve_steps(const SparseFactorization& factor, const SparseMatrix& A, const Mat& rhs,
                                 double& backward_error, std::string& reason) const {
    const bool checked = factor.kind() != FactorizationKind::umfpack_lu;
    backward_error = 0;
    Mat u, next_rhs;
    for (int step = 0; step < options.steps; ++step) {
      // Multistep diffusion: u_{j+1} = A⁻¹ (M u_j).
      if (step > 0) next_rhs = mass.asDiagonal() * u;
      const Mat& b = step == 0 ? rhs : next_rhs;
      try {
        u = factor.solve(b);
      } catch (const NumericalError& error) {
        if (!checked) throw;
        reason = error.what();
        return std::nullopt;
      }
      const double error = symmetric_backward_error(A, u, b);
      backward_error = std::max(backward_error, error);
      if (checked && !(error <= options.backward_error_tolerance)) {
        reason = to_string(factor.kind()) + ": backward error " + scientific(error) + " > " +
                 scientific(options.backward_error_tolerance);
        return std::nullopt;
      }
    }
    return u;
  }

  Mat seed_rhs(const std::vector<int>& seeds) const {
    const Eigen::Index n = mass.size();
    Mat rhs = Mat::Zero(n, static_cast<Eigen::Index>(seeds.size()));
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      if (seeds[i] < 0 || seeds[i] >= n)
        throw InvalidInputError("HeatSystems: seed " + std::to_string(seeds[i]) + " outside [0, " +
                                std::to_string(n) + ")");
      rhs(seeds[i], static_cast<Eigen::Index>(i)) = 1.0;
    }
    return rhs;
  }

  void check_scale(int scale_index) const {
    if (scale_index < 0 || scale_index >= static_cast<int>(options.scales.size()))
      throw InvalidInputError("HeatSystems: scale index " + std::to_string(scale_index) + " outside [0, " +
                              std::to_string(options.scales.size()) + ")");
  }

  Mat solve(const FactoredScale& scale, const Mat& rhs, HeatSolveReport* report) const {
    HeatSolveReport result = scale.report;
    std::string reason;
    std::optional<Mat> u = solve_steps(*scale.factor, scale.A, rhs, result.backward_error, reason);
    if (!u) {  // the solve half of the check rejected this factorisation: LU for these seeds
      const SparseFactorization lu(scale.A, FactorizationKind::umfpack_lu);
      result.lu_fallback = true;
      result.fallback_reason = reason;
      result.factorization = FactorizationKind::umfpack_lu;
      u = solve_steps(lu, scale.A, rhs, result.backward_error, reason);
    }
    if (report) *report = result;
    return std::move(*u);
  }
};

FactorizationKind heat_factorization(const HeatResponseOptions& options, Eigen::Index vertices) {
  if (options.system == HeatSystem::as_written) return options.spd_factorization;
  const bool large = options.mumps_min_vertices > 0 && vertices >= options.mumps_min_vertices;
  return options.indefinite_factorization == FactorizationKind::cholmod_ldlt && large
             ? FactorizationKind::mumps_ldlt
             : options.indefinite_factorization;
}

HeatSystems::HeatSystems(const SparseMatrix& L, const Vec& mass, HeatResponseOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.options = std::move(options);
  impl.mass = mass;
  if (L.rows() != L.cols() || L.rows() != mass.size() || L.rows() == 0)
    throw InvalidInputError("HeatSystems: L is " + std::to_string(L.rows()) + "x" + std::to_string(L.cols()) +
                            " but the mass vector has " + std::to_string(mass.size()) + " entries");
  if (impl.options.scales.empty()) throw InvalidInputError("HeatSystems: no diffusion scales given");
  for (const double t : impl.options.scales)
    if (!(t > 0.0) || !std::isfinite(t))
      throw InvalidInputError("HeatSystems: scale " + std::to_string(t) + " is not a positive number");
  if (impl.options.steps < 1)
    throw InvalidInputError("HeatSystems: steps = " + std::to_string(impl.options.steps) + ", expected >= 1");
  impl.kind = heat_factorization(impl.options, L.rows());

  // The shared pattern: L's, plus any structurally missing diagonal entry as an explicit zero.
  impl.stiffness = L;
  impl.stiffness.makeCompressed();
  const auto find_diagonal = [&](Eigen::Index i) -> Eigen::Index {
    const int* begin = impl.stiffness.innerIndexPtr() + impl.stiffness.outerIndexPtr()[i];
    const int* end = impl.stiffness.innerIndexPtr() + impl.stiffness.outerIndexPtr()[i + 1];
    const int* at = std::lower_bound(begin, end, static_cast<int>(i));
    return at != end && *at == i ? at - impl.stiffness.innerIndexPtr() : -1;
  };
  bool complete = true;
  for (Eigen::Index i = 0; i < L.rows() && complete; ++i) complete = find_diagonal(i) >= 0;
  if (!complete) {
    std::vector<Triplet> entries;
    entries.reserve(static_cast<std::size_t>(L.nonZeros() + L.rows()));
    for (int k = 0; k < L.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(L, k); it; ++it)
        entries.emplace_back(it.row(), it.col(), it.value());
    for (Eigen::Index i = 0; i < L.rows(); ++i)
      entries.emplace_back(i, i, 0.0);  // kept: setFromTriplets does not prune
    impl.stiffness.setFromTriplets(entries.begin(), entries.end());
    impl.stiffness.makeCompressed();
  }
  impl.diagonal.resize(static_cast<std::size_t>(L.rows()));
  for (Eigen::Index i = 0; i < L.rows(); ++i) impl.diagonal[static_cast<std::size_t>(i)] = find_diagonal(i);

  if (impl.kind == FactorizationKind::cholmod_supernodal || impl.kind == FactorizationKind::cholmod_ldlt)
    impl.analysis.emplace(impl.matrix(0), impl.kind);
  else if (impl.kind == FactorizationKind::mumps_ldlt)
    impl.analysis.emplace(impl.matrix(0), impl.kind, impl.options.pivot_tolerance);
}

HeatSystems::~HeatSystems() = default;
HeatSystems::HeatSystems(HeatSystems&&) noexcept = default;

const HeatResponseOptions& HeatSystems::options() const { return impl_->options; }
int HeatSystems::num_scales() const { return static_cast<int>(impl_->options.scales.size()); }

SparseMatrix HeatSystems::matrix(int scale_index) const {
  impl_->check_scale(scale_index);
  return impl_->matrix(static_cast<std::size_t>(scale_index));
}

Mat HeatSystems::raw_responses(int scale_index, const std::vector<int>& seeds,
                               HeatSolveReport* report) const {
  impl_->check_scale(scale_index);
  return solve(scale_index, impl_->seed_rhs(seeds), report);
}

Mat HeatSystems::solve(int scale_index, const Mat& rhs, HeatSolveReport* report) const {
  impl_->check_scale(scale_index);
  if (rhs.rows() != impl_->mass.size())
    throw InvalidInputError("HeatSystems: right-hand side has " + std::to_string(rhs.rows()) +
                            " rows, the mesh " + std::to_string(impl_->mass.size()) + " vertices");
  const FactoredScale scale = impl_->factorize(static_cast<std::size_t>(scale_index));
  return impl_->solve(scale, rhs, report);
}

Mat HeatSystems::seed_rhs(const std::vector<int>& seeds) const { return impl_->seed_rhs(seeds); }

struct HeatResponseSolver::ScaleFactor {
  FactoredScale scale;
};

HeatResponseSolver::HeatResponseSolver(const SparseMatrix& L, const Vec& mass, HeatResponseOptions options)
    : systems_(L, mass, std::move(options)) {
  // Each scale factorises into its own slot, so the result does not depend on scheduling.
  factors_.resize(systems_.options().scales.size());
  parallel_for(factors_.size(), [&](std::size_t j) {
    factors_[j] = std::make_unique<ScaleFactor>(ScaleFactor{systems_.impl_->factorize(j)});
  });
}

HeatResponseSolver::~HeatResponseSolver() = default;
HeatResponseSolver::HeatResponseSolver(HeatResponseSolver&&) noexcept = default;

Mat HeatResponseSolver::raw_responses(int scale_index, const std::vector<int>& seeds,
                                      HeatSolveReport* report) const {
  systems_.impl_->check_scale(scale_index);
  const Mat rhs = systems_.impl_->seed_rhs(seeds);
  return systems_.impl_->solve(factors_[static_cast<std::size_t>(scale_index)]->scale, rhs, report);
}

namespace {

// quantile_linear on `values`, reordering them (the caller's scratch copy).
double quantile_in_place(std::vector<double>& sorted, double q) {
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  // Selection instead of a full sort: Eq. 2 takes one percentile per seed and scale.
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(lo), sorted.end());
  const double a = sorted[lo];
  if (lo + 1 >= sorted.size()) return a;
  const double b = *std::min_element(sorted.begin() + static_cast<std::ptrdiff_t>(lo) + 1, sorted.end());
  const double t = h - static_cast<double>(lo);
  // numpy's _lerp, so results agree with np.percentile to the last bit.
  const double diff = b - a;
  return t >= 0.5 ? b - diff * (1.0 - t) : a + diff * t;
}

// quantile_in_place of values in [0, upper] without reordering them: a histogram pass finds the bins
// holding the two order statistics, and only those bins' values are selected among. The bin index is
// monotone in the value, so every value of a lower bin ranks below every value of a higher one and the
// order statistics — hence the result, bit for bit — are those of a full selection.
double quantile_of_bounded(const double* values, std::size_t n, double upper, double q,
                           std::vector<double>& scratch, std::vector<std::size_t>& counts) {
  constexpr std::size_t kBins = 1024;
  const double to_bin = static_cast<double>(kBins) / upper;
  if (n < 2 * kBins || !(upper > 0.0) || !std::isfinite(to_bin)) {
    scratch.assign(values, values + n);
    return quantile_in_place(scratch, q);
  }
  const auto bin_of = [&](double v) { return std::min(kBins - 1, static_cast<std::size_t>(v * to_bin)); };
  counts.assign(kBins, 0);
  for (std::size_t i = 0; i < n; ++i) ++counts[bin_of(values[i])];
  const double h = static_cast<double>(n - 1) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, n - 1);  // the next order statistic (lo itself at the top)
  std::size_t below = 0, first = 0;
  while (below + counts[first] <= lo) below += counts[first++];
  std::size_t last = first, through = below + counts[first];
  while (through <= hi) through += counts[++last];
  scratch.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t bin = bin_of(values[i]);
    if (bin >= first && bin <= last) scratch.push_back(values[i]);
  }
  const auto at = scratch.begin() + static_cast<std::ptrdiff_t>(lo - below);
  std::nth_element(scratch.begin(), at, scratch.end());
  const double a = *at;
  if (lo + 1 >= n) return a;
  const double b = *std::min_element(at + 1, scratch.end());
  const double t = h - static_cast<double>(lo);
  const double diff = b - a;  // numpy's _lerp, as quantile_in_place
  return t >= 0.5 ? b - diff * (1.0 - t) : a + diff * t;
}

}  // namespace

double quantile_linear(const Vec& values, double q) {
  if (values.size() == 0) throw InvalidInputError("quantile_linear: empty input");
  if (!(q >= 0.0 && q <= 1.0))
    throw InvalidInputError("quantile_linear: q = " + std::to_string(q) + " outside [0, 1]");
  std::vector<double> sorted(values.data(), values.data() + values.size());
  return quantile_in_place(sorted, q);
}

void varadhan_transform(Mat& responses, RawResponseStats* raw_stats) {
  const Eigen::Index n = responses.rows();
  if (raw_stats) *raw_stats = RawResponseStats{};
  if (n == 0 || responses.cols() == 0) return;
  // Order statistics behind q95: sorted[lo] and the smallest value above it.
  const std::size_t lo = static_cast<std::size_t>(std::floor(static_cast<double>(n - 1) * 0.95));
  const double clipped_psi = -std::log(0.0 + 1e-12);  // ψ of every entry with [u]₊ = 0
  Eigen::Index negatives = 0;
  double raw_min = responses(0, 0), raw_max = responses(0, 0);
  std::vector<double> scratch;
  std::vector<std::size_t> bin_counts;
  for (Eigen::Index c = 0; c < responses.cols(); ++c) {
    double* u = responses.col(c).data();
    double column_max = u[0];
    for (Eigen::Index i = 0; i < n; ++i) {
      negatives += u[i] < 0.0 ? 1 : 0;
      raw_min = std::min(raw_min, u[i]);
      column_max = std::max(column_max, u[i]);
    }
    raw_max = std::max(raw_max, column_max);
    const double denominator = column_max + 1e-12;
    // Eq. 2: ψ = −log([u]₊ / (max u + 1e-12) + 1e-12), in place. An all-nonpositive column has [u]₊ = 0.
    double psi_min = std::numeric_limits<double>::infinity(), psi_max = -psi_min;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double positive = std::max(u[i], 0.0);
      u[i] = positive > 0.0 ? -std::log(positive / denominator + 1e-12) : clipped_psi;
      psi_min = std::min(psi_min, u[i]);
      psi_max = std::max(psi_max, u[i]);
    }
    const double shifted_max = psi_max - psi_min;  // rounding is monotone: the max of the shifted values
    // Vectorised (Eigen) passes: subtraction and division are exact, so these are the scalar loop's bits.
    Eigen::Map<Eigen::ArrayXd> column(u, n);
    column -= psi_min;
    const std::size_t at_max = static_cast<std::size_t>((column == shifted_max).count());
    // Clipped responses (u ≤ 0) all map to the largest ψ: when they fill the top 5 %, both order
    // statistics are that value and the interpolation returns it exactly, with no selection.
    double q95 = shifted_max;
    if (lo + at_max < static_cast<std::size_t>(n)) {
      q95 = quantile_of_bounded(u, static_cast<std::size_t>(n), shifted_max, 0.95, scratch, bin_counts);
    }
    column /= q95 + 1e-12;
  }
  if (raw_stats) {
    raw_stats->negative_fraction = static_cast<double>(negatives) / static_cast<double>(responses.size());
    raw_stats->min = raw_min;
    raw_stats->max = raw_max;
  }
}

RawResponseStats raw_response_stats(const Mat& responses) {
  RawResponseStats stats;
  if (responses.size() == 0) return stats;
  // One pass: count, min and max together.
  const double* u = responses.data();
  Eigen::Index negatives = 0;
  double lowest = u[0], highest = u[0];
  for (Eigen::Index i = 0; i < responses.size(); ++i) {
    negatives += u[i] < 0.0 ? 1 : 0;
    lowest = std::min(lowest, u[i]);
    highest = std::max(highest, u[i]);
  }
  stats.negative_fraction = static_cast<double>(negatives) / static_cast<double>(responses.size());
  stats.min = lowest;
  stats.max = highest;
  return stats;
}

}  // namespace pr
