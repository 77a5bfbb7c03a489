#include "operators/factorization.h"

#include <dlfcn.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/errors.h"

namespace pr {

void limit_blas_threads() {
  ::setenv("OPENBLAS_NUM_THREADS", "1", 0);
  // Looked up at run time: the symbol exists only when the loaded BLAS is OpenBLAS
  // (Debian's libblas.so.3 alternative pulls libopenblas.so.0 into the global scope).
  using SetThreads = void (*)(int);
  if (void* symbol = ::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))
    reinterpret_cast<SetThreads>(symbol)(1);
}

std::string to_string(FactorizationKind kind) {
  switch (kind) {
    case FactorizationKind::cholmod_supernodal: return "cholmod_supernodal";
    case FactorizationKind::cholmod_ldlt: return "cholmod_ldlt";
    case FactorizationKind::umfpack_lu: return "umfpack_lu";
    case FactorizationKind::eigen_ldlt: return "eigen_ldlt";
  }
  return "unknown";
}

FactorizationKind factorization_from_string(const std::string& name) {
  for (const auto kind : {FactorizationKind::cholmod_supernodal, FactorizationKind::cholmod_ldlt,
                          FactorizationKind::umfpack_lu, FactorizationKind::eigen_ldlt})
    if (to_string(kind) == name) return kind;
  throw InvalidInputError("factorization '" + name +
                          "': unknown kind (expected cholmod_supernodal, cholmod_ldlt, umfpack_lu or eigen_ldlt)");
}

namespace {

using CholmodLLT = Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>;
using CholmodLDLT = Eigen::CholmodSimplicialLDLT<SparseMatrix, Eigen::Lower>;
using UmfpackLU = Eigen::UmfPackLU<SparseMatrix>;
using EigenLDLT = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

// AMD only (CHOLMOD's default may also try METIS, whose analysis costs more than it saves here,
// docs/design.md#toolchain-notes); failures are reported through our exceptions, so CHOLMOD stays quiet.
void configure_cholmod(cholmod_common& common) {
  common.nmethods = 1;
  common.method[0].ordering = CHOLMOD_AMD;
  common.postorder = 1;
  common.print = 0;
}

std::string reason(Eigen::ComputationInfo info, FactorizationKind kind) {
  if (info == Eigen::NumericalIssue) {
    if (kind == FactorizationKind::cholmod_supernodal) return "matrix is not positive definite";
    if (kind == FactorizationKind::umfpack_lu) return "matrix is singular";
    return "zero pivot (matrix is singular or needs pivoting)";
  }
  if (info == Eigen::InvalidInput) return "invalid input matrix";
  return "factorisation failed";
}

void check_symmetric(const SparseMatrix& A, FactorizationKind kind) {
  const SparseMatrix At = A.transpose();
  const SparseMatrix difference = A - At;
  double largest = 0.0, asymmetry = 0.0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) largest = std::max(largest, std::abs(it.value()));
  for (int k = 0; k < difference.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(difference, k); it; ++it)
      asymmetry = std::max(asymmetry, std::abs(it.value()));
  if (asymmetry > 1e-10 * largest)
    throw InvalidInputError(to_string(kind) + ": matrix is not symmetric (max |A - Aᵀ| = " +
                            std::to_string(asymmetry) + ")");
}

}  // namespace

struct SparseFactorization::Impl {
  int n = 0;
  // Exactly one is set; Eigen's CHOLMOD wrappers are neither copyable nor movable.
  std::unique_ptr<CholmodLLT> cholmod_llt;
  std::unique_ptr<CholmodLDLT> cholmod_ldlt;
  std::unique_ptr<UmfpackLU> umfpack;
  SparseMatrix umfpack_matrix;  // umfpack_di_solve reads A again, and Eigen's wrapper only points at it
  std::unique_ptr<EigenLDLT> eigen_ldlt;
};

SparseFactorization::SparseFactorization(const SparseMatrix& A, FactorizationKind kind)
    : impl_(std::make_unique<Impl>()), kind_(kind) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw InvalidInputError(to_string(kind) + ": matrix must be square and non-empty, got " +
                            std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
  if (kind != FactorizationKind::umfpack_lu) check_symmetric(A, kind);
  impl_->n = static_cast<int>(A.rows());
  Eigen::ComputationInfo info = Eigen::Success;
  switch (kind) {
    case FactorizationKind::cholmod_supernodal:
      impl_->cholmod_llt = std::make_unique<CholmodLLT>();
      configure_cholmod(impl_->cholmod_llt->cholmod());
      impl_->cholmod_llt->compute(A);
      info = impl_->cholmod_llt->info();
      break;
    case FactorizationKind::cholmod_ldlt:
      impl_->cholmod_ldlt = std::make_unique<CholmodLDLT>();
      configure_cholmod(impl_->cholmod_ldlt->cholmod());
      impl_->cholmod_ldlt->compute(A);
      info = impl_->cholmod_ldlt->info();
      break;
    case FactorizationKind::umfpack_lu: {
      impl_->umfpack = std::make_unique<UmfpackLU>();
      impl_->umfpack_matrix = A;
      impl_->umfpack_matrix.makeCompressed();
      impl_->umfpack->compute(impl_->umfpack_matrix);
      info = impl_->umfpack->info();
      break;
    }
    case FactorizationKind::eigen_ldlt:
      impl_->eigen_ldlt = std::make_unique<EigenLDLT>();
      impl_->eigen_ldlt->compute(A);
      info = impl_->eigen_ldlt->info();
      break;
  }
  if (info != Eigen::Success)
    throw NumericalError(to_string(kind) + ": " + reason(info, kind) + " (" + std::to_string(impl_->n) + "x" +
                         std::to_string(impl_->n) + ")");
}

SparseFactorization::~SparseFactorization() = default;
SparseFactorization::SparseFactorization(SparseFactorization&&) noexcept = default;
SparseFactorization& SparseFactorization::operator=(SparseFactorization&&) noexcept = default;

int SparseFactorization::rows() const { return impl_->n; }

Mat SparseFactorization::solve(const Mat& B) const {
  if (B.rows() != impl_->n)
    throw InvalidInputError(to_string(kind_) + ": right-hand side has " + std::to_string(B.rows()) +
                            " rows, matrix has " + std::to_string(impl_->n));
  Mat X;
  Eigen::ComputationInfo info = Eigen::Success;
  switch (kind_) {
    case FactorizationKind::cholmod_supernodal:
      X = impl_->cholmod_llt->solve(B);
      info = impl_->cholmod_llt->info();
      break;
    case FactorizationKind::cholmod_ldlt:
      X = impl_->cholmod_ldlt->solve(B);
      info = impl_->cholmod_ldlt->info();
      break;
    case FactorizationKind::umfpack_lu:
      X = impl_->umfpack->solve(B);
      info = impl_->umfpack->info();
      break;
    case FactorizationKind::eigen_ldlt:
      X = impl_->eigen_ldlt->solve(B);
      info = impl_->eigen_ldlt->info();
      break;
  }
  if (info != Eigen::Success || !X.allFinite())
    throw NumericalError(to_string(kind_) + ": solve produced non-finite values");
  return X;
}

}  // namespace pr
