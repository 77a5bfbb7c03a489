#include "descriptors/spectral.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/errors.h"

namespace pr {

std::string to_string(SpectrumSign sign) {
  switch (sign) {
    case SpectrumSign::psd:
      return "psd";
    case SpectrumSign::libigl_pyfm:
      return "libigl_pyfm";
    case SpectrumSign::libigl_signed:
      return "libigl_signed";
  }
  return "?";
}

SpectrumSign spectrum_sign_from_string(const std::string& name) {
  if (name == "psd") return SpectrumSign::psd;
  if (name == "libigl_pyfm") return SpectrumSign::libigl_pyfm;
  if (name == "libigl_signed") return SpectrumSign::libigl_signed;
  throw InvalidInputError("spectrum sign '" + name + "': expected psd, libigl_pyfm or libigl_signed");
}

Spectrum solver_spectrum(const Spectrum& psd, SpectrumSign sign) {
  if (sign == SpectrumSign::psd) return psd;
  const Eigen::Index K = psd.values.size();
  Spectrum out;
  out.values.resize(K);
  out.vectors.resize(psd.vectors.rows(), K);
  // The solver's order for −L: ascending −λ, i.e. the PSD modes reversed.
  for (Eigen::Index j = 0; j < K; ++j) out.vectors.col(j) = psd.vectors.col(K - 1 - j);
  if (sign == SpectrumSign::libigl_signed) {
    for (Eigen::Index j = 0; j < K; ++j) out.values(j) = -psd.values(K - 1 - j);
  } else {
    // pyFM: abs_ev = sorted(np.abs(evals)) = the PSD values again, now beside the reversed vectors.
    out.values = psd.values.cwiseAbs();
    std::sort(out.values.begin(), out.values.end());
  }
  return out;
}

std::string to_string(SihksDerivative derivative) {
  switch (derivative) {
    case SihksDerivative::analytic:
      return "analytic";
    case SihksDerivative::finite_difference:
      return "finite_difference";
    case SihksDerivative::second_difference:
      return "second_difference";
  }
  return "?";
}

namespace {

// An eigenvalue at most this fraction of λ_max is a zero mode (the constant φ₀, one per component).
constexpr double kZeroModeRelative = 1e-8;

void check_spectrum(const Spectrum& spectrum, const std::string& who) {
  if (spectrum.values.size() == 0) throw InvalidInputError(who + ": empty spectrum");
  if (spectrum.vectors.cols() != spectrum.values.size())
    throw InvalidInputError(who + ": " + std::to_string(spectrum.values.size()) + " eigenvalues but " +
                            std::to_string(spectrum.vectors.cols()) + " eigenvectors");
  if (!spectrum.values.allFinite() || !spectrum.vectors.allFinite())
    throw InvalidInputError(who + ": spectrum contains NaN or Inf");
}

double zero_mode_threshold(const Vec& eigenvalues) {
  return kZeroModeRelative * eigenvalues.cwiseAbs().maxCoeff();
}

// Indices of the eigenpairs with λ > threshold (or all of them), in order.
std::vector<Eigen::Index> select_modes(const Vec& eigenvalues, bool keep_all, double threshold) {
  std::vector<Eigen::Index> modes;
  for (Eigen::Index k = 0; k < eigenvalues.size(); ++k)
    if (keep_all || std::abs(eigenvalues(k)) > threshold) modes.push_back(k);  // |λ|: a negated spectrum too
  return modes;
}

// φ_k(x)² of the selected modes (#V×K') and their eigenvalues.
void squared_modes(const Spectrum& spectrum, const std::vector<Eigen::Index>& modes, Mat& phi_squared,
                   Vec& values) {
  const Eigen::Index K = static_cast<Eigen::Index>(modes.size());
  phi_squared.resize(spectrum.vectors.rows(), K);
  values.resize(K);
  for (Eigen::Index c = 0; c < K; ++c) {
    phi_squared.col(c) = spectrum.vectors.col(modes[static_cast<std::size_t>(c)]).array().square();
    values(c) = spectrum.values(modes[static_cast<std::size_t>(c)]);
  }
}

// n points from a to b inclusive (numpy linspace; n = 1 gives a).
Vec linspace(double a, double b, int n) {
  Vec out(n);
  for (int i = 0; i < n; ++i)
    out(i) = n == 1 ? a : a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
  if (n > 1) out(n - 1) = b;
  return out;
}

}  // namespace

// ---------------------------------------------------------------- HKS (docs/methods.md#hks)

Vec hks_times(const Vec& eigenvalues, const HksOptions& options) {
  if (options.num_times < 1)
    throw InvalidInputError("hks: num_times must be ≥ 1, got " + std::to_string(options.num_times));
  Vec times(options.num_times);
  if (options.grid == HksTimeGrid::fixed) {
    if (!(options.fixed_t0 > 0) || !(options.fixed_base > 0))
      throw InvalidInputError("hks: fixed grid needs fixed_t0 > 0 and fixed_base > 0");
    for (int i = 0; i < options.num_times; ++i) times(i) = options.fixed_t0 * std::pow(options.fixed_base, i);
    return times;
  }
  if (eigenvalues.size() == 0) throw InvalidInputError("hks: empty spectrum");
  // λ_1: smallest |λ| above the zero-mode threshold; λ_max: largest |λ| (on a PSD spectrum the
  // first positive and the last eigenvalue). `sun` keeps their signs, `pyfm` takes |λ|.
  const double threshold = zero_mode_threshold(eigenvalues);
  Eigen::Index first = -1, largest = 0;
  for (Eigen::Index k = 0; k < eigenvalues.size(); ++k) {
    const double magnitude = std::abs(eigenvalues(k));
    if (magnitude > std::abs(eigenvalues(largest))) largest = k;
    if (magnitude > threshold && (first < 0 || magnitude < std::abs(eigenvalues(first)))) first = k;
  }
  if (first < 0)
    throw InvalidInputError("hks: " + std::string(options.grid == HksTimeGrid::sun ? "sun" : "pyfm") +
                            " time grid needs a non-zero eigenvalue");
  const double lambda_1 = std::abs(eigenvalues(first)), lambda_max = std::abs(eigenvalues(largest));
  // pyFM: t = geomspace(4 ln10/λ_max, 4 ln10/λ_1, n), i.e. e^{−λt} = 1e-4 at both ends.
  const double t_min = 4.0 * std::log(10.0) / lambda_max, t_max = 4.0 * std::log(10.0) / lambda_1;
  times = linspace(std::log(t_min), std::log(t_max), options.num_times).array().exp();
  if (options.grid == HksTimeGrid::sun) {
    const bool negative_1 = eigenvalues(first) < 0, negative_max = eigenvalues(largest) < 0;
    if (negative_1 != negative_max)
      throw InvalidInputError(
          "hks: sun time grid from eigenvalues of both signs (λ_1 and λ_max differ in sign)");
    if (negative_1) times = -times;  // 4 ln10 / (−λ): the grid changes sign with the spectrum
  }
  return times;
}

Mat hks(const Spectrum& spectrum, const HksOptions& options) {
  check_spectrum(spectrum, "hks");
  const Vec times = hks_times(spectrum.values, options);
  const auto modes =
      select_modes(spectrum.values, options.keep_zero_mode, zero_mode_threshold(spectrum.values));
  if (modes.empty()) throw InvalidInputError("hks: no eigenpairs left after dropping the zero mode");
  Mat phi_squared;
  Vec values;
  squared_modes(spectrum, modes, phi_squared, values);
  // The heat-trace ratio is invariant to a common factor e^{λ_ref t}: factoring out the smallest
  // eigenvalue keeps large times from underflowing to 0/0. Unscaled values are taken as they are.
  // (With negative times, from a sun grid on a negated spectrum, the largest λ is the reference.)
  const bool negative_times = times(0) < 0;
  const double reference = options.scaled ? (negative_times ? values.maxCoeff() : values.minCoeff()) : 0.0;
  const Mat decay = (-(values.array() - reference).matrix() * times.transpose()).array().exp();  // K×T
  Mat signature = phi_squared * decay;  // HKS(x,t) = Σ_k e^{−λ_k t} φ_k(x)², one matrix product
  if (options.scaled) signature.array().rowwise() /= decay.colwise().sum().array();  // heat trace
  // Unscaled e^{+tλ} (a negated spectrum on a |λ| grid) can overflow: the code would have made inf.
  if (!signature.allFinite())
    throw NumericalError(
        "hks: e^{-t lambda} is not finite (unscaled signature of a negated spectrum overflowed)");
  return signature;
}

// ---------------------------------------------------------------- WKS (docs/methods.md#wks)

Mat wks(const Spectrum& spectrum, const WksOptions& options) {
  check_spectrum(spectrum, "wks");
  const int n = options.num_energies;
  if (n < 1) throw InvalidInputError("wks: num_energies must be ≥ 1, got " + std::to_string(n));
  // Both grids drop λ ≤ zero_cutoff (pyFM; §11 "keep λ₀ out of WKS"): log λ₀ would be −∞.
  const auto modes = select_modes(spectrum.values, false, options.zero_cutoff);
  if (modes.size() < 2)
    throw InvalidInputError("wks: need at least 2 eigenvalues above zero_cutoff, got " +
                            std::to_string(modes.size()));
  Mat phi_squared;
  Vec values;
  squared_modes(spectrum, modes, phi_squared, values);
  const Vec log_values = values.array().abs().log();  // log|λ| (pyFM np.log(np.abs(evals))): any sign
  const double log_min = log_values.minCoeff(), log_max = log_values.maxCoeff();

  Vec energies;
  double sigma = 0;
  if (options.grid == WksEnergyGrid::pyfm) {
    sigma = 7.0 * (log_max - log_min) / n;
    energies = linspace(log_min + 2.0 * sigma, log_max - 2.0 * sigma, n);  // reversed when 4σ > range (§12)
  } else {
    if (n < 2) throw InvalidInputError("wks: aubry grid needs num_energies ≥ 2 (σ is a multiple of e₂ − e₁)");
    // Aubry: e from log of the first non-zero eigenvalue to log λ_max / 1.02, σ = factor·Δe.
    energies = linspace(log_min, log_max / 1.02, n);  // log_min: the first kept λ of a sorted spectrum
    sigma = options.variance_factor * (energies(1) - energies(0));
  }
  if (!(std::abs(sigma) > 0) || !std::isfinite(sigma))
    throw InvalidInputError("wks: degenerate energy bandwidth σ = " + std::to_string(sigma));

  // G(k, e) = exp(−(e − log λ_k)² / 2σ²), K×N.
  const Mat distance = log_values.replicate(1, n) - energies.transpose().replicate(values.size(), 1);
  const Mat gaussians = (-distance.array().square() / (2.0 * sigma * sigma)).exp();
  Mat signature = phi_squared * gaussians;
  if (options.scaled) {
    const Eigen::RowVectorXd normaliser = gaussians.colwise().sum();  // C_e
    if (!(normaliser.minCoeff() > 0))
      throw NumericalError("wks: energy normaliser C_e underflowed to 0 (energy grid outside the spectrum)");
    signature.array().rowwise() /= normaliser.array();
  }
  return signature;
}

// ---------------------------------------------------------------- SI-HKS (docs/methods.md#si-hks)

Mat sihks(const Spectrum& spectrum, const SihksOptions& options) {
  check_spectrum(spectrum, "sihks");
  if (!(options.alpha > 0) || options.alpha == 1.0)
    throw InvalidInputError("sihks: alpha must be > 0 and ≠ 1, got " + std::to_string(options.alpha));
  if (!(options.t0 > 0)) throw InvalidInputError("sihks: t0 must be > 0, got " + std::to_string(options.t0));
  if (!(options.tau_step > 0) || !(options.tau_max >= options.tau_min))
    throw InvalidInputError("sihks: need tau_step > 0 and tau_max ≥ tau_min");
  // MATLAB colon semantics tau_min:tau_step:tau_max (the slack absorbs 1/16 rounding).
  const int samples =
      static_cast<int>(std::floor((options.tau_max - options.tau_min) / options.tau_step + 1e-9)) + 1;
  const int first_bin = options.drop_dc ? 1 : 0;
  // A difference of the τ series has one sample fewer; the DFT runs over what the derivative gives.
  const bool differenced = options.derivative != SihksDerivative::analytic;
  const int series_length = differenced ? samples - 1 : samples;
  if (options.num_frequencies < 1 || first_bin + options.num_frequencies > series_length)
    throw InvalidInputError("sihks: num_frequencies " + std::to_string(options.num_frequencies) +
                            " does not fit the " + std::to_string(series_length) + " τ samples");

  const auto modes =
      select_modes(spectrum.values, options.keep_zero_mode, zero_mode_threshold(spectrum.values));
  if (modes.empty()) throw InvalidInputError("sihks: no eigenpairs left after dropping the zero mode");
  Mat phi_squared;
  Vec values;
  squared_modes(spectrum, modes, phi_squared, values);
  const Eigen::Index V = phi_squared.rows(), K = values.size();

  Vec times(samples);
  for (int i = 0; i < samples; ++i)
    times(i) = options.t0 * std::pow(options.alpha, options.tau_min + i * options.tau_step);

  // sc(x,τ) = −ln α · Σ λ_k t e^{−λ_k t} φ_k² / Σ e^{−λ_k t} φ_k², t = t0 α^τ: the analytic
  // d/dτ log h(x, t). e^{−λ_ref t} cancels in the ratio and keeps large t from underflowing.
  const double reference = values.minCoeff();
  Mat weights(
      K, 2 * samples);  // [e^{−(λ_k−λ_ref)t_i} | λ_k t_i e^{−(λ_k−λ_ref)t_i}]: one product gives both sums
  weights.leftCols(samples) = (-(values.array() - reference).matrix() * times.transpose())
                                  .array()
                                  .exp()
                                  .unaryExpr(&drop_negligible_heat_weight);
  weights.rightCols(samples) = weights.leftCols(samples).array() * (values * times.transpose()).array();

  // |DFT over τ| of each row, bins first_bin … first_bin + F − 1, as one product with [cos | sin].
  // The angle index (j·m mod n) keeps the argument of cos/sin small and exact.
  const int F = options.num_frequencies;
  Mat fourier(series_length, 2 * F);
  for (int j = 0; j < series_length; ++j)
    for (int m = 0; m < F; ++m) {
      const long phase = (static_cast<long>(j) * (first_bin + m)) % series_length;
      const double angle =
          2.0 * std::numbers::pi * static_cast<double>(phase) / static_cast<double>(series_length);
      fourier(j, m) = std::cos(angle);
      fourier(j, F + m) = std::sin(angle);
    }

  // Rows in blocks: the #V×n intermediates never exist in full (page faults on fresh 15 MB
  // buffers cost more than the arithmetic), and each block's buffers are reused.
  const double minus_log_alpha = -std::log(options.alpha);
  constexpr Eigen::Index kBlockRows = 256;
  Mat sums(kBlockRows, 2 * samples), scale_derivative(kBlockRows, samples), spectrum_block(kBlockRows, 2 * F);
  Mat log_heat(differenced ? kBlockRows : 0, samples), series(differenced ? kBlockRows : 0, series_length);
  Mat signature(V, F);
  for (Eigen::Index start = 0; start < V; start += kBlockRows) {
    const Eigen::Index rows = std::min(kBlockRows, V - start);
    auto block_sums = sums.topRows(rows);
    block_sums.noalias() = phi_squared.middleRows(start, rows) * weights;
    for (int i = 0; i < samples; ++i)
      for (Eigen::Index r = 0; r < rows; ++r) {
        const double den = block_sums(r, i);
        if (den >= std::numeric_limits<double>::min()) {
          scale_derivative(r, i) = minus_log_alpha * block_sums(r, samples + i) / den;
          if (options.derivative == SihksDerivative::finite_difference)
            log_heat(r, i) = std::log(den) - reference * times(i);  // log h = log Σ w φ² − λ_ref t
          continue;
        }
        // Every surviving term underflowed at this vertex: the same ratio in log space,
        // Σ w_k λ_k t / Σ w_k with log w_k = log φ_k² − (λ_k − λ_ref) t.
        const Eigen::Index x = start + r;
        double log_max = -std::numeric_limits<double>::infinity();
        for (Eigen::Index k = 0; k < K; ++k)
          if (phi_squared(x, k) > 0)
            log_max = std::max(log_max, std::log(phi_squared(x, k)) - (values(k) - reference) * times(i));
        double weight_sum = 0, weighted = 0;
        if (std::isfinite(log_max))
          for (Eigen::Index k = 0; k < K; ++k) {
            if (!(phi_squared(x, k) > 0)) continue;
            const double w =
                std::exp(std::log(phi_squared(x, k)) - (values(k) - reference) * times(i) - log_max);
            weight_sum += w;
            weighted += w * values(k) * times(i);
          }
        scale_derivative(r, i) =
            weight_sum > 0 ? minus_log_alpha * weighted / weight_sum : 0.0;  // all φ_k(x) = 0
        if (options.derivative == SihksDerivative::finite_difference)
          log_heat(r, i) = weight_sum > 0 ? std::log(weight_sum) + log_max - reference * times(i) : 0.0;
      }
    auto block_spectrum = spectrum_block.topRows(rows);
    if (!differenced) {
      block_spectrum.noalias() = scale_derivative.topRows(rows) * fourier;
    } else {
      const Mat& source =
          options.derivative == SihksDerivative::finite_difference ? log_heat : scale_derivative;
      series.topRows(rows) =
          source.topRows(rows).rightCols(series_length) - source.topRows(rows).leftCols(series_length);
      block_spectrum.noalias() = series.topRows(rows) * fourier;
    }
    signature.middleRows(start, rows) =
        (block_spectrum.leftCols(F).array().square() + block_spectrum.rightCols(F).array().square()).sqrt();
  }
  return signature;
}

}  // namespace pr
