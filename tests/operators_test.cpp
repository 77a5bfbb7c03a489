// Properties of the discrete operators (docs/methods.md#laplacian-and-mass), factorisations, spectrum.
#include <dlfcn.h>
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "operators/factorization.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "test_meshes.h"

namespace {

using pr::Mat;
using pr::SparseMatrix;
using pr::TriMesh;
using pr::Vec;

double total_area(const TriMesh& mesh) {
  double area = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    area += 0.5 * (mesh.V.row(mesh.F(f, 1)) - mesh.V.row(mesh.F(f, 0)))
                      .cross(mesh.V.row(mesh.F(f, 2)) - mesh.V.row(mesh.F(f, 0)))
                      .norm();
  return area;
}

double max_abs(const SparseMatrix& A) {
  double largest = 0.0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) largest = std::max(largest, std::abs(it.value()));
  return largest;
}

SparseMatrix diagonal(const Vec& d) {
  SparseMatrix D(d.size(), d.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) D.insert(i, i) = d(i);
  return D;
}

Mat random_block(int rows, int cols, std::uint64_t seed) {
  pr::Rng rng(seed);
  Mat B(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) B(i, j) = rng.normal();
  return B;
}

struct NamedMesh {
  std::string name;
  TriMesh mesh;
};

std::vector<NamedMesh> property_meshes() {
  std::vector<NamedMesh> meshes = {{"icosphere(3)", pr::test::icosphere(3)},
                                   {"icosphere(4)", pr::test::icosphere(4)},
                                   {"grid(7,5)", pr::test::grid(7, 5)}};
  for (const char* name : {"elephant.off", "cow.off"})
    meshes.push_back({name, pr::read_mesh(pr::test::cgal_mesh(name))});
  return meshes;
}

TriMesh single_triangle(Eigen::RowVector3d a, Eigen::RowVector3d b, Eigen::RowVector3d c) {
  TriMesh mesh;
  mesh.V.resize(3, 3);
  mesh.V << a, b, c;
  mesh.F.resize(1, 3);
  mesh.F << 0, 1, 2;
  return mesh;
}

}  // namespace

TEST_CASE("cotan stiffness: symmetric, rows sum to zero, positive semidefinite") {
  for (const auto& [name, mesh] : property_meshes()) {
    CAPTURE(name);
    const SparseMatrix L = pr::cotan_stiffness(mesh);
    const int n = mesh.num_vertices();
    REQUIRE(L.rows() == n);
    REQUIRE(L.cols() == n);
    const double scale = max_abs(L);
    REQUIRE(scale > 0.0);
    const SparseMatrix Lt = L.transpose();
    CHECK(max_abs(L - Lt) <= 1e-14 * scale);
    CHECK((L * Vec::Ones(n)).cwiseAbs().maxCoeff() <= 1e-12 * scale);
    pr::Rng rng(7);
    for (int trial = 0; trial < 5; ++trial) {
      Vec x(n);
      for (int i = 0; i < n; ++i) x(i) = rng.normal();
      CHECK(x.dot(L * x) >= -1e-12 * scale * x.squaredNorm());
    }
    // Energy of a non-constant function is strictly positive on a connected mesh.
    CHECK(mesh.V.col(0).dot(L * mesh.V.col(0)) > 0.0);
  }
}

TEST_CASE("cotan stiffness: off-diagonals are non-positive on a near-Delaunay sphere") {
  const SparseMatrix L = pr::cotan_stiffness(pr::test::icosphere(3));
  for (int k = 0; k < L.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(L, k); it; ++it)
      if (it.row() != it.col()) CHECK(it.value() < 0.0);
}

TEST_CASE("cotan stiffness on a right-triangle grid is the 5-point stencil") {
  // Diagonal edges face two right angles (cot 0); axis edges face 45° angles (cot 1, ½ per face).
  const int nx = 4, ny = 3;
  const Mat L = Mat(pr::cotan_stiffness(pr::test::grid(nx, ny)));
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const int v = id(i, j);
      CHECK(L(v, v) == doctest::Approx(4.0).epsilon(1e-12));
      for (int u : {id(i - 1, j), id(i + 1, j), id(i, j - 1), id(i, j + 1)})
        CHECK(L(v, u) == doctest::Approx(-1.0).epsilon(1e-12));
      CHECK(std::abs(L(v, id(i + 1, j + 1))) <= 1e-12);
      CHECK(std::abs(L(v, id(i - 1, j - 1))) <= 1e-12);
    }
  // Linear precision: a linear function is harmonic at interior vertices of a flat mesh.
  const TriMesh mesh = pr::test::grid(nx, ny);
  const Vec linear = 0.3 * mesh.V.col(0) - 1.7 * mesh.V.col(1);
  const Vec Lx = L * linear;
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) CHECK(std::abs(Lx(id(i, j))) <= 1e-12);
}

TEST_CASE("lumped mass: positive and sums to the surface area, both types") {
  for (const auto& [name, mesh] : property_meshes()) {
    CAPTURE(name);
    const double area = total_area(mesh);
    for (const auto type : {pr::MassType::barycentric, pr::MassType::voronoi}) {
      CAPTURE(static_cast<int>(type));
      const Vec mass = pr::lumped_mass(mesh, type);
      REQUIRE(mass.size() == mesh.num_vertices());
      CHECK(mass.minCoeff() > 0.0);
      CHECK(mass.sum() == doctest::Approx(area).epsilon(1e-12));
    }
  }
}

TEST_CASE("lumped mass: barycentric thirds vs Meyer mixed Voronoi on single triangles") {
  // Right angle at the origin: the circumcentre is the hypotenuse midpoint, so the exact Voronoi
  // cells are A/2 at the right angle and A/4 at the other two corners.
  const TriMesh right = single_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  const Vec right_voronoi = pr::lumped_mass(right, pr::MassType::voronoi);
  CHECK(right_voronoi(0) == doctest::Approx(0.25).epsilon(1e-12));
  CHECK(right_voronoi(1) == doctest::Approx(0.125).epsilon(1e-12));
  CHECK(right_voronoi(2) == doctest::Approx(0.125).epsilon(1e-12));
  // Obtuse apex at vertex 2: it gets A/2, the others A/4 (A = 1 here).
  const TriMesh obtuse = single_triangle({0, 0, 0}, {4, 0, 0}, {2, 0.5, 0});
  const Vec obtuse_voronoi = pr::lumped_mass(obtuse, pr::MassType::voronoi);
  CHECK(obtuse_voronoi(2) == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(obtuse_voronoi(0) == doctest::Approx(0.25).epsilon(1e-12));
  CHECK(obtuse_voronoi(1) == doctest::Approx(0.25).epsilon(1e-12));
  const Vec obtuse_bary = pr::lumped_mass(obtuse, pr::MassType::barycentric);
  for (int c = 0; c < 3; ++c) CHECK(obtuse_bary(c) == doctest::Approx(1.0 / 3.0).epsilon(1e-12));
  // Acute scalene triangle: the exact Voronoi cell of corner p is the quad (p, mid(p,a), O, mid(p,b))
  // around the circumcentre O, computed here geometrically rather than by the cotangent formula.
  const TriMesh acute = single_triangle({0, 0, 0}, {2, 0, 0}, {0.5, 2, 0});
  const Vec acute_voronoi = pr::lumped_mass(acute, pr::MassType::voronoi);
  const Eigen::RowVector3d p0 = acute.V.row(0), p1 = acute.V.row(1), p2 = acute.V.row(2);
  // Circumcentre from the perpendicular bisectors (x = 1 from edge 01).
  const double ox = 1.0, oy = ((p2.squaredNorm()) - 2.0 * ox * p2(0)) / (2.0 * p2(1));
  const Eigen::RowVector3d O(ox, oy, 0);
  auto tri_area = [](Eigen::RowVector3d a, Eigen::RowVector3d b, Eigen::RowVector3d c) {
    return 0.5 * (b - a).cross(c - a).norm();
  };
  auto cell = [&](Eigen::RowVector3d p, Eigen::RowVector3d a, Eigen::RowVector3d b) {
    return tri_area(p, 0.5 * (p + a), O) + tri_area(p, 0.5 * (p + b), O);
  };
  CHECK(acute_voronoi(0) == doctest::Approx(cell(p0, p1, p2)).epsilon(1e-12));
  CHECK(acute_voronoi(1) == doctest::Approx(cell(p1, p0, p2)).epsilon(1e-12));
  CHECK(acute_voronoi(2) == doctest::Approx(cell(p2, p0, p1)).epsilon(1e-12));
}

TEST_CASE("edge graph: symmetric CSR with sorted neighbours and Euclidean lengths") {
  const int nx = 5, ny = 3;
  const TriMesh mesh = pr::test::grid(nx, ny);
  const pr::EdgeGraph graph = pr::edge_graph(mesh);
  REQUIRE(graph.num_vertices() == mesh.num_vertices());
  REQUIRE(graph.neighbors.size() == graph.lengths.size());
  const int undirected = nx * (ny + 1) + ny * (nx + 1) + nx * ny;  // horizontal + vertical + diagonal
  CHECK(graph.neighbors.size() == static_cast<std::size_t>(2 * undirected));
  for (int v = 0; v < graph.num_vertices(); ++v) {
    for (int k = graph.offsets[v]; k < graph.offsets[v + 1]; ++k) {
      const int u = graph.neighbors[k];
      CHECK(u != v);
      if (k > graph.offsets[v]) CHECK(graph.neighbors[k - 1] < u);
      const double expected = (mesh.V.row(u) - mesh.V.row(v)).norm();
      CHECK(graph.lengths[k] == doctest::Approx(expected).epsilon(1e-15));
      const double dx = std::abs(mesh.V(u, 0) - mesh.V(v, 0)), dy = std::abs(mesh.V(u, 1) - mesh.V(v, 1));
      CHECK((dx + dy == 1.0 || (dx == 1.0 && dy == 1.0)));  // axis neighbour or the split diagonal
      bool reverse_found = false;
      for (int r = graph.offsets[u]; r < graph.offsets[u + 1]; ++r)
        if (graph.neighbors[r] == v) reverse_found = graph.lengths[r] == graph.lengths[k];
      CHECK(reverse_found);
    }
  }
  const int interior = (nx + 1) + 1;  // vertex (1, 1): 4 axis + 2 diagonal neighbours
  CHECK(graph.offsets[interior + 1] - graph.offsets[interior] == 6);
}

TEST_CASE("spectrum of the unit sphere: l(l+1) with multiplicities 1, 3, 5, 7") {
  const TriMesh sphere = pr::test::icosphere(4);
  const SparseMatrix L = pr::cotan_stiffness(sphere);
  const Vec mass = pr::lumped_mass(sphere);
  pr::SpectrumOptions options;
  options.count = 16;
  const pr::Spectrum spectrum = pr::compute_spectrum(L, mass, options);
  REQUIRE(spectrum.values.size() == 16);
  REQUIRE(spectrum.vectors.rows() == sphere.num_vertices());
  REQUIRE(spectrum.vectors.cols() == 16);
  CHECK(std::abs(spectrum.values(0)) < 1e-8);
  int k = 0;
  for (int l = 0; l <= 3; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++k) {
      CAPTURE(k);
      CHECK(spectrum.values(k) == doctest::Approx(l * (l + 1.0)).epsilon(0.02));
    }
  for (int i = 1; i < 16; ++i) CHECK(spectrum.values(i) >= spectrum.values(i - 1));
  const Mat gram = spectrum.vectors.transpose() * mass.asDiagonal() * spectrum.vectors;
  CHECK((gram - Mat::Identity(16, 16)).cwiseAbs().maxCoeff() < 1e-8);
  const Mat residual =
      L * spectrum.vectors - mass.asDiagonal() * spectrum.vectors * spectrum.values.asDiagonal();
  CHECK(residual.colwise().norm().maxCoeff() <
        1e-8 * (L * spectrum.vectors).colwise().norm().maxCoeff() + 1e-10);
  // Sign convention: the largest-magnitude entry of each eigenvector is positive.
  for (int j = 0; j < 16; ++j) {
    Eigen::Index where = 0;
    spectrum.vectors.col(j).cwiseAbs().maxCoeff(&where);
    CHECK(spectrum.vectors(where, j) > 0.0);
  }
}

TEST_CASE("spectrum matches a dense generalised eigensolver on small meshes") {
  for (const auto& [name, mesh] : std::vector<NamedMesh>{{"icosphere(2)", pr::test::icosphere(2)},
                                                         {"grid(9,7)", pr::test::grid(9, 7)}}) {
    CAPTURE(name);
    const SparseMatrix L = pr::cotan_stiffness(mesh);
    const Vec mass = pr::lumped_mass(mesh, pr::MassType::voronoi);
    pr::SpectrumOptions options;
    options.count = 12;
    const pr::Spectrum spectrum = pr::compute_spectrum(L, mass, options);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> dense(Mat(L), Mat(mass.asDiagonal()));
    REQUIRE(dense.info() == Eigen::Success);
    for (int k = 0; k < 12; ++k)
      CHECK(spectrum.values(k) == doctest::Approx(dense.eigenvalues()(k)).epsilon(1e-9));
  }
}

TEST_CASE("spectrum keeps every copy of exactly repeated eigenvalues (two identical spheres)") {
  // Two disjoint copies of one sphere: every eigenvalue is exactly doubled, so a single Krylov run
  // sees only one vector per pair; the deflation check must recover the other copy.
  const TriMesh one = pr::test::icosphere(2);
  TriMesh two;
  two.V.resize(2 * one.num_vertices(), 3);
  two.V << one.V, one.V.rowwise() + Eigen::RowVector3d(3.0, 0.0, 0.0);
  two.F.resize(2 * one.num_faces(), 3);
  two.F << one.F, one.F.array() + one.num_vertices();
  const SparseMatrix L = pr::cotan_stiffness(two);
  const Vec mass = pr::lumped_mass(two);
  pr::SpectrumOptions options;
  options.count = 20;  // 2 × (1 + 3 + 5) = 18 copies of l ≤ 2, then the start of l = 3
  const pr::Spectrum spectrum = pr::compute_spectrum(L, mass, options);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> dense(Mat(L), Mat(mass.asDiagonal()));
  REQUIRE(dense.info() == Eigen::Success);
  for (int k = 0; k < 20; ++k) {
    CAPTURE(k);
    CHECK(spectrum.values(k) == doctest::Approx(dense.eigenvalues()(k)).epsilon(1e-9).scale(1.0));
  }
  const Mat gram = spectrum.vectors.transpose() * mass.asDiagonal() * spectrum.vectors;
  CHECK((gram - Mat::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-8);
  const Mat residual =
      L * spectrum.vectors - mass.asDiagonal() * spectrum.vectors * spectrum.values.asDiagonal();
  CHECK(residual.colwise().norm().maxCoeff() < 1e-7);
}

TEST_CASE("spectrum on a scanned mesh: M-orthonormal, small residual, deterministic") {
  const TriMesh mesh = pr::read_mesh(pr::test::cgal_mesh("elephant.off"));
  const SparseMatrix L = pr::cotan_stiffness(mesh);
  const Vec mass = pr::lumped_mass(mesh);
  pr::SpectrumOptions options;
  options.count = 24;
  const pr::Spectrum first = pr::compute_spectrum(L, mass, options);
  const Mat gram = first.vectors.transpose() * mass.asDiagonal() * first.vectors;
  CHECK((gram - Mat::Identity(24, 24)).cwiseAbs().maxCoeff() < 1e-8);
  const Mat residual = L * first.vectors - mass.asDiagonal() * first.vectors * first.values.asDiagonal();
  const Vec residual_norms = residual.colwise().norm();
  const Vec scale = (L * first.vectors).colwise().norm();
  for (int k = 1; k < 24; ++k) CHECK(residual_norms(k) < 1e-7 * scale(k));
  for (int k = 1; k < 24; ++k) CHECK(first.values(k) >= first.values(k - 1));
  CHECK(first.values(1) > 1e-6);  // connected: a single zero eigenvalue
  const pr::Spectrum second = pr::compute_spectrum(L, mass, options);
  CHECK(first.values == second.values);
  CHECK(first.vectors == second.vectors);
}

TEST_CASE("compute_spectrum rejects bad inputs") {
  const TriMesh mesh = pr::test::icosphere(1);
  const SparseMatrix L = pr::cotan_stiffness(mesh);
  Vec mass = pr::lumped_mass(mesh);
  pr::SpectrumOptions options;
  options.count = mesh.num_vertices();
  CHECK_THROWS_AS(pr::compute_spectrum(L, mass, options), pr::InvalidInputError);
  options.count = 5;
  CHECK_THROWS_AS(pr::compute_spectrum(L, mass.head(10), options), pr::InvalidInputError);
  mass(3) = 0.0;
  CHECK_THROWS_AS(pr::compute_spectrum(L, mass, options), pr::InvalidInputError);
}

TEST_CASE("factorisations solve the SPD heat system M + tL to 1e-10") {
  for (const char* file : {"cow.off", "elephant.off"}) {
    CAPTURE(file);
    const TriMesh mesh = pr::read_mesh(pr::test::cgal_mesh(file));
    const SparseMatrix A = diagonal(pr::lumped_mass(mesh)) + 0.01 * pr::cotan_stiffness(mesh);
    const Mat B = random_block(mesh.num_vertices(), 24, 3);
    for (const auto kind : {pr::FactorizationKind::cholmod_supernodal, pr::FactorizationKind::cholmod_ldlt,
                            pr::FactorizationKind::umfpack_lu, pr::FactorizationKind::eigen_ldlt,
                            pr::FactorizationKind::mumps_ldlt}) {
      CAPTURE(pr::to_string(kind));
      const pr::SparseFactorization factor(A, kind);
      CHECK(factor.kind() == kind);
      CHECK(factor.rows() == mesh.num_vertices());
      const Mat X = factor.solve(B);
      REQUIRE(X.cols() == 24);
      CHECK((A * X - B).norm() / B.norm() < 1e-10);
    }
  }
}

TEST_CASE("indefinite system M - tL + eps I: pivoting kinds solve it, supernodal LLT refuses") {
  // On the unit sphere λ ≈ 0, 2, 6, 12, ...: 1/t = 4 lies safely between two eigenvalues.
  const TriMesh sphere = pr::test::icosphere(3);
  const SparseMatrix L = pr::cotan_stiffness(sphere);
  const double t = 0.25;
  const SparseMatrix A = diagonal(pr::lumped_mass(sphere).array() + 1e-8) - t * L;
  const Mat B = random_block(sphere.num_vertices(), 8, 5);
  for (const auto kind : {pr::FactorizationKind::umfpack_lu, pr::FactorizationKind::eigen_ldlt,
                          pr::FactorizationKind::cholmod_ldlt, pr::FactorizationKind::mumps_ldlt}) {
    CAPTURE(pr::to_string(kind));
    const pr::SparseFactorization factor(A, kind);
    const Mat X = factor.solve(B);
    CHECK((A * X - B).norm() / B.norm() < 1e-10);
  }
  CHECK_THROWS_AS(pr::SparseFactorization(A, pr::FactorizationKind::cholmod_supernodal), pr::NumericalError);
  try {
    pr::SparseFactorization(A, pr::FactorizationKind::cholmod_supernodal);
  } catch (const pr::NumericalError& error) {
    CHECK(std::string(error.what()).find("cholmod_supernodal: matrix is not positive definite") !=
          std::string::npos);
  }
}

TEST_CASE("factorisation kinds: names round-trip, bad input is rejected") {
  for (const auto kind : {pr::FactorizationKind::cholmod_supernodal, pr::FactorizationKind::cholmod_ldlt,
                          pr::FactorizationKind::umfpack_lu, pr::FactorizationKind::eigen_ldlt,
                          pr::FactorizationKind::mumps_ldlt})
    CHECK(pr::factorization_from_string(pr::to_string(kind)) == kind);
  CHECK_THROWS_AS(pr::factorization_from_string("cholesky"), pr::InvalidInputError);
  const SparseMatrix rectangular(4, 3);
  CHECK_THROWS_AS(pr::SparseFactorization(rectangular, pr::FactorizationKind::umfpack_lu),
                  pr::InvalidInputError);
  SparseMatrix asymmetric = diagonal(Vec::Constant(3, 2.0));
  asymmetric.insert(0, 2) = 1.0;
  CHECK_THROWS_AS(pr::SparseFactorization(asymmetric, pr::FactorizationKind::eigen_ldlt),
                  pr::InvalidInputError);
  const pr::SparseFactorization lu(asymmetric, pr::FactorizationKind::umfpack_lu);  // LU takes it
  const Mat x = lu.solve(Mat::Ones(3, 1));
  CHECK((asymmetric * x - Mat::Ones(3, 1)).norm() < 1e-14);
  CHECK_THROWS_AS(lu.solve(Mat::Ones(4, 1)), pr::InvalidInputError);
  // A singular matrix: UMFPACK reports it instead of returning garbage.
  Vec pivots(3);
  pivots << 1.0, 0.0, 2.0;
  const SparseMatrix singular = diagonal(pivots);
  CHECK_THROWS_AS(pr::SparseFactorization(singular, pr::FactorizationKind::umfpack_lu), pr::NumericalError);
}

TEST_CASE("limit_blas_threads pins OpenBLAS to one thread") {
  pr::limit_blas_threads();
  using GetThreads = int (*)();
  if (void* symbol = ::dlsym(RTLD_DEFAULT, "openblas_get_num_threads")) {
    CHECK(reinterpret_cast<GetThreads>(symbol)() == 1);
  } else {
    MESSAGE("BLAS is not OpenBLAS; nothing to pin");
  }
}

TEST_CASE("one symbolic analysis serves every matrix of its pattern, bit for bit, also concurrently") {
  const TriMesh mesh = pr::read_mesh(pr::test::cgal_mesh("elephant.off"));
  const SparseMatrix L = pr::cotan_stiffness(mesh);
  const Vec mass = pr::lumped_mass(mesh);
  const Mat B = random_block(mesh.num_vertices(), 24, 11);
  for (const auto& [kind, sign] : {std::pair{pr::FactorizationKind::cholmod_supernodal, 1.0},
                                   std::pair{pr::FactorizationKind::cholmod_ldlt, -1.0},
                                   std::pair{pr::FactorizationKind::mumps_ldlt, -1.0}}) {
    CAPTURE(pr::to_string(kind));
    std::vector<SparseMatrix> matrices;
    for (const double t : {0.01, 0.03, 0.07, 0.15}) {
      SparseMatrix A = diagonal(mass.array() + 1e-8) + (sign * t) * L;
      A.makeCompressed();
      matrices.push_back(A);
    }
    const pr::SymbolicAnalysis analysis(matrices.front(), kind);
    CHECK(analysis.kind() == kind);
    CHECK(analysis.rows() == mesh.num_vertices());
    CHECK(analysis.factor_nonzeros() >=
          static_cast<double>(L.nonZeros() + L.rows()) / 2);  // at least tril(A)
    std::vector<Mat> shared(matrices.size());
    pr::parallel_for(matrices.size(), [&](std::size_t j) {
      shared[j] = pr::SparseFactorization(analysis, matrices[j]).solve(B);
    });
    for (std::size_t j = 0; j < matrices.size(); ++j) {
      CAPTURE(j);
      const Mat own = pr::SparseFactorization(matrices[j], kind).solve(B);
      CHECK((shared[j] - own).cwiseAbs().maxCoeff() == 0.0);
      // MUMPS's threshold pivoting (|pivot| ≥ 0.01 × its column) allows a little more growth.
      CHECK(pr::symmetric_backward_error(matrices[j], shared[j], B) <
            (kind == pr::FactorizationKind::mumps_ldlt ? 1e-13 : 1e-14));
    }
    // A matrix of another pattern is refused instead of being factorised on the wrong structure.
    SparseMatrix other = matrices.front();
    other.insert(0, mesh.num_vertices() - 1) = 1e-3;
    other.insert(mesh.num_vertices() - 1, 0) = 1e-3;
    other.makeCompressed();
    CHECK_THROWS_AS(pr::SparseFactorization(analysis, other), pr::InvalidInputError);
  }
  CHECK_THROWS_AS(pr::SymbolicAnalysis(diagonal(mass), pr::FactorizationKind::umfpack_lu),
                  pr::InvalidInputError);
}

TEST_CASE("LDLT pivots give the inertia of M - tL + eps I (Sylvester's law)") {
  // The negative pivots of A = M_ε − tL count the eigenvalues μ of L φ = μ M_ε φ with t μ > 1.
  const TriMesh mesh = pr::test::icosphere(2);
  const SparseMatrix L = pr::cotan_stiffness(mesh);
  const Vec mass = pr::lumped_mass(mesh).array() + 1e-8;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> pencil(Mat(L), Mat(mass.asDiagonal()));
  for (const double t : {0.02, 0.1, 0.3}) {
    CAPTURE(t);
    const SparseMatrix A = diagonal(mass) - t * L;
    const auto expected = (pencil.eigenvalues().array() * t > 1.0).count();
    REQUIRE(expected > 0);
    REQUIRE(expected < mesh.num_vertices());
    for (const auto kind : {pr::FactorizationKind::cholmod_ldlt, pr::FactorizationKind::eigen_ldlt}) {
      CAPTURE(pr::to_string(kind));
      const Vec pivots = pr::SparseFactorization(A, kind).ldlt_pivots();
      REQUIRE(pivots.size() == mesh.num_vertices());
      CHECK((pivots.array() < 0.0).count() == expected);
    }
    const pr::SparseFactorization mumps(A, pr::FactorizationKind::mumps_ldlt);  // 2x2 pivots: no D here
    CHECK(mumps.negative_pivots() == expected);
    CHECK(mumps.ldlt_pivots().size() == 0);
  }
  CHECK(pr::SparseFactorization(diagonal(mass), pr::FactorizationKind::umfpack_lu).ldlt_pivots().size() == 0);
}

TEST_CASE("mumps_ldlt solves DGM's paper systems M - tL + eps I as UMFPACK LU does, to 1e-9") {
  for (const char* file : {"elephant.off", "homer.off"}) {
    CAPTURE(file);
    const TriMesh mesh = pr::read_mesh(pr::test::cgal_mesh(file));
    const SparseMatrix L = pr::cotan_stiffness(mesh);
    const Vec mass = pr::lumped_mass(mesh);
    const double area = mass.sum();  // DGM's scales are for unit area: scale t by it instead
    const Mat B = random_block(mesh.num_vertices(), 24, 21);
    for (const double t : {0.01, 0.03, 0.07, 0.15}) {
      CAPTURE(t);
      SparseMatrix A = diagonal(mass.array() + 1e-8) - (t * area) * L;
      A.makeCompressed();
      const pr::SymbolicAnalysis analysis(A, pr::FactorizationKind::mumps_ldlt, 1e-10);
      const pr::SparseFactorization mumps(analysis, A);
      CHECK(mumps.null_pivots() == 0);
      CHECK(mumps.negative_pivots() > 0);  // truly indefinite
      const Mat X = mumps.solve(B);
      const Mat reference = pr::SparseFactorization(A, pr::FactorizationKind::umfpack_lu).solve(B);
      CHECK(pr::symmetric_backward_error(A, X, B) < 1e-13);  // the heat systems accept up to 1e-12
      for (Eigen::Index c = 0; c < B.cols(); ++c)
        CHECK((X.col(c) - reference.col(c)).cwiseAbs().maxCoeff() <=
              1e-9 * reference.col(c).cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("mumps_ldlt counts the null pivot of a resonant M - tL + eps I, and none off resonance") {
  const TriMesh mesh = pr::test::icosphere(2);
  const SparseMatrix L = pr::cotan_stiffness(mesh);
  const Vec mass = pr::lumped_mass(mesh).array() + 1e-8;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat> pencil(Mat(L), Mat(mass.asDiagonal()));
  const double mu = pencil.eigenvalues()(12);
  for (const auto& [t, null_expected] : {std::pair{(1.0 + 1e-13) / mu, true}, std::pair{1.05 / mu, false}}) {
    CAPTURE(t);
    SparseMatrix A = diagonal(mass) - t * L;
    A.makeCompressed();
    const pr::SymbolicAnalysis checked(A, pr::FactorizationKind::mumps_ldlt, 1e-10);
    CHECK((pr::SparseFactorization(checked, A).null_pivots() > 0) == null_expected);
    // Detection off (the default): the count stays 0.
    CHECK(pr::SparseFactorization(A, pr::FactorizationKind::mumps_ldlt).null_pivots() == 0);
  }
  CHECK(pr::SparseFactorization(diagonal(mass), pr::FactorizationKind::cholmod_ldlt).null_pivots() == -1);
}

TEST_CASE("symmetric_backward_error: zero for exact solutions, the Rigal-Gaches ratio otherwise") {
  // A = [[2, 1], [1, 3]], ‖A‖∞ = 4; X = 1, so A X = (3, 4) in every column.
  SparseMatrix A(2, 2);
  A.insert(0, 0) = 2.0;
  A.insert(1, 0) = 1.0;
  A.insert(0, 1) = 1.0;
  A.insert(1, 1) = 3.0;
  A.makeCompressed();
  const Mat X = Mat::Ones(2, 13);
  Mat B = Mat::Zero(2, 13);
  B.row(0).setConstant(3.0);
  B.row(1).setConstant(4.0);
  B(1, 1) = 3.0;
  B(1, 4) = 2.0;
  B(1, 12) = 4.5;
  // Column 1: ‖b − Ax‖∞ / (‖A‖∞‖x‖∞ + ‖b‖∞) = 1 / (4 + 3); column 4: 2 / (4 + 3); column 12 (past a
  // block of eight and one of four): 0.5 / (4 + 4.5).
  CHECK(pr::symmetric_backward_error(A, X, B) == doctest::Approx(2.0 / 7.0).epsilon(1e-15));
  CHECK(pr::symmetric_backward_error(A, X.rightCols(1), B.rightCols(1)) ==
        doctest::Approx(0.5 / 8.5).epsilon(1e-15));
  CHECK(pr::symmetric_backward_error(A, X.rightCols(8), B.rightCols(8)) ==
        doctest::Approx(0.5 / 8.5).epsilon(1e-15));
  CHECK(pr::symmetric_backward_error(A, X.leftCols(4), B.leftCols(4)) ==
        doctest::Approx(1.0 / 7.0).epsilon(1e-15));
  CHECK(pr::symmetric_backward_error(A, X.leftCols(1), B.leftCols(1)) == 0.0);
  // Against the dense formula on a real system and a perturbed solution.
  const TriMesh mesh = pr::test::icosphere(2);
  SparseMatrix M = diagonal(pr::lumped_mass(mesh)) - 0.05 * pr::cotan_stiffness(mesh);
  M.makeCompressed();
  const Mat rhs = random_block(mesh.num_vertices(), 6, 9);
  const Mat solution = pr::SparseFactorization(M, pr::FactorizationKind::umfpack_lu).solve(rhs) +
                       1e-6 * random_block(mesh.num_vertices(), 6, 10);
  const Mat dense = Mat(M);
  double expected = 0.0;
  for (Eigen::Index c = 0; c < rhs.cols(); ++c)
    expected = std::max(
        expected, (rhs.col(c) - dense * solution.col(c)).cwiseAbs().maxCoeff() /
                      (dense.cwiseAbs().rowwise().sum().maxCoeff() * solution.col(c).cwiseAbs().maxCoeff() +
                       rhs.col(c).cwiseAbs().maxCoeff()));
  CHECK(pr::symmetric_backward_error(M, solution, rhs) == doctest::Approx(expected).epsilon(1e-12));
  Mat bad = X;
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(pr::symmetric_backward_error(A, bad, B) == std::numeric_limits<double>::infinity());
  CHECK_THROWS_AS(pr::symmetric_backward_error(A, Mat::Ones(3, 5), B), pr::InvalidInputError);
}
