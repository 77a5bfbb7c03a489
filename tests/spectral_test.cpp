#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "core/errors.h"
#include "descriptors/spectral.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "test_meshes.h"

using pr::Mat;
using pr::Vec;

namespace {

pr::Spectrum sphere_spectrum(int count, double scale = 1.0) {
  pr::TriMesh mesh = pr::test::icosphere(3);  // 642 vertices
  mesh.V *= scale;
  pr::SpectrumOptions options;
  options.count = count;
  return pr::compute_spectrum(pr::cotan_stiffness(mesh), pr::lumped_mass(mesh), options);
}

// Shared across test cases: one eigensolve per configuration.
const pr::Spectrum& sphere48() {
  static const pr::Spectrum s = sphere_spectrum(48);
  return s;
}

double relative_difference(const Mat& a, const Mat& b) { return (a - b).norm() / a.norm(); }

// Naive reference of one SI-HKS row: the analytic log-derivative by loops, then the DFT by loops.
Vec naive_sihks_row(const pr::Spectrum& s, Eigen::Index x, const pr::SihksOptions& o) {
  const int n = static_cast<int>(std::floor((o.tau_max - o.tau_min) / o.tau_step + 1e-9)) + 1;
  const double threshold = 1e-8 * s.values.cwiseAbs().maxCoeff();
  std::vector<double> sc(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = o.t0 * std::pow(o.alpha, o.tau_min + i * o.tau_step);
    double num = 0, den = 0;
    for (Eigen::Index k = 0; k < s.values.size(); ++k) {
      if (!o.keep_zero_mode && s.values(k) <= threshold) continue;
      const double w = std::exp(-s.values(k) * t) * s.vectors(x, k) * s.vectors(x, k);
      num += s.values(k) * t * w;
      den += w;
    }
    sc[static_cast<std::size_t>(i)] = -std::log(o.alpha) * num / den;
  }
  Vec row(o.num_frequencies);
  for (int m = 0; m < o.num_frequencies; ++m) {
    const int bin = m + (o.drop_dc ? 1 : 0);
    std::complex<double> sum = 0;
    for (int j = 0; j < n; ++j)
      sum += sc[static_cast<std::size_t>(j)] * std::polar(1.0, -2.0 * std::numbers::pi * j * bin / n);
    row(m) = std::abs(sum);
  }
  return row;
}

}  // namespace

TEST_CASE("HKS is Σ e^{−λt} φ², one matrix product equal to the direct loop") {
  const pr::Spectrum& s = sphere48();
  pr::HksOptions options;
  options.scaled = false;
  const Vec times = pr::hks_times(s.values, options);
  const Mat h = pr::hks(s, options);
  REQUIRE(h.rows() == s.vectors.rows());
  REQUIRE(h.cols() == options.num_times);
  Mat direct = Mat::Zero(h.rows(), h.cols());
  Vec trace = Vec::Zero(h.cols());
  for (Eigen::Index j = 0; j < h.cols(); ++j)
    for (Eigen::Index k = 0; k < s.values.size(); ++k) {
      trace(j) += std::exp(-s.values(k) * times(j));
      for (Eigen::Index x = 0; x < h.rows(); ++x)
        direct(x, j) += std::exp(-s.values(k) * times(j)) * s.vectors(x, k) * s.vectors(x, k);
    }
  CHECK(relative_difference(direct, h) < 1e-12);

  options.scaled = true;  // divided by the heat trace Σ_k e^{−λ_k t}
  Mat direct_scaled = direct;
  for (Eigen::Index j = 0; j < h.cols(); ++j) direct_scaled.col(j) /= trace(j);
  CHECK(relative_difference(direct_scaled, pr::hks(s, options)) < 1e-12);

  // Dropping φ₀ removes exactly e^{−λ₀t}φ₀² from every entry.
  options.scaled = false;
  options.keep_zero_mode = false;
  const Mat without_zero = pr::hks(s, options);
  for (Eigen::Index j = 0; j < h.cols(); ++j) {
    const Vec removed = std::exp(-s.values(0) * times(j)) * s.vectors.col(0).array().square().matrix();
    CHECK((h.col(j) - without_zero.col(j) - removed).norm() < 1e-12 * h.col(j).norm());
  }
}

TEST_CASE("scaled HKS without φ₀ stays finite when every e^{−λt} underflows") {
  pr::HksOptions options;
  options.grid = pr::HksTimeGrid::fixed;  // t up to 1024·1.32²³ ≈ 6e5: e^{−2t} = 0 in double
  options.keep_zero_mode = false;
  const Mat h = pr::hks(sphere48(), options);
  REQUIRE(h.allFinite());
  // At large t only the l = 1 triplet survives: Σ_m φ_1m² / 3 = (3/4π)/3 on the sphere.
  CHECK(h.col(h.cols() - 1).mean() == doctest::Approx(1.0 / (4 * std::numbers::pi)).epsilon(0.02));
}

TEST_CASE("HKS time grids: pyFM geometric 4ln10/λ_max … 4ln10/λ_1, fixed t0·base^τ") {
  Vec values(4);
  values << 1e-14, 2.0, 5.0, 40.0;
  pr::HksOptions options;
  options.num_times = 5;
  const Vec t = pr::hks_times(values, options);
  CHECK(t(0) == doctest::Approx(4 * std::log(10.0) / 40.0));
  CHECK(t(4) == doctest::Approx(4 * std::log(10.0) / 2.0));  // λ₀ ≈ 0 is not λ_1
  for (int i = 1; i < 4; ++i) CHECK(t(i + 1) / t(i) == doctest::Approx(t(1) / t(0)));
  options.grid = pr::HksTimeGrid::fixed;
  const Vec fixed = pr::hks_times(values, options);
  CHECK(fixed(0) == doctest::Approx(1024.0));
  CHECK(fixed(3) == doctest::Approx(1024.0 * 1.32 * 1.32 * 1.32));
}

TEST_CASE("HKS on the sphere is constant across vertices and matches Σ (2l+1)/4π e^{−l(l+1)t}") {
  // 36 = complete multiplets l ≤ 5: Σ_m Y_lm(x)² = (2l+1)/4π at every x (addition theorem).
  // Taken from the 48-pair solve: its first 36 pairs hold every l ≤ 5 copy.
  pr::Spectrum s;
  s.values = sphere48().values.head(36);
  s.vectors = sphere48().vectors.leftCols(36);
  pr::HksOptions options;
  options.scaled = false;
  options.grid = pr::HksTimeGrid::fixed;
  options.fixed_t0 = 0.02;
  options.fixed_base = 1.5;
  options.num_times = 8;
  const Mat h = pr::hks(s, options);
  const Vec times = pr::hks_times(s.values, options);
  for (Eigen::Index j = 0; j < h.cols(); ++j) {
    const double mean = h.col(j).mean();
    // 642 vertices: the l = 5 modes carry a few % discretisation error at the smallest t.
    CHECK((h.col(j).maxCoeff() - h.col(j).minCoeff()) / mean < 0.05);
    double analytic = 0;
    for (int l = 0; l <= 5; ++l)
      analytic += (2 * l + 1) / (4 * std::numbers::pi) * std::exp(-l * (l + 1) * times(j));
    CHECK(mean == doctest::Approx(analytic).epsilon(0.03));
  }
  // A cut multiplet (l = 6 only partly inside 48 eigenpairs) is not constant: the test can tell.
  const Mat partial = pr::hks(sphere48(), options);
  MESSAGE("relative spread at t = 0.02: complete "
          << (h.col(0).maxCoeff() - h.col(0).minCoeff()) / h.col(0).mean() << ", cut multiplet "
          << (partial.col(0).maxCoeff() - partial.col(0).minCoeff()) / partial.col(0).mean());
  CHECK((partial.col(0).maxCoeff() - partial.col(0).minCoeff()) / partial.col(0).mean() > 0.05);
}

TEST_CASE("WKS: non-negative, scaled rows are weighted averages of φ², formula by loop") {
  const pr::Spectrum& s = sphere48();
  pr::WksOptions options;  // aubry grid, scaled
  const Mat w = pr::wks(s, options);
  REQUIRE(w.rows() == s.vectors.rows());
  REQUIRE(w.cols() == options.num_energies);
  CHECK(w.allFinite());
  CHECK(w.minCoeff() >= 0.0);
  // Scaled: Σ_k φ_k² g_k / Σ_k g_k lies between min_k φ_k² and max_k φ_k² (kept modes, k ≥ 1).
  const Mat phi2 = s.vectors.rightCols(s.values.size() - 1).array().square();
  for (Eigen::Index x = 0; x < w.rows(); ++x) {
    CHECK(w.row(x).maxCoeff() <= phi2.row(x).maxCoeff() * (1 + 1e-12));
    CHECK(w.row(x).minCoeff() >= phi2.row(x).minCoeff() * (1 - 1e-12));
  }
  // Aubry grid by hand: e = linspace(log λ_1, log λ_max / 1.02, N), σ = 6 Δe.
  const double e0 = std::log(s.values(1)), e_last = std::log(s.values.maxCoeff()) / 1.02;
  const int N = options.num_energies;
  const double sigma = 6.0 * (e_last - e0) / (N - 1);
  for (int j : {0, 7, N - 1}) {
    const double e = e0 + (e_last - e0) * j / (N - 1);
    for (Eigen::Index x : {Eigen::Index{0}, Eigen::Index{100}, Eigen::Index{641}}) {
      double num = 0, den = 0;
      for (Eigen::Index k = 1; k < s.values.size(); ++k) {
        const double g = std::exp(-std::pow(e - std::log(s.values(k)), 2) / (2 * sigma * sigma));
        num += g * s.vectors(x, k) * s.vectors(x, k);
        den += g;
      }
      CHECK(w(x, j) == doctest::Approx(num / den).epsilon(1e-10));
    }
  }
  options.grid = pr::WksEnergyGrid::pyfm;
  const Mat pyfm = pr::wks(s, options);
  CHECK(pyfm.allFinite());
  CHECK(pyfm.minCoeff() >= 0.0);
}

TEST_CASE("SI-HKS equals the naive log-derivative + DFT and keeps the requested bins") {
  const pr::Spectrum& s = sphere48();
  pr::SihksOptions options;
  const Mat si = pr::sihks(s, options);
  REQUIRE(si.cols() == options.num_frequencies);
  CHECK(si.allFinite());
  for (Eigen::Index x : {Eigen::Index{0}, Eigen::Index{321}}) {
    const Vec reference = naive_sihks_row(s, x, options);
    CHECK((si.row(x).transpose() - reference).norm() < 1e-9 * reference.norm());
  }
  options.drop_dc = false;
  options.keep_zero_mode = true;
  options.num_frequencies = 5;
  const Mat with_dc = pr::sihks(s, options);
  const Vec reference = naive_sihks_row(s, 5, options);
  CHECK((with_dc.row(5).transpose() - reference).norm() < 1e-9 * reference.norm());
  options.num_frequencies = 10000;
  CHECK_THROWS_AS(pr::sihks(s, options), pr::InvalidInputError);
}

TEST_CASE("SI-HKS is scale invariant where HKS is not") {
  // Scaling the mesh by 2 divides every eigenvalue by 4 = α², i.e. shifts sc(x, τ) by 2 along τ.
  // With a τ window wide enough for sc to vanish at both ends, |DFT| does not see the shift.
  const pr::Spectrum& s = sphere48();
  const pr::Spectrum s2 = sphere_spectrum(48, 2.0);
  pr::SihksOptions options;
  options.keep_zero_mode = true;  // h → φ₀² for large t, so sc → 0 at the far end
  options.t0 = 1e-5;
  options.tau_min = 0;
  options.tau_max = 28;
  const double sihks_change = relative_difference(pr::sihks(s, options), pr::sihks(s2, options));
  pr::HksOptions hks_options;
  hks_options.grid = pr::HksTimeGrid::fixed;  // the same times for both meshes
  hks_options.fixed_t0 = 0.01;
  hks_options.scaled = false;
  const double hks_change = relative_difference(pr::hks(s, hks_options), pr::hks(s2, hks_options));
  MESSAGE("relative change under ×2 scaling: SI-HKS " << sihks_change << ", HKS " << hks_change);
  CHECK(hks_change > 0.5);
  CHECK(sihks_change < 1e-3);
}

TEST_CASE("SI-HKS survives underflow of every heat term at a vertex") {
  // Vertex 0 only sees the λ = 1000 mode; e^{−(1000−1)t} underflows for t ≳ 0.75, yet
  // sc(0, τ) = −ln α · 1000 t exactly.
  pr::Spectrum s;
  s.values.resize(2);
  s.values << 1.0, 1000.0;
  s.vectors.resize(2, 2);
  s.vectors << 0.0, 0.5, 1.0, 0.5;
  const pr::SihksOptions options;  // t up to 0.01·2^15 ≈ 328
  const Mat si = pr::sihks(s, options);
  CHECK(si.allFinite());
  const Vec reference = naive_sihks_row(s, 1, options);  // vertex 1: no underflow issue
  CHECK((si.row(1).transpose() - reference).norm() < 1e-9 * reference.norm());
  const int n = 241;
  for (int m : {0, 5}) {
    std::complex<double> sum = 0;
    for (int j = 0; j < n; ++j)
      sum += -std::log(2.0) * 1000.0 * 0.01 * std::pow(2.0, j / 16.0) *
             std::polar(1.0, -2.0 * std::numbers::pi * j * (m + 1) / n);
    CHECK(si(0, m) == doctest::Approx(std::abs(sum)).epsilon(1e-9));
  }
}

TEST_CASE("spectral signatures reject malformed spectra") {
  pr::Spectrum bad;
  bad.values = Vec::Ones(3);
  bad.vectors = Mat::Ones(5, 2);
  CHECK_THROWS_AS(pr::hks(bad), pr::InvalidInputError);
  CHECK_THROWS_AS(pr::wks(bad), pr::InvalidInputError);
  CHECK_THROWS_AS(pr::sihks(bad), pr::InvalidInputError);
}

// ---------------------------------------------------------------- sign of L in the spectrum

namespace {

// HKS by loops over a given list of (λ, φ) pairs and times, unscaled or scaled by the heat trace.
Mat naive_hks(const Vec& values, const Mat& vectors, const Vec& times, bool scaled) {
  Mat out(vectors.rows(), times.size());
  for (Eigen::Index t = 0; t < times.size(); ++t) {
    double trace = 0;
    for (Eigen::Index k = 0; k < values.size(); ++k) trace += std::exp(-values(k) * times(t));
    for (Eigen::Index x = 0; x < vectors.rows(); ++x) {
      double sum = 0;
      for (Eigen::Index k = 0; k < values.size(); ++k)
        sum += std::exp(-values(k) * times(t)) * vectors(x, k) * vectors(x, k);
      out(x, t) = scaled ? sum / trace : sum;
    }
  }
  return out;
}

}  // namespace

TEST_CASE(
    "solver_spectrum: a negated stiffness gives -lambda in solver order, pyFM pairs sorted |lambda| with "
    "reversed modes") {
  const pr::Spectrum& psd = sphere48();
  const Eigen::Index K = psd.values.size();
  CHECK(pr::solver_spectrum(psd, pr::SpectrumSign::psd).values == psd.values);
  const pr::Spectrum signed_ = pr::solver_spectrum(psd, pr::SpectrumSign::libigl_signed);
  const pr::Spectrum pyfm = pr::solver_spectrum(psd, pr::SpectrumSign::libigl_pyfm);
  for (Eigen::Index j = 0; j < K; ++j) {
    CHECK(signed_.values(j) == -psd.values(K - 1 - j));  // ascending −λ (scipy eigsh order)
    CHECK(signed_.vectors.col(j) == psd.vectors.col(K - 1 - j));
    CHECK(pyfm.values(j) == doctest::Approx(std::abs(psd.values(j))).epsilon(1e-12));  // sorted |λ|
    CHECK(pyfm.vectors.col(j) == psd.vectors.col(K - 1 - j));                          // modes not re-sorted
  }
  CHECK(pr::spectrum_sign_from_string("libigl_pyfm") == pr::SpectrumSign::libigl_pyfm);
  CHECK_THROWS_AS(pr::spectrum_sign_from_string("nsd"), pr::InvalidInputError);
}

TEST_CASE(
    "hks on a negated spectrum: e^{+t lambda} on the |lambda| grid, the PSD values again on the signed (sun) "
    "grid") {
  const pr::Spectrum& psd = sphere48();
  const pr::Spectrum negated = pr::solver_spectrum(psd, pr::SpectrumSign::libigl_signed);
  pr::HksOptions options;
  options.num_times = 6;
  for (bool scaled : {true, false}) {
    CAPTURE(scaled);
    options.scaled = scaled;
    options.grid = pr::HksTimeGrid::pyfm;
    const Vec times = pr::hks_times(psd.values, options);
    CHECK(pr::hks_times(negated.values, options) == times);  // |λ|: the grid does not see the sign
    // pyfm grid + signed eigenvalues: Σ e^{+tλ} φ², exactly what code using the raw eigenvalues computes.
    if (scaled) {
      const Mat expected = naive_hks(negated.values, negated.vectors, times, scaled);
      CHECK(relative_difference(expected, pr::hks(negated, options)) < 1e-9);
      CHECK(relative_difference(pr::hks(psd, options), pr::hks(negated, options)) > 0.1);
    }
    // sun grid: t = 4 ln10 / λ from the signed λ, so every t is negative and e^{−tλ} decays again.
    options.grid = pr::HksTimeGrid::sun;
    const Vec signed_times = pr::hks_times(negated.values, options);
    CHECK((signed_times.array() < 0).all());
    CHECK(relative_difference(-times, signed_times) < 1e-12);
    CHECK(relative_difference(pr::hks(psd, options), pr::hks(negated, options)) < 1e-9);
    CHECK(pr::hks_times(psd.values, options) == times);  // on a PSD spectrum sun is pyFM's grid
  }
  // pyFM's pairing of sorted |λ| with the reversed modes is a different signature.
  const pr::Spectrum pyfm = pr::solver_spectrum(psd, pr::SpectrumSign::libigl_pyfm);
  options.grid = pr::HksTimeGrid::pyfm;
  options.scaled = true;
  CHECK(relative_difference(pr::hks(psd, options), pr::hks(pyfm, options)) > 0.1);
  CHECK(relative_difference(naive_hks(pyfm.values, pyfm.vectors, pr::hks_times(pyfm.values, options), true),
                            pr::hks(pyfm, options)) < 1e-9);
}

TEST_CASE("wks and sihks on a negated spectrum") {
  const pr::Spectrum& psd = sphere48();
  const pr::Spectrum negated = pr::solver_spectrum(psd, pr::SpectrumSign::libigl_signed);
  // WKS works on log|λ|: the signed spectrum gives the PSD signature; pyFM's reversed pairing does not.
  pr::WksOptions wks;
  CHECK(relative_difference(pr::wks(psd, wks), pr::wks(negated, wks)) < 1e-12);
  CHECK(relative_difference(pr::wks(psd, wks),
                            pr::wks(pr::solver_spectrum(psd, pr::SpectrumSign::libigl_pyfm), wks)) > 0.1);
  // SI-HKS differentiates log Σ e^{+λt} φ²: finite, and not the PSD signature.
  pr::SihksOptions sihks;
  sihks.keep_zero_mode = true;
  const Mat a = pr::sihks(psd, sihks), b = pr::sihks(negated, sihks);
  CHECK(b.allFinite());
  CHECK(relative_difference(a, b) > 0.1);
}

TEST_CASE("sihks derivative variants: |DFT| of diff(log h) and of diff of the analytic derivative") {
  const pr::Spectrum& s = sphere48();
  pr::SihksOptions o;
  o.tau_max = 6.0;  // 97 samples keep the loops short
  o.num_frequencies = 8;
  o.keep_zero_mode = true;
  const int n = static_cast<int>(std::floor((o.tau_max - o.tau_min) / o.tau_step + 1e-9)) + 1;
  for (pr::SihksDerivative derivative :
       {pr::SihksDerivative::finite_difference, pr::SihksDerivative::second_difference}) {
    CAPTURE(pr::to_string(derivative));
    o.derivative = derivative;
    const Mat signature = pr::sihks(s, o);
    REQUIRE(signature.cols() == o.num_frequencies);
    for (Eigen::Index x : {Eigen::Index{0}, Eigen::Index{100}, Eigen::Index{517}}) {
      std::vector<double> series(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) {
        const double t = o.t0 * std::pow(o.alpha, o.tau_min + i * o.tau_step);
        double h = 0, num = 0;
        for (Eigen::Index k = 0; k < s.values.size(); ++k) {
          const double w = std::exp(-s.values(k) * t) * s.vectors(x, k) * s.vectors(x, k);
          h += w;
          num += s.values(k) * t * w;
        }
        series[static_cast<std::size_t>(i)] =
            derivative == pr::SihksDerivative::finite_difference ? std::log(h) : -std::log(o.alpha) * num / h;
      }
      const int m = n - 1;  // one sample fewer after the difference
      for (int f = 0; f < o.num_frequencies; ++f) {
        std::complex<double> sum = 0;
        for (int j = 0; j < m; ++j)
          sum += (series[static_cast<std::size_t>(j + 1)] - series[static_cast<std::size_t>(j)]) *
                 std::polar(1.0, -2.0 * std::numbers::pi * j * (f + 1) / m);
        CHECK(signature(x, f) == doctest::Approx(std::abs(sum)).epsilon(1e-8).scale(1e-12));
      }
    }
  }
  // The analytic default is untouched by the option's existence.
  o.derivative = pr::SihksDerivative::analytic;
  CHECK(relative_difference(naive_sihks_row(s, 5, o), pr::sihks(s, o).row(5).transpose()) < 1e-10);
}

TEST_CASE("heat weights under 1e-200 are dropped before the products, subnormals included") {
  CHECK(pr::drop_negligible_heat_weight(1.0) == 1.0);
  CHECK(pr::drop_negligible_heat_weight(1e-199) == 1e-199);
  CHECK(pr::drop_negligible_heat_weight(1e-201) == 0.0);
  CHECK(pr::drop_negligible_heat_weight(std::exp(-720.0)) == 0.0);  // subnormal: ~10x slower products
  CHECK(pr::drop_negligible_heat_weight(0.0) == 0.0);
}
