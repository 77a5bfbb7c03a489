#pragma once
// Sparse direct factorisations behind one interface, so the two heat systems of docs/conventions.md#sign-of-l
// can each use the factorisation they need. Heavy solver headers stay in the .cpp (pimpl).
#include <memory>
#include <string>

#include "core/types.h"

namespace pr {

enum class FactorizationKind {
  cholmod_supernodal,  // LLᵀ, SPD only: the `as_written` system M + tL + εI
  cholmod_ldlt,        // simplicial LDLᵀ without pivoting: symmetric indefinite, no zero pivots
  umfpack_lu,          // LU with partial pivoting: robust for the indefinite `paper` system
  eigen_ldlt,          // Eigen::SimplicialLDLT (reference implementation for tests)
};

// Pins OpenBLAS (used by CHOLMOD's supernodal kernels) to one thread, so factorisations do not
// depend on the machine's core count; parallelism is across shapes instead (docs/design.md#toolchain-notes).
// Also sets OPENBLAS_NUM_THREADS=1 (unless already set) for BLAS libraries loaded later.
// Call once at start-up (the CLI does); a no-op when the BLAS is not OpenBLAS.
void limit_blas_threads();

std::string to_string(FactorizationKind kind);
FactorizationKind factorization_from_string(const std::string& name);  // throws InvalidInputError

class SparseFactorization {
 public:
  // Factorises A (square, symmetric for the LDLᵀ/LLᵀ kinds). Throws NumericalError on failure
  // (e.g. "cholmod_supernodal: matrix is not positive definite").
  SparseFactorization(const SparseMatrix& A, FactorizationKind kind);
  ~SparseFactorization();
  SparseFactorization(SparseFactorization&&) noexcept;
  SparseFactorization& operator=(SparseFactorization&&) noexcept;

  // Solves A X = B for a block of right-hand sides (one solve call for all columns).
  Mat solve(const Mat& B) const;
  FactorizationKind kind() const { return kind_; }
  int rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FactorizationKind kind_;
};

}  // namespace pr
