#pragma once
// Sparse direct factorisations behind one interface, so the two heat systems of docs/conventions.md#sign-of-l
// can each use the factorisation they need. Heavy solver headers stay in the .cpp (pimpl).
#include <memory>
#include <string>

#include "core/types.h"

struct cholmod_sparse_struct;  // CHOLMOD's cholmod_sparse (cholmod.h), complete where a view is used

namespace pr {

enum class FactorizationKind {
  cholmod_supernodal,  // LLᵀ, SPD only: the `as_written` system M + tL + εI
  cholmod_ldlt,        // simplicial LDLᵀ without pivoting: symmetric indefinite, no zero pivots
  umfpack_lu,          // LU with partial pivoting: robust for any nonsingular matrix
  eigen_ldlt,          // Eigen::SimplicialLDLT (reference implementation for tests)
  mumps_ldlt,          // MUMPS multifrontal LDLᵀ with threshold (1×1/2×2) pivoting: symmetric indefinite
};

// Pins OpenBLAS (used by CHOLMOD's supernodal kernels) to one thread, so factorisations do not
// depend on the machine's core count; parallelism is across shapes instead (docs/design.md#toolchain-notes).
// Also sets OPENBLAS_NUM_THREADS=1 (unless already set) for BLAS libraries loaded later.
// The CLI calls it at start-up; every supernodal factorisation calls it once more (idempotent),
// so library users and tests get single-threaded BLAS too. A no-op when the BLAS is not OpenBLAS.
void limit_blas_threads();

// A CHOLMOD view of the square matrix A (no copy) that reads its lower triangle only; valid while A
// lives. Callers include <cholmod.h> (and link CHOLMOD) to use it, as the CLI's bench bounds do.
cholmod_sparse_struct cholmod_lower_view(const SparseMatrix& A);

std::string to_string(FactorizationKind kind);
FactorizationKind factorization_from_string(const std::string& name);  // throws InvalidInputError

// The fill-reducing ordering and symbolic factorisation of one symmetric sparsity pattern (CHOLMOD:
// AMD, elimination tree, column counts and, for cholmod_supernodal, the supernodes), computed once
// and shared by the numeric factorisation of every matrix with that pattern — Eq. 1's M ± tL + εI
// at all scales of a shape. Immutable after construction: any number of threads may factorise from
// one analysis at the same time.
class SymbolicAnalysis {
 public:
  // kind: cholmod_supernodal, cholmod_ldlt or mumps_ldlt (the others have no separable analysis here).
  // Only the pattern of A is read (and its lower triangle only, A must be structurally symmetric).
  // mumps_ldlt: the analysis is MUMPS's AMD ordering, which every factorisation on it reuses
  // (ICNTL(7) = 1) in its own MUMPS instance; null_pivot_tolerance > 0 turns on MUMPS's null-pivot
  // detection (ICNTL(24)): a pivot row of ∞-norm ≤ null_pivot_tolerance · ‖A‖∞ counts as null.
  SymbolicAnalysis(const SparseMatrix& pattern, FactorizationKind kind, double null_pivot_tolerance = 0.0);
  ~SymbolicAnalysis();
  SymbolicAnalysis(SymbolicAnalysis&&) noexcept;
  SymbolicAnalysis& operator=(SymbolicAnalysis&&) noexcept;

  FactorizationKind kind() const { return kind_; }
  int rows() const;
  double factor_nonzeros() const;  // nnz(L) the analysis predicts (factor memory ≈ 8 bytes each)
  double factor_flops() const;     // floating-point operations of one numeric factorisation

 private:
  friend class SparseFactorization;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  FactorizationKind kind_;
};

class SparseFactorization {
 public:
  // Factorises A (square, symmetric for the LDLᵀ/LLᵀ kinds), analysing its pattern first. Throws
  // NumericalError on failure (e.g. "cholmod_supernodal: matrix is not positive definite").
  SparseFactorization(const SparseMatrix& A, FactorizationKind kind);
  // Numeric factorisation only, on a shared analysis: A must have exactly the analysed pattern
  // (same compressed column structure), else InvalidInputError. Kind = analysis.kind().
  SparseFactorization(const SymbolicAnalysis& analysis, const SparseMatrix& A);
  ~SparseFactorization();
  SparseFactorization(SparseFactorization&&) noexcept;
  SparseFactorization& operator=(SparseFactorization&&) noexcept;

  // Solves A X = B for a block of right-hand sides (one solve call for all columns). Reuses the
  // factor's workspace: do not call concurrently on one object (distinct objects are independent).
  Mat solve(const Mat& B) const;
  FactorizationKind kind() const { return kind_; }
  int rows() const;
  // The pivots D of an LDLᵀ factorisation (cholmod_ldlt, eigen_ldlt) in elimination order; empty
  // for the other kinds. Their signs give the inertia of A (Sylvester's law of inertia).
  Vec ldlt_pivots() const;
  // mumps_ldlt: the number of pivots MUMPS's null-pivot detection found (0 when it was off); −1 for
  // the other kinds.
  int null_pivots() const;
  // mumps_ldlt: the number of negative pivots (the inertia); −1 for the other kinds.
  int negative_pivots() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FactorizationKind kind_;
};

// Largest normwise backward error over the columns of X as solutions of A X = B, A symmetric (its
// columns are read as its rows; compressed storage): max_c ‖b_c − A x_c‖∞ / (‖A‖∞ ‖x_c‖∞ + ‖b_c‖∞)
// (Rigal–Gaches). A backward-stable solve gives a few units of round-off (≈1e-16); a factorisation
// spoilt by element growth gives much more. +∞ when X is not finite.
double symmetric_backward_error(const SparseMatrix& A, const Mat& X, const Mat& B);

}  // namespace pr
