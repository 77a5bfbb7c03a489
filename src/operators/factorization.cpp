#include "operators/factorization.h"

#include <cholmod.h>
#include <dlfcn.h>
#include <dmumps_c.h>

#include <amd.h>

#include <Eigen/SparseCholesky>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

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
    case FactorizationKind::cholmod_supernodal:
      return "cholmod_supernodal";
    case FactorizationKind::cholmod_ldlt:
      return "cholmod_ldlt";
    case FactorizationKind::umfpack_lu:
      return "umfpack_lu";
    case FactorizationKind::eigen_ldlt:
      return "eigen_ldlt";
    case FactorizationKind::mumps_ldlt:
      return "mumps_ldlt";
  }
  return "unknown";
}

FactorizationKind factorization_from_string(const std::string& name) {
  for (const auto kind :
       {FactorizationKind::cholmod_supernodal, FactorizationKind::cholmod_ldlt, FactorizationKind::umfpack_lu,
        FactorizationKind::eigen_ldlt, FactorizationKind::mumps_ldlt})
    if (to_string(kind) == name) return kind;
  throw InvalidInputError(
      "factorization '" + name +
      "': unknown kind (expected cholmod_supernodal, cholmod_ldlt, umfpack_lu, eigen_ldlt or mumps_ldlt)");
}

cholmod_sparse cholmod_lower_view(const SparseMatrix& A) {
  cholmod_sparse view;
  std::memset(&view, 0, sizeof view);
  view.nrow = static_cast<std::size_t>(A.rows());
  view.ncol = static_cast<std::size_t>(A.cols());
  view.nzmax = static_cast<std::size_t>(A.nonZeros());
  view.p = const_cast<int*>(A.outerIndexPtr());
  view.i = const_cast<int*>(A.innerIndexPtr());
  view.x = const_cast<double*>(A.valuePtr());
  view.stype = -1;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

namespace {

using UmfpackLU = Eigen::UmfPackLU<SparseMatrix>;
using EigenLDLT = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

// CHOLMOD's supernodal factorisation opens OpenMP regions of a fixed four threads
// (CHOLMOD_OMP_NUM_THREADS), three extra threads per calling thread: inside our own parallel
// regions they oversubscribe the cores. The ICV is per thread, so this runs before each factorisation.
void serialize_openmp_on_this_thread() {
  using SetLevels = void (*)(int);
  static const auto set_levels =
      reinterpret_cast<SetLevels>(::dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
  if (set_levels != nullptr) set_levels(0);  // no active level: every parallel region runs on one thread
}

bool is_cholmod(FactorizationKind kind) {
  return kind == FactorizationKind::cholmod_supernodal || kind == FactorizationKind::cholmod_ldlt;
}

// AMD only (CHOLMOD's default may also try METIS, whose analysis costs more than it saves here,
// docs/design.md#toolchain-notes); supernodal LLᵀ or simplicial LDLᵀ as the kind says, kept in
// that form; failures are reported through our exceptions, so CHOLMOD stays quiet.
void start_cholmod(cholmod_common& common, FactorizationKind kind) {
  cholmod_start(&common);
  common.nmethods = 1;
  common.method[0].ordering = CHOLMOD_AMD;
  common.postorder = 1;
  common.print = 0;
  common.supernodal = kind == FactorizationKind::cholmod_supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  common.final_asis = 1;
  common.final_ll = 0;  // simplicial: LDLᵀ (supernodal is always LLᵀ in CHOLMOD)
}

cholmod_dense dense_view(const Mat& B) {
  cholmod_dense view;
  std::memset(&view, 0, sizeof view);
  view.nrow = static_cast<std::size_t>(B.rows());
  view.ncol = static_cast<std::size_t>(B.cols());
  view.nzmax = view.nrow * view.ncol;
  view.d = view.nrow;
  view.x = const_cast<double*>(B.data());  // cholmod_solve2 only reads B
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  return view;
}

void check_square(const SparseMatrix& A, FactorizationKind kind) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw InvalidInputError(to_string(kind) + ": matrix must be square and non-empty, got " +
                            std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
  if (!A.isCompressed())
    throw InvalidInputError(to_string(kind) + ": matrix must be in compressed storage (call makeCompressed)");
}

// |A − Aᵀ| ≤ 1e-10 max|A| entrywise, by looking up each entry's mirror in its (sorted) column:
// no transposed copy, O(nnz log degree). A must be compressed.
void check_symmetric(const SparseMatrix& A, FactorizationKind kind) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  double largest = 0.0, asymmetry = 0.0;
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) largest = std::max(largest, std::abs(values[k]));
  for (int j = 0; j < A.outerSize(); ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      if (i == j) continue;  // both entries of a pair are looked up: either may be missing
      const int* begin = inner + outer[i];
      const int* end = inner + outer[i + 1];
      const int* mirror = std::lower_bound(begin, end, j);
      const double transposed = mirror != end && *mirror == j ? values[mirror - inner] : 0.0;
      asymmetry = std::max(asymmetry, std::abs(values[k] - transposed));
    }
  if (asymmetry > 1e-10 * largest)
    throw InvalidInputError(to_string(kind) +
                            ": matrix is not symmetric (max |A - Aᵀ| = " + std::to_string(asymmetry) + ")");
}

// For each stored entry k = (i, j) of a sorted compressed matrix, the position of (j, i), or −1:
// one merge pass over the columns, O(nnz).
std::vector<int> mirror_positions(const SparseMatrix& A) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  std::vector<int> cursor(outer, outer + A.outerSize());
  std::vector<int> mirror(static_cast<std::size_t>(A.nonZeros()), -1);
  for (int j = 0; j < A.outerSize(); ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      int& at = cursor[static_cast<std::size_t>(i)];
      while (at < outer[i + 1] && inner[at] < j) ++at;  // rows of column i arrive in ascending j
      if (at < outer[i + 1] && inner[at] == j) mirror[static_cast<std::size_t>(k)] = at;
    }
  return mirror;
}

// The same test as check_symmetric on a matrix of an analysed pattern, in one linear pass.
void check_symmetric_values(const SparseMatrix& A, const std::vector<int>& mirror, FactorizationKind kind) {
  const double* values = A.valuePtr();
  double largest = 0.0, asymmetry = 0.0;
  for (std::size_t k = 0; k < mirror.size(); ++k) {
    largest = std::max(largest, std::abs(values[k]));
    const double transposed = mirror[k] >= 0 ? values[mirror[k]] : 0.0;
    asymmetry = std::max(asymmetry, std::abs(values[k] - transposed));
  }
  if (asymmetry > 1e-10 * largest)
    throw InvalidInputError(to_string(kind) +
                            ": matrix is not symmetric (max |A - Aᵀ| = " + std::to_string(asymmetry) + ")");
}

std::string size_text(int n) { return std::to_string(n) + "x" + std::to_string(n); }

// MUMPS keeps its working state in Fortran module variables (no thread-local storage), so distinct
// instances may not run at the same time: every dmumps_c call of the process holds this lock.
std::mutex& mumps_mutex() {
  static std::mutex mutex;
  return mutex;
}

// MUMPS's control arrays are 1-based in its documentation: ICNTL(i) is icntl[i - 1].
int& icntl(DMUMPS_STRUC_C& id, int i) { return id.icntl[i - 1]; }
int infog(const DMUMPS_STRUC_C& id, int i) { return id.infog[i - 1]; }

// One MUMPS instance: sequential (the fake-MPI libmumps-seq), symmetric general (SYM = 2: LDLᵀ
// with threshold 1×1/2×2 pivoting), silent, assembled centralised input, in core, no scaling (the
// FE matrices are well scaled and the check below does not need it) and no compression of the
// ordering, so a factorisation depends only on the matrix and the ordering.
struct MumpsInstance {
  DMUMPS_STRUC_C id;
  bool active = false;

  MumpsInstance() {
    std::memset(&id, 0, sizeof id);
    id.comm_fortran = -987654;  // USE_COMM_WORLD: ignored by the sequential library
    id.par = 1;
    id.sym = 2;
    call(-1);
    if (error() < 0)
      throw NumericalError("mumps_ldlt: initialisation failed (INFO(1) = " + std::to_string(error()) + ")");
    active = true;
    for (const int stream : {1, 2, 3}) icntl(id, stream) = -1;  // errors, diagnostics, global info
    icntl(id, 4) = 0;
    icntl(id, 8) = 0;    // no scaling
    icntl(id, 12) = 1;   // usual ordering of the full pattern (no 2×2 compression)
    icntl(id, 14) = 50;  // workspace margin for delayed pivots (%), doubled on a workspace error
    icntl(id, 22) = 0;   // in core
    icntl(id, 35) = 0;   // full rank (no block low-rank)
  }
  MumpsInstance(const MumpsInstance&) = delete;
  MumpsInstance& operator=(const MumpsInstance&) = delete;
  ~MumpsInstance() {
    if (active) call(-2);
  }

  void call(int job) {
    const std::lock_guard<std::mutex> lock(mumps_mutex());
    id.job = job;
    dmumps_c(&id);
  }
  int error() const { return id.info[0]; }  // INFO(1): < 0 on failure
};

bool mumps_out_of_workspace(int info) {
  return info == -8 || info == -9 || info == -14 || info == -15 || info == -17 || info == -20;
}

std::string mumps_error_text(int info, int info2) {
  std::string text = "MUMPS INFO(1) = " + std::to_string(info) + ", INFO(2) = " + std::to_string(info2);
  if (info == -10) text += ": numerically singular matrix";
  if (info == -13) text += ": out of memory";
  return text;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// SymbolicAnalysis

struct SymbolicAnalysis::Impl {
  mutable cholmod_common common;  // owns `symbolic`; only cholmod_free_factor touches it later
  bool cholmod_started = false;
  cholmod_factor* symbolic = nullptr;
  int n = 0;
  std::vector<int> outer, inner;  // the analysed pattern, to check the matrices factorised on it
  std::vector<int> mirror;        // mirror_positions of the pattern, for the symmetry check
  double nonzeros = 0, flops = 0;
  // mumps_ldlt: the lower triangle as 1-based coordinates, where each entry sits in A's value
  // array, the ordering MUMPS chose, and the null-pivot tolerance.
  std::vector<int> mumps_rows, mumps_cols, mumps_positions, mumps_ordering;
  double null_pivot_tolerance = 0.0;
  // Analysed MUMPS instances not holding a live factor: a factorisation takes one (or analyses a
  // new one) and gives it back when it ends, so a shape analysed once per concurrent factorisation
  // (once at one thread). Every instance is analysed alike (the same given ordering).
  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<MumpsInstance>> pool;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (!cholmod_started) return;
    cholmod_free_factor(&symbolic, &common);
    cholmod_finish(&common);
  }

  // The lower-triangle coordinates of the pattern, column by column.
  void gather_lower_triangle() {
    for (int j = 0; j < n; ++j)
      for (int k = outer[static_cast<std::size_t>(j)]; k < outer[static_cast<std::size_t>(j) + 1]; ++k) {
        const int i = inner[static_cast<std::size_t>(k)];
        if (i < j) continue;
        mumps_rows.push_back(i + 1);
        mumps_cols.push_back(j + 1);
        mumps_positions.push_back(k);
      }
  }

  // Points `mumps` at the pattern (and the ordering, once known) and `values` (the lower
  // triangle's values, one per coordinate) for an analysis or factorisation call.
  void describe(MumpsInstance& mumps, double* values) const {
    mumps.id.n = n;
    mumps.id.nnz = static_cast<MUMPS_INT8>(mumps_rows.size());
    mumps.id.irn = const_cast<int*>(mumps_rows.data());
    mumps.id.jcn = const_cast<int*>(mumps_cols.data());
    mumps.id.a = values;
    icntl(mumps.id, 7) = 1;  // the given ordering
    mumps.id.perm_in = const_cast<int*>(mumps_ordering.data());
    if (null_pivot_tolerance > 0.0) {
      icntl(mumps.id, 24) = 1;
      mumps.id.cntl[2] = null_pivot_tolerance;  // CNTL(3) > 0: relative to ‖A‖∞
    }
  }

  // A new MUMPS instance analysed on the pattern and ordering.
  std::unique_ptr<MumpsInstance> analysed_instance() const {
    auto mumps = std::make_unique<MumpsInstance>();
    std::vector<double> values(mumps_rows.size(), 0.0);  // the analysis reads the pattern only
    describe(*mumps, values.data());
    mumps->call(1);
    mumps->id.a = nullptr;
    if (mumps->error() < 0)
      throw NumericalError("mumps_ldlt: analysis failed (" +
                           mumps_error_text(mumps->error(), mumps->id.info[1]) + ", " + size_text(n) + ")");
    return mumps;
  }

  std::unique_ptr<MumpsInstance> take_instance() const {
    {
      const std::lock_guard<std::mutex> lock(pool_mutex);
      if (!pool.empty()) {
        std::unique_ptr<MumpsInstance> mumps = std::move(pool.back());
        pool.pop_back();
        return mumps;
      }
    }
    return analysed_instance();
  }

  void give_back(std::unique_ptr<MumpsInstance> mumps) const {
    const std::lock_guard<std::mutex> lock(pool_mutex);
    pool.push_back(std::move(mumps));
  }
};

SymbolicAnalysis::SymbolicAnalysis(const SparseMatrix& pattern, FactorizationKind kind,
                                   double null_pivot_tolerance)
    : kind_(kind) {
  if (!is_cholmod(kind) && kind != FactorizationKind::mumps_ldlt)
    throw InvalidInputError(
        "SymbolicAnalysis: " + to_string(kind) +
        " has no shared analysis (expected cholmod_supernodal, cholmod_ldlt or mumps_ldlt)");
  check_square(pattern, kind);
  auto impl = std::make_shared<Impl>();
  if (kind == FactorizationKind::mumps_ldlt) {
    impl->n = static_cast<int>(pattern.rows());
    impl->outer.assign(pattern.outerIndexPtr(), pattern.outerIndexPtr() + pattern.outerSize() + 1);
    impl->inner.assign(pattern.innerIndexPtr(), pattern.innerIndexPtr() + pattern.nonZeros());
    impl->mirror = mirror_positions(pattern);
    impl->null_pivot_tolerance = null_pivot_tolerance;
    impl->gather_lower_triangle();
    // SuiteSparse AMD on the full pattern (as CHOLMOD's analysis), given to every MUMPS instance
    // as its ordering: all instances of a shape then analyse alike, whichever thread runs them.
    std::vector<int> elimination(static_cast<std::size_t>(impl->n));
    if (amd_order(impl->n, impl->outer.data(), impl->inner.data(), elimination.data(), nullptr, nullptr) <
        AMD_OK)
      throw NumericalError("mumps_ldlt: AMD ordering failed (" + size_text(impl->n) + ")");
    impl->mumps_ordering.resize(elimination.size());
    for (int k = 0; k < impl->n; ++k)  // MUMPS wants each variable's 1-based position in the order
      impl->mumps_ordering[static_cast<std::size_t>(elimination[static_cast<std::size_t>(k)])] = k + 1;
    std::unique_ptr<MumpsInstance> mumps = impl->analysed_instance();
    // INFOG(20): estimated factor entries (negative: millions); RINFOG(1): estimated flops.
    const int entries = infog(mumps->id, 20);
    impl->nonzeros = entries >= 0 ? entries : -1e6 * entries;
    impl->flops = mumps->id.rinfog[0];
    impl->give_back(std::move(mumps));
    impl_ = std::move(impl);
    return;
  }
  start_cholmod(impl->common, kind);
  impl->cholmod_started = true;
  impl->n = static_cast<int>(pattern.rows());
  impl->outer.assign(pattern.outerIndexPtr(), pattern.outerIndexPtr() + pattern.outerSize() + 1);
  impl->inner.assign(pattern.innerIndexPtr(), pattern.innerIndexPtr() + pattern.nonZeros());
  impl->mirror = mirror_positions(pattern);
  cholmod_sparse view = cholmod_lower_view(pattern);
  impl->symbolic = cholmod_analyze(&view, &impl->common);
  if (impl->symbolic == nullptr || impl->common.status < CHOLMOD_OK)
    throw NumericalError(to_string(kind) + ": symbolic analysis failed (CHOLMOD status " +
                         std::to_string(impl->common.status) + ", " + size_text(impl->n) + ")");
  impl->nonzeros = impl->common.lnz;
  impl->flops = impl->common.fl;
  impl_ = std::move(impl);
}

SymbolicAnalysis::~SymbolicAnalysis() = default;
SymbolicAnalysis::SymbolicAnalysis(SymbolicAnalysis&&) noexcept = default;
SymbolicAnalysis& SymbolicAnalysis::operator=(SymbolicAnalysis&&) noexcept = default;
int SymbolicAnalysis::rows() const { return impl_->n; }
double SymbolicAnalysis::factor_nonzeros() const { return impl_->nonzeros; }
double SymbolicAnalysis::factor_flops() const { return impl_->flops; }

// ---------------------------------------------------------------------------------------------
// SparseFactorization

struct SparseFactorization::Impl {
  int n = 0;
  // CHOLMOD kinds: one workspace per factor, so factors on one analysis work concurrently.
  cholmod_common common;
  bool cholmod_started = false;
  cholmod_factor* factor = nullptr;
  cholmod_dense* work_y = nullptr;  // cholmod_solve2's reusable workspace

  cholmod_dense* work_e = nullptr;
  // The other kinds.
  std::unique_ptr<UmfpackLU> umfpack;
  SparseMatrix umfpack_matrix;  // umfpack_di_solve reads A again, and Eigen's wrapper only points at it
  std::unique_ptr<EigenLDLT> eigen_ldlt;
  std::unique_ptr<MumpsInstance> mumps;  // holds the factor between factorisation and solves
  std::shared_ptr<const SymbolicAnalysis::Impl> mumps_home;  // whose pool `mumps` returns to

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (mumps && mumps->error() >= 0) mumps_home->give_back(std::move(mumps));
    if (!cholmod_started) return;
    cholmod_free_dense(&work_y, &common);
    cholmod_free_dense(&work_e, &common);
    cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }

  // Numeric factorisation of A on a copy of the analysed symbolic factor.
  void factorize_cholmod(const SymbolicAnalysis::Impl& analysis, const SparseMatrix& A,
                         FactorizationKind kind) {
    if (kind == FactorizationKind::cholmod_supernodal) {
      static std::once_flag blas_once;
      std::call_once(blas_once, limit_blas_threads);  // supernodal kernels call BLAS: one thread each
      serialize_openmp_on_this_thread();
    }
    start_cholmod(common, kind);
    cholmod_started = true;
    factor = cholmod_copy_factor(analysis.symbolic, &common);
    if (factor == nullptr) throw NumericalError(to_string(kind) + ": out of memory copying the analysis");
    cholmod_sparse view = cholmod_lower_view(A);
    cholmod_factorize(&view, factor, &common);
    if (common.status == CHOLMOD_NOT_POSDEF || factor->minor < factor->n) {
      throw NumericalError(to_string(kind) + ": " +
                           (kind == FactorizationKind::cholmod_supernodal
                                ? std::string("matrix is not positive definite")
                                : std::string("zero pivot (matrix is singular or needs pivoting)")) +
                           " at column " + std::to_string(factor->minor) + " (" + size_text(n) + ")");
    }
    if (common.status < CHOLMOD_OK)
      throw NumericalError(to_string(kind) + ": factorisation failed (CHOLMOD status " +
                           std::to_string(common.status) + ", " + size_text(n) + ")");
  }

  // MUMPS: an analysed instance of the shape's pool, factorised; the workspace margin doubles while
  // MUMPS reports it too small.
  void factorize_mumps(const std::shared_ptr<const SymbolicAnalysis::Impl>& home, const SparseMatrix& A) {
    const SymbolicAnalysis::Impl& analysis = *home;
    static std::once_flag blas_once;
    // Frontal kernels call BLAS: one thread, as CHOLMOD's (MUMPS-seq itself is built without OpenMP).
    std::call_once(blas_once, limit_blas_threads);
    std::vector<double> values(analysis.mumps_positions.size());
    for (std::size_t p = 0; p < values.size(); ++p) values[p] = A.valuePtr()[analysis.mumps_positions[p]];
    mumps = analysis.take_instance();
    mumps_home = home;
    analysis.describe(*mumps, values.data());
    for (int attempt = 0; attempt < 4; ++attempt) {
      mumps->call(2);
      if (!mumps_out_of_workspace(mumps->error())) break;
      icntl(mumps->id, 14) *= 2;
    }
    if (mumps->error() < 0)
      throw NumericalError("mumps_ldlt: factorisation failed (" +
                           mumps_error_text(mumps->error(), mumps->id.info[1]) + ", " + size_text(n) + ")");
    mumps->id.a = nullptr;  // `values` goes out of scope: the solves do not read A
  }
};

SparseFactorization::SparseFactorization(const SparseMatrix& matrix, FactorizationKind kind)
    : impl_(std::make_unique<Impl>()), kind_(kind) {
  if (matrix.rows() != matrix.cols() || matrix.rows() == 0)
    throw InvalidInputError(to_string(kind) + ": matrix must be square and non-empty, got " +
                            std::to_string(matrix.rows()) + "x" + std::to_string(matrix.cols()));
  // CHOLMOD, UMFPACK and the symmetry check read the compressed arrays directly.
  SparseMatrix compressed;
  if (!matrix.isCompressed()) {
    compressed = matrix;
    compressed.makeCompressed();
  }
  const SparseMatrix& A = matrix.isCompressed() ? matrix : compressed;
  if (kind != FactorizationKind::umfpack_lu) check_symmetric(A, kind);
  impl_->n = static_cast<int>(A.rows());
  switch (kind) {
    case FactorizationKind::cholmod_supernodal:
    case FactorizationKind::cholmod_ldlt: {
      const SymbolicAnalysis analysis(A, kind);
      impl_->factorize_cholmod(*analysis.impl_, A, kind);
      break;
    }
    case FactorizationKind::umfpack_lu:
      impl_->umfpack = std::make_unique<UmfpackLU>();
      impl_->umfpack_matrix = A;
      impl_->umfpack->compute(impl_->umfpack_matrix);
      if (impl_->umfpack->info() != Eigen::Success)
        throw NumericalError("umfpack_lu: matrix is singular (" + size_text(impl_->n) + ")");
      break;
    case FactorizationKind::eigen_ldlt:
      impl_->eigen_ldlt = std::make_unique<EigenLDLT>();
      impl_->eigen_ldlt->compute(A);
      if (impl_->eigen_ldlt->info() != Eigen::Success)
        throw NumericalError("eigen_ldlt: zero pivot (matrix is singular or needs pivoting) (" +
                             size_text(impl_->n) + ")");
      break;
    case FactorizationKind::mumps_ldlt: {
      const SymbolicAnalysis analysis(A, kind);
      impl_->factorize_mumps(analysis.impl_, A);
      break;
    }
  }
}

SparseFactorization::SparseFactorization(const SymbolicAnalysis& analysis, const SparseMatrix& A)
    : impl_(std::make_unique<Impl>()), kind_(analysis.kind()) {
  const SymbolicAnalysis::Impl& symbolic = *analysis.impl_;
  check_square(A, kind_);
  if (A.rows() != symbolic.n || A.nonZeros() != static_cast<Eigen::Index>(symbolic.inner.size()) ||
      !std::equal(symbolic.outer.begin(), symbolic.outer.end(), A.outerIndexPtr()) ||
      !std::equal(symbolic.inner.begin(), symbolic.inner.end(), A.innerIndexPtr()))
    throw InvalidInputError(to_string(kind_) + ": matrix does not have the analysed sparsity pattern");
  check_symmetric_values(A, symbolic.mirror, kind_);
  impl_->n = symbolic.n;
  if (kind_ == FactorizationKind::mumps_ldlt)
    impl_->factorize_mumps(analysis.impl_, A);
  else
    impl_->factorize_cholmod(symbolic, A, kind_);
}

SparseFactorization::~SparseFactorization() = default;
SparseFactorization::SparseFactorization(SparseFactorization&&) noexcept = default;
SparseFactorization& SparseFactorization::operator=(SparseFactorization&&) noexcept = default;

int SparseFactorization::rows() const { return impl_->n; }

Mat SparseFactorization::solve(const Mat& B) const {
  if (B.rows() != impl_->n)
    throw InvalidInputError(to_string(kind_) + ": right-hand side has " + std::to_string(B.rows()) +
                            " rows, matrix has " + std::to_string(impl_->n));
  if (B.cols() == 0) return Mat(B.rows(), 0);
  Mat X;
  bool ok = true;
  switch (kind_) {
    case FactorizationKind::cholmod_supernodal:
    case FactorizationKind::cholmod_ldlt: {
      // cholmod_solve2 reuses an X of exactly the solution's shape (cholmod_ensure_dense: n rows,
      // leading dimension n, B's columns, real) instead of allocating one: hand it ours.
      X.resize(B.rows(), B.cols());
      cholmod_dense rhs = dense_view(B), into = dense_view(X);
      cholmod_dense* solution = &into;
      ok = cholmod_solve2(CHOLMOD_A, impl_->factor, &rhs, nullptr, &solution, nullptr, &impl_->work_y,
                          &impl_->work_e, &impl_->common) != 0 &&
           solution == &into;
      break;
    }
    case FactorizationKind::umfpack_lu:
      X = impl_->umfpack->solve(B);
      ok = impl_->umfpack->info() == Eigen::Success;
      break;
    case FactorizationKind::eigen_ldlt:
      X = impl_->eigen_ldlt->solve(B);
      ok = impl_->eigen_ldlt->info() == Eigen::Success;
      break;
    case FactorizationKind::mumps_ldlt: {
      X = B;  // MUMPS overwrites the right-hand sides with the solutions
      DMUMPS_STRUC_C& id = impl_->mumps->id;
      id.rhs = X.data();
      id.nrhs = static_cast<int>(X.cols());
      id.lrhs = static_cast<int>(X.rows());
      impl_->mumps->call(3);
      id.rhs = nullptr;
      ok = impl_->mumps->error() >= 0;
      break;
    }
  }
  if (!ok || !X.allFinite()) throw NumericalError(to_string(kind_) + ": solve produced non-finite values");
  return X;
}

Vec SparseFactorization::ldlt_pivots() const {
  if (kind_ == FactorizationKind::eigen_ldlt) return impl_->eigen_ldlt->vectorD();
  if (kind_ != FactorizationKind::cholmod_ldlt) return Vec();
  // Simplicial LDLᵀ: D(j) is the first (diagonal) entry of column j of the factor.
  const cholmod_factor& f = *impl_->factor;
  const int* column_start = static_cast<const int*>(f.p);
  const double* values = static_cast<const double*>(f.x);
  Vec pivots(impl_->n);
  for (int j = 0; j < impl_->n; ++j) pivots(j) = values[column_start[j]];
  return pivots;
}

int SparseFactorization::null_pivots() const {
  return kind_ == FactorizationKind::mumps_ldlt ? infog(impl_->mumps->id, 28) : -1;
}

int SparseFactorization::negative_pivots() const {
  return kind_ == FactorizationKind::mumps_ldlt ? infog(impl_->mumps->id, 12) : -1;
}

double symmetric_backward_error(const SparseMatrix& A, const Mat& X, const Mat& B) {
  if (A.rows() != A.cols() || A.rows() != B.rows() || A.cols() != X.rows() || X.cols() != B.cols() ||
      !A.isCompressed())
    throw InvalidInputError("symmetric_backward_error: A is " + std::to_string(A.rows()) + "x" +
                            std::to_string(A.cols()) + (A.isCompressed() ? "" : " (not compressed)") +
                            ", X " + std::to_string(X.rows()) + "x" + std::to_string(X.cols()) + ", B " +
                            std::to_string(B.rows()) + "x" + std::to_string(B.cols()));
  if (!X.allFinite()) return std::numeric_limits<double>::infinity();
  // ‖A‖∞ is the largest column sum of |A| (A symmetric).
  double norm_A = 0.0;
  for (int j = 0; j < A.outerSize(); ++j) {
    double sum = 0.0;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) sum += std::abs(it.value());
    norm_A = std::max(norm_A, sum);
  }
  // Residual maxima max_i |(B − A X)_ic|, eight columns per pass over A: row j of A is its column j
  // (A symmetric), and with the eight columns of X copied row-major each nonzero a_ji reads one
  // contiguous row X_i of 64 bytes.
  using Row = Eigen::Matrix<double, 1, 8>;
  Eigen::Matrix<double, Eigen::Dynamic, 8, Eigen::RowMajor> x_rows(X.rows(), 8);
  Vec residual_max(X.cols());
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  for (Eigen::Index c0 = 0; c0 < X.cols(); c0 += 8) {
    const Eigen::Index width = std::min<Eigen::Index>(8, X.cols() - c0);
    if (width < 8) x_rows.rightCols(8 - width).setZero();
    x_rows.leftCols(width) = X.middleCols(c0, width);
    Row largest = Row::Zero();
    for (int j = 0; j < A.outerSize(); ++j) {
      Row sum = Row::Zero();
      for (Eigen::Index w = 0; w < width; ++w) sum(w) = -B(j, c0 + w);
      for (int p = outer[j]; p < outer[j + 1]; ++p) sum.noalias() += values[p] * x_rows.row(inner[p]);
      largest = largest.cwiseMax(sum.cwiseAbs());
    }
    residual_max.segment(c0, width) = largest.head(width).transpose();
  }
  double worst = 0.0;
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    const double r = residual_max(c);
    if (r == 0.0) continue;
    const double error = r / (norm_A * X.col(c).cwiseAbs().maxCoeff() + B.col(c).cwiseAbs().maxCoeff());
    if (!std::isfinite(error)) return std::numeric_limits<double>::infinity();  // NaN/Inf in B
    worst = std::max(worst, error);
  }
  return worst;
}

}  // namespace pr
