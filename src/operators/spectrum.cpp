#include "operators/spectrum.h"

#include <Spectra/SymEigsShiftSolver.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/rng.h"
#include "operators/factorization.h"

namespace pr {
namespace {

constexpr int kDetectCount = 1;           // detection: is the deflated operator's top eigenvalue below?
constexpr int kProbeCount = 4;            // eigenpairs recovered per round once a miss is detected
constexpr double kProbeTolerance = 1e-6;  // detection only; a hit is re-solved at full tolerance

SparseMatrix shifted_matrix(const SparseMatrix& L, const Vec& mass, double sigma) {
  SparseMatrix diagonal(L.rows(), L.cols());
  diagonal.reserve(Eigen::VectorXi::Constant(L.cols(), 1));
  for (int i = 0; i < L.rows(); ++i) diagonal.insert(i, i) = -sigma * mass(i);
  SparseMatrix A = L + diagonal;
  A.makeCompressed();
  return A;
}

// Shift-invert operator of S = M^{-1/2} L M^{-1/2}:
// (S − σI)^{-1} x = M^{1/2} (L − σM)^{-1} M^{1/2} x, with L − σM factorised once (SPD for σ < 0).
// With a deflation basis Ψ (orthonormal columns) it applies P(S − σI)^{-1}P, P = I − ΨΨᵀ.
class ShiftInvertOp {
 public:
  using Scalar = double;  // required by Spectra

  ShiftInvertOp(const SparseFactorization& factor, const Vec& sqrt_mass, double sigma, const Mat* deflate)
      : factor_(factor), sqrt_mass_(sqrt_mass), sigma_(sigma), deflate_(deflate) {}

  Eigen::Index rows() const { return sqrt_mass_.size(); }
  Eigen::Index cols() const { return sqrt_mass_.size(); }

  // Spectra calls this once with the shift it was built with; the factorisation is for that σ only.
  void set_shift(double sigma) {
    if (sigma != sigma_) throw NumericalError("compute_spectrum: shift changed after factorisation");
  }

  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Vec> x(x_in, rows());
    Eigen::Map<Vec> y(y_out, rows());
    Mat rhs = x;
    if (deflate_) rhs -= *deflate_ * (deflate_->transpose() * rhs);
    rhs = sqrt_mass_.asDiagonal() * rhs;
    y = sqrt_mass_.cwiseProduct(factor_.solve(rhs).col(0));
    if (deflate_) y -= *deflate_ * (deflate_->transpose() * y);
  }

 private:
  const SparseFactorization& factor_;
  const Vec& sqrt_mass_;
  double sigma_;
  const Mat* deflate_;
};

struct LanczosResult {
  Vec values;  // λ of L φ = λ M φ, ascending
  Mat psi;     // Euclidean-orthonormal eigenvectors of S
};

LanczosResult run_lanczos(const ShiftInvertOp& op_template, int nev, int ncv, const SpectrumOptions& options,
                          std::uint64_t stream) {
  ShiftInvertOp op = op_template;
  Spectra::SymEigsShiftSolver<ShiftInvertOp> eigs(op, nev, ncv, options.shift);
  // Seeded start vector from our own generator (not Spectra's), so the run is pinned by pr::Rng.
  Rng rng = Rng(kDefaultSeed).split(stream);
  const auto n = op.rows();
  Vec start(n);
  for (Eigen::Index i = 0; i < n; ++i) start(i) = rng.uniform(-0.5, 0.5);
  eigs.init(start.data());
  // LargestMagn of 1/(λ − σ) = the λ nearest σ, i.e. the smallest for σ below the spectrum.
  const Eigen::Index converged = eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations,
                                              options.tolerance, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw NumericalError("compute_spectrum: Lanczos did not converge (" + std::to_string(converged) + " of " +
                         std::to_string(nev) + " eigenpairs after " + std::to_string(eigs.num_iterations()) +
                         " restarts, subspace " + std::to_string(ncv) + ")");
  return {eigs.eigenvalues(), eigs.eigenvectors()};
}

void check_inputs(const SparseMatrix& L, const Vec& mass, const SpectrumOptions& options, int ncv) {
  const auto n = L.rows();
  if (L.cols() != n || mass.size() != n)
    throw InvalidInputError("compute_spectrum: L is " + std::to_string(L.rows()) + "x" +
                            std::to_string(L.cols()) + " but the mass has " + std::to_string(mass.size()) +
                            " entries");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(mass(i) > 0.0) || !std::isfinite(mass(i)))
      throw InvalidInputError("compute_spectrum: mass of vertex " + std::to_string(i) + " is not positive (" +
                              std::to_string(mass(i)) + ")");
  if (options.count < 1 || options.count >= n)
    throw InvalidInputError("compute_spectrum: count " + std::to_string(options.count) + " must be in 1.." +
                            std::to_string(n - 1) + " for a mesh with " + std::to_string(n) + " vertices");
  if (ncv <= options.count || ncv > n)
    throw InvalidInputError("compute_spectrum: subspace " + std::to_string(ncv) + " must be in " +
                            std::to_string(options.count + 1) + ".." + std::to_string(n));
  if (!(options.tolerance > 0.0) || options.max_iterations < 1)
    throw InvalidInputError("compute_spectrum: tolerance must be > 0 and max_iterations >= 1");
}

}  // namespace

Spectrum compute_spectrum(const SparseMatrix& L, const Vec& mass, const SpectrumOptions& options) {
  const int n = static_cast<int>(L.rows());
  const int ncv = options.subspace > 0 ? options.subspace : std::min(n, std::max(2 * options.count + 1, 20));
  check_inputs(L, mass, options, ncv);

  // Simplicial LDLᵀ: on these machines it factorises 2–3× faster than supernodal LLᵀ and its
  // single-vector solves (all Lanczos needs) are 2–3× faster too, up to at least 26k vertices.
  const SparseFactorization factor(shifted_matrix(L, mass, options.shift), FactorizationKind::cholmod_ldlt);
  const Vec sqrt_mass = mass.cwiseSqrt();
  LanczosResult found =
      run_lanczos(ShiftInvertOp(factor, sqrt_mass, options.shift, nullptr), options.count, ncv, options, 0);

  // Krylov methods see one vector per exactly repeated eigenvalue (symmetric meshes: spheres, tori),
  // so a copy can be missing from a "converged" run. Verify on the deflated operator: any
  // eigenvalue it still has below the largest found one was missed; add it and re-check.
  // Detection seeks one eigenpair at a loose tolerance; only a hit pays for a full-tolerance probe,
  // so the added vectors are as accurate as the others.
  const int probe = options.verify_complete ? std::min(kProbeCount, n - options.count - 1) : 0;
  const int detect = std::min(kDetectCount, probe);
  SpectrumOptions probe_options = options;
  probe_options.tolerance = std::max(options.tolerance, kProbeTolerance);
  for (int round = 1; probe >= 1; ++round) {
    // Each round lowers at least one found eigenvalue; `count` rounds is a generous cap.
    if (round > options.count)
      throw NumericalError("compute_spectrum: deflation check did not settle after " +
                           std::to_string(options.count) + " rounds");
    const int probe_ncv = std::min(n, std::max(2 * probe + 1, 20));
    const Mat deflate = found.psi;
    const ShiftInvertOp deflated(factor, sqrt_mass, options.shift, &deflate);
    const double largest = found.values.maxCoeff();
    const double slack = 1e-9 * std::max(std::abs(largest), 1.0);
    auto missed_in = [&](const LanczosResult& result) {
      std::vector<int> missed;
      for (int k = 0; k < result.values.size(); ++k)
        if (result.values(k) < largest - slack) missed.push_back(k);
      return missed;
    };
    const LanczosResult detected =
        run_lanczos(deflated, detect, probe_ncv, probe_options, static_cast<std::uint64_t>(round));
    if (missed_in(detected).empty()) break;
    const LanczosResult extra =
        run_lanczos(deflated, probe, probe_ncv, options, static_cast<std::uint64_t>(round));
    const std::vector<int> missed = missed_in(extra);
    if (missed.empty()) break;
    // Rayleigh–Ritz of S on span(found ∪ missed) gives orthonormal vectors and sorted values.
    Mat basis(n, found.psi.cols() + static_cast<Eigen::Index>(missed.size()));
    basis << found.psi, extra.psi(Eigen::all, missed);
    const Eigen::HouseholderQR<Mat> qr(basis);
    const Mat Q = qr.householderQ() * Mat::Identity(n, basis.cols());
    const Vec inv_sqrt_mass = sqrt_mass.cwiseInverse();
    const Mat SQ = inv_sqrt_mass.asDiagonal() * (L * (inv_sqrt_mass.asDiagonal() * Q));
    const Mat H = 0.5 * (Q.transpose() * SQ + SQ.transpose() * Q);
    const Eigen::SelfAdjointEigenSolver<Mat> ritz(H);
    found.values = ritz.eigenvalues().head(options.count);
    found.psi = Q * ritz.eigenvectors().leftCols(options.count);
  }
  const Vec& values = found.values;
  const Mat& psi = found.psi;
  std::vector<int> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return values(a) < values(b); });

  const Vec inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
  Spectrum spectrum;
  spectrum.values.resize(options.count);
  spectrum.vectors.resize(n, options.count);
  for (int k = 0; k < options.count; ++k) {
    const int source = order[static_cast<std::size_t>(k)];
    spectrum.values(k) = values(source);
    // φ = M^{-1/2} ψ turns Euclidean-orthonormal ψ into M-orthonormal φ.
    Vec phi = inv_sqrt_mass.cwiseProduct(psi.col(source));
    int largest = 0;  // strict '>' keeps the lowest index on ties
    for (int i = 1; i < n; ++i)
      if (std::abs(phi(i)) > std::abs(phi(largest))) largest = i;
    if (phi(largest) < 0) phi = -phi;
    spectrum.vectors.col(k) = phi;
  }
  return spectrum;
}

}  // namespace pr
