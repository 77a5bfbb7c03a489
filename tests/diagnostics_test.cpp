#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "core/errors.h"
#include "core/rng.h"
#include "diagnostics/compressibility.h"
#include "diagnostics/csas.h"
#include "diagnostics/persistence.h"
#include "diagnostics/ridge.h"
#include "diagnostics/side_classifier.h"
#include "diagnostics/soft_voronoi.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "test_meshes.h"

using namespace pr;

namespace {

Mat gaussian(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Mat M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = rng.normal();
  return M;
}

double max_abs(const Mat& M) { return M.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("fit_ridge (Ceres BFGS) converges to the closed form on badly scaled, collinear data") {
  Rng rng(1);
  const Eigen::Index n = 400, dx = 12, dy = 5;
  Mat X = gaussian(n, dx, rng);
  X.col(1) = X.col(0) + 0.01 * X.col(1);  // near-duplicate channel (like neighbouring HKS times)
  X.col(2) *= 1e3;                        // unequal scales exercise the Jacobi scaling
  X.col(3) = X.col(3) * 1e-2 + Vec::Constant(n, 7.0);
  const Mat W_true = gaussian(dx, dy, rng);
  const Mat Y =
      ((X * W_true).rowwise() + Eigen::RowVectorXd::LinSpaced(dy, -3, 3)) + 0.5 * gaussian(n, dy, rng);
  for (double lambda : {1e-4, 1e-2, 1.0}) {
    const RidgeModel ceres_fit = fit_ridge(X, Y, lambda);
    const RidgeModel closed = fit_ridge_closed_form(X, Y, lambda);
    CHECK(ceres_fit.iterations > 0);
    CHECK(ceres_fit.iterations < 100 * dy);  // ≈ d_x BFGS steps per column; guards against a crawl
    CHECK(max_abs(ceres_fit.W - closed.W) <= 1e-6 * max_abs(closed.W));
    CHECK(max_abs(ceres_fit.bias - closed.bias) <= 1e-6 * (1.0 + max_abs(closed.bias)));
  }
  // The closed form itself solves the ridge normal equations of the uncentred problem with free bias.
  const double lambda = 1e-2;
  const RidgeModel closed = fit_ridge_closed_form(X, Y, lambda);
  const Mat residual = predict(closed, X) - Y;
  CHECK(max_abs(X.transpose() * residual / static_cast<double>(n) + lambda * closed.W) <=
        1e-8 * max_abs(X.transpose() * Y / static_cast<double>(n)));
  CHECK(max_abs(residual.colwise().sum()) <= 1e-8 * static_cast<double>(n));
  CHECK_THROWS_AS(fit_ridge(X, Y, 0.0), InvalidInputError);
  CHECK_THROWS_AS(fit_ridge(X, Y.topRows(10), 1e-3), InvalidInputError);
}

TEST_CASE("fit_ridge converges on an HKS-like block of nearly collinear standardised channels") {
  // exp(−t z) for log-spaced t: smooth, strongly collinear channels (cond(A) ≈ d_x / λ), the case that
  // made L-BFGS crawl; both sides standardised as in CSAS.
  Rng rng(11);
  const Eigen::Index n = 1500, d = 40;
  Mat Z(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < 3; ++j) Z(i, j) = rng.uniform();
  auto channels = [&](const Mat& latent) {
    Mat D(n, d);
    for (Eigen::Index k = 0; k < d; ++k) {
      const double t = std::pow(10.0, -1.0 + 2.5 * static_cast<double>(k) / static_cast<double>(d - 1));
      D.col(k) = (-t * (latent.col(k % 3) + 0.3 * latent.col((k + 1) % 3))).array().exp().matrix();
    }
    return D;
  };
  const Mat source = channels(Z);
  const Mat target = channels(Z + 0.02 * gaussian(n, 3, rng));
  const Mat X = standardize(fit_standardizer(source), source);
  const Mat Y = standardize(fit_standardizer(target), target);
  const RidgeModel ceres_fit = fit_ridge(X, Y, 1e-3);
  const RidgeModel closed = fit_ridge_closed_form(X, Y, 1e-3);
  CHECK(max_abs(ceres_fit.W - closed.W) <= 1e-6 * max_abs(closed.W));
  CHECK(ceres_fit.relative_residual <= 1e-12);
  CHECK(r_squared(Y, predict(ceres_fit, X)) ==
        doctest::Approx(r_squared(Y, predict(closed, X))).epsilon(1e-12));
}

TEST_CASE("r_squared: hand values, exact linear target and independent noise") {
  Mat truth(3, 2), pred(3, 2);
  truth << 1, 10, 2, 20, 3, 30;
  pred << 1, 10, 2, 20, 4, 30;  // SS_res = 1; SS_tot = 2 + 200, pooled over both columns
  CHECK(r_squared(truth, pred) == doctest::Approx(1.0 - 1.0 / 202.0).epsilon(1e-14));
  CHECK(std::isnan(r_squared(Mat::Ones(3, 2), pred)));

  Rng rng(2);
  const Mat X = gaussian(2000, 5, rng);
  Mat A(5, 3);
  A << 1, 2, 0, -1, 0, 3, 0.5, 1, 1, 0, 0, -2, 2, 1, 0;
  const Mat Y_linear = (X * A).array() + 4.0;
  CHECK(r_squared(Y_linear, predict(fit_ridge(X, Y_linear, 1e-8), X)) == doctest::Approx(1.0).epsilon(1e-9));
  const Mat noise = gaussian(2000, 3, rng);
  const Mat X_test = gaussian(2000, 5, rng);
  const RidgeModel noise_fit = fit_ridge(X, noise, 1e-3);
  CHECK(std::abs(r_squared(noise, predict(noise_fit, X))) < 0.01);  // in-sample ≈ d/n
  const double held_out = r_squared(gaussian(2000, 3, rng), predict(noise_fit, X_test));
  CHECK(held_out < 0.005);
  CHECK(held_out > -0.02);
}

TEST_CASE("csas: a linear transform of permuted vertices is perfectly aligned, a random target is not") {
  Rng rng(3);
  const int n = 800;
  const Mat source = gaussian(n, 8, rng);
  const std::vector<int> perm = random_permutation(n, rng);  // source vertex i ↦ target vertex perm[i]
  const Mat A = gaussian(8, 6, rng);
  Mat target(n, 6);
  for (int i = 0; i < n; ++i)
    target.row(perm[static_cast<std::size_t>(i)]) = source.row(i) * A + Eigen::RowVectorXd::Constant(6, 3.0);
  std::vector<int> correspondence(perm.begin(), perm.end());
  correspondence[5] = -1;  // unmatched source vertices are skipped
  correspondence[17] = -1;

  const CsasResult aligned = csas(source, target, correspondence);
  CHECK(aligned.train_pairs + aligned.test_pairs == n - 2);
  CHECK(aligned.train_pairs == 399);
  CHECK(aligned.csas_r2 > 0.9999);
  CHECK(aligned.relative_residual < 0.01);
  CHECK(aligned.nn_accuracy > 0.99);
  CHECK(std::isnan(aligned.direct_cosine));  // 8 vs 6 channels: no direct comparison

  // Same descriptors up to the vertex permutation and a per-channel affine change of units: each
  // shape's own z-score removes the latter, so the direct cosine is 1.
  const Eigen::RowVectorXd units = Eigen::RowVectorXd::LinSpaced(8, 0.5, 4.0),
                           offsets = Eigen::RowVectorXd::LinSpaced(8, -2.0, 5.0);
  Mat same(n, 8);
  for (int i = 0; i < n; ++i)
    same.row(perm[static_cast<std::size_t>(i)]) = source.row(i).cwiseProduct(units) + offsets;
  const CsasResult identical = csas(source, same, correspondence);
  CHECK(identical.direct_cosine == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(identical.nn_accuracy == doctest::Approx(1.0));

  const Mat random_target = gaussian(n, 6, rng);
  const CsasResult random = csas(source, random_target, correspondence);
  CHECK(random.csas_r2 < 0.02);
  CHECK(random.relative_residual > 0.98);
  CHECK(random.nn_accuracy < 0.02);
  CHECK(random.train_r2 > random.csas_r2);  // the map only fits training noise

  // Deterministic for a seed; another seed gives another split.
  const CsasResult again = csas(source, random_target, correspondence);
  CHECK(again.csas_r2 == random.csas_r2);
  CHECK(again.nn_accuracy == random.nn_accuracy);
  CsasOptions other;
  other.seed = 99;
  CHECK(csas(source, random_target, correspondence, other).csas_r2 != random.csas_r2);

  std::vector<int> bad = correspondence;
  bad[0] = n;
  CHECK_THROWS_AS(csas(source, target, bad), InvalidInputError);
}

TEST_CASE("csas: a descriptor against itself under the identity correspondence scores 1") {
  Rng rng(21);
  const int n = 600;
  Mat D = gaussian(n, 6, rng);
  D.col(4) = 3.0 * D.col(4).array() + 10.0;  // units and offsets are removed by the per-shape z-score
  std::vector<int> identity(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) identity[static_cast<std::size_t>(i)] = i;
  const CsasResult self = csas(D, D, identity);
  CHECK(self.direct_cosine == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(self.csas_r2 > 0.9999);  // only the 1e-3 ridge shrinkage separates it from 1
  CHECK(self.csas_r2 <= 1.0);
  CHECK(self.relative_residual < 1e-2);
  CHECK(self.nn_accuracy == doctest::Approx(1.0));
}

TEST_CASE("fit_ridge recovers a known linear map: held-out R^2 >= 0.999 and W close to the truth") {
  Rng rng(22);
  const Eigen::Index n = 1000, dx = 8, dy = 4;
  const Mat A = gaussian(dx, dy, rng);
  const Eigen::RowVectorXd b = Eigen::RowVectorXd::LinSpaced(dy, -1.0, 2.0);
  const auto make = [&](const Mat& X) { return Mat((X * A).rowwise() + b); };
  const Mat X = gaussian(n, dx, rng), X_test = gaussian(n, dx, rng);
  const Mat Y = make(X) + 0.01 * gaussian(n, dy, rng);
  const RidgeModel model = fit_ridge(X, Y, 1e-3);
  CHECK(r_squared(make(X_test) + 0.01 * gaussian(n, dy, rng), predict(model, X_test)) >= 0.999);
  CHECK(max_abs(model.W - A) < 0.01 * max_abs(A));
  CHECK(max_abs(model.bias.transpose() - b) < 0.01);
}

TEST_CASE("spectral_compressibility: eigenfunctions are fully in band above their index, out below") {
  const TriMesh mesh = test::icosphere(3);
  const SparseMatrix L = cotan_stiffness(mesh);
  const Vec mass = lumped_mass(mesh);
  SpectrumOptions spectrum_options;
  spectrum_options.count = 32;
  const Spectrum spectrum = compute_spectrum(L, mass, spectrum_options);
  const Mat& Phi = spectrum.vectors;
  const Eigen::Index n = Phi.rows();

  Mat D(n, 5);
  D.col(0) = Phi.col(5);
  D.col(1) = Phi.col(20);
  D.col(2) = Vec::Constant(n, 3.0);               // constant: excluded
  D.col(3) = Phi.col(3) + 2.0 * Phi.col(10);      // energy 1/5 in the first 4..10 modes
  D.col(4) = Vec::Constant(n, 5.0) + Phi.col(3);  // offset removed by the mass-weighted centring
  const std::vector<int> ks = {4, 6, 11, 21, 32};
  const CompressibilityResult r = spectral_compressibility(D, spectrum, L, mass, ks);
  REQUIRE(r.channels == std::vector<int>{0, 1, 3, 4});
  const Mat& E = r.channel_energy;
  // φ_5: out of band for k ≤ 5, in for k > 5.
  CHECK(E(0, 0) == doctest::Approx(0.0).epsilon(1e-8));
  CHECK(E(0, 1) == doctest::Approx(1.0).epsilon(1e-8));
  // φ_20: out for k ≤ 20, in for k = 21.
  CHECK(std::abs(E(1, 2)) < 1e-8);
  CHECK(E(1, 3) == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(E(2, 0) == doctest::Approx(0.2).epsilon(1e-8));
  CHECK(E(2, 1) == doctest::Approx(0.2).epsilon(1e-8));
  CHECK(E(2, 2) == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(E(3, 0) == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(r.energy_fraction(0) == doctest::Approx((0.0 + 0.0 + 0.2 + 1.0) / 4.0).epsilon(1e-8));
  // Roughness of φ_j is λ_j; of the mixture the energy-weighted mean of its eigenvalues.
  const Vec& lambda = spectrum.values;
  CHECK(r.channel_roughness(0) == doctest::Approx(lambda(5)).epsilon(1e-8));
  CHECK(r.channel_roughness(1) == doctest::Approx(lambda(20)).epsilon(1e-8));
  CHECK(r.channel_roughness(2) == doctest::Approx((lambda(3) + 4.0 * lambda(10)) / 5.0).epsilon(1e-8));
  CHECK(r.roughness == doctest::Approx(r.channel_roughness.mean()));
  CHECK(lambda(20) > lambda(5));  // the test would be vacuous on a degenerate spectrum

  const Mat projected = project_onto_spectrum(D.col(3), spectrum, mass, 4);
  CHECK(max_abs(projected - Phi.col(3)) < 1e-8);
  CHECK_THROWS_AS(spectral_compressibility(D, spectrum, L, mass, {33}), InvalidInputError);
  CHECK_THROWS_AS(spectral_compressibility(D, spectrum, L, mass, {0}), InvalidInputError);
}

TEST_CASE("roc_auc and balanced_accuracy on hand-built cases") {
  Vec scores(4);
  scores << 0.1, 0.4, 0.35, 0.8;
  CHECK(roc_auc(scores, {0, 0, 1, 1}) == doctest::Approx(0.75));
  Vec tied(4);
  tied << 0.2, 0.5, 0.5, 0.9;  // one positive ties one negative: that pair counts ½
  CHECK(roc_auc(tied, {0, 0, 1, 1}) == doctest::Approx(0.875));
  CHECK(roc_auc(Vec::Constant(5, 1.0), {0, 1, 1, 0, 1}) == doctest::Approx(0.5));
  CHECK(roc_auc(-scores, {0, 0, 1, 1}) == doctest::Approx(0.25));
  CHECK_THROWS_AS(roc_auc(scores, {1, 1, 1, 1}), InvalidInputError);
  // TPR = 2/3, TNR = 1/2.
  CHECK(balanced_accuracy({1, 0, 1, 1, 0}, {1, 1, 0, 1, 0}) == doctest::Approx(7.0 / 12.0));
  CHECK(balanced_accuracy({1, 1, 1, 1}, {1, 0, 0, 0}) == doctest::Approx(0.5));
  CHECK(side_labels_from_coordinate(Eigen::Vector4d(-0.3, 0.05, -0.05, 0.2), 0.1) ==
        std::vector<int>{-1, 0, 0, 1});
}

TEST_CASE("fit_logistic separates linearly separable data") {
  Rng rng(23);
  const Eigen::Index n = 400;
  Mat X(n, 3);
  std::vector<int> y;
  Eigen::Index filled = 0;
  while (filled < n) {  // a 0.2-wide gap around the plane x0 - 2 x2 = 0.3; x1 is noise
    const Eigen::RowVector3d x(rng.normal(), rng.normal(), rng.normal());
    const double margin = x(0) - 2.0 * x(2) - 0.3;
    if (std::abs(margin) < 0.2) continue;
    X.row(filled++) = x;
    y.push_back(margin > 0 ? 1 : 0);
  }
  const LogisticModel model = fit_logistic(X, y);
  const Vec scores = decision_scores(model, X);
  std::vector<int> predicted;
  for (Eigen::Index i = 0; i < n; ++i) predicted.push_back(scores(i) > 0 ? 1 : 0);
  CHECK(predicted == y);
  CHECK(roc_auc(scores, y) == doctest::Approx(1.0));
  CHECK(balanced_accuracy(predicted, y) == doctest::Approx(1.0));
  // The weights point along the separating normal (1, 0, -2), the noise channel stays small.
  CHECK(model.weights(0) > 0);
  CHECK(model.weights(2) < 0);
  CHECK(std::abs(model.weights(1)) < 0.2 * std::abs(model.weights(2)));
}

TEST_CASE("fit_logistic matches a Newton (IRLS) reference solution") {
  Rng rng(4);
  const Eigen::Index n = 600, d = 4;
  const Mat X = gaussian(n, d, rng);
  std::vector<int> y(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)  // noisy labels, 2:1 imbalance-ish through the offset
    y[static_cast<std::size_t>(i)] = X(i, 0) - 0.5 * X(i, 2) + 0.7 + 0.8 * rng.normal() > 0 ? 1 : 0;
  for (bool balanced : {false, true}) {
    LogisticOptions options;
    options.lambda = 1e-2;
    options.balance_classes = balanced;
    const LogisticModel fit = fit_logistic(X, y, options);
    // Newton on [w; b] with the same weighted objective.
    double n1 = 0;
    for (int label : y) n1 += label;
    const double n0 = static_cast<double>(n) - n1;
    Vec omega(n);
    for (Eigen::Index i = 0; i < n; ++i)
      omega(i) = balanced ? 0.5 / (y[static_cast<std::size_t>(i)] ? n1 : n0) : 1.0 / static_cast<double>(n);
    Mat Xb(n, d + 1);
    Xb << X, Vec::Ones(n);
    Vec theta = Vec::Zero(d + 1);
    for (int it = 0; it < 50; ++it) {
      const Vec z = Xb * theta;
      Vec grad = Vec::Zero(d + 1);
      Mat hess = Mat::Zero(d + 1, d + 1);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double p = 1.0 / (1.0 + std::exp(-z(i)));
        grad += omega(i) * (p - y[static_cast<std::size_t>(i)]) * Xb.row(i).transpose();
        hess += omega(i) * p * (1 - p) * Xb.row(i).transpose() * Xb.row(i);
      }
      grad.head(d) += 2.0 * options.lambda * theta.head(d);
      hess.diagonal().head(d).array() += 2.0 * options.lambda;
      theta -= hess.ldlt().solve(grad);
    }
    CHECK(max_abs(fit.weights - theta.head(d)) < 1e-5);
    CHECK(std::abs(fit.bias - theta(d)) < 1e-5);
  }
}

TEST_CASE("side_classifier: a side-coordinate channel is perfectly informative, noise is at chance") {
  Rng rng(5);
  const int shapes = 6, n = 400;
  std::vector<Mat> informative, uninformative;
  std::vector<std::vector<int>> labels;
  for (int s = 0; s < shapes; ++s) {
    Vec side(n);
    for (int i = 0; i < n; ++i) side(i) = rng.uniform(-1.0, 1.0);
    labels.push_back(side_labels_from_coordinate(side, 0.05));
    Mat noise = gaussian(n, 3, rng);
    Mat with_side(n, 4);
    with_side << side * (1.0 + 0.1 * s), noise;  // per-shape scale: standardisation must not matter
    informative.push_back(with_side);
    uninformative.push_back(noise);
  }
  const SideResult good = side_classifier(informative, labels);
  CHECK(good.balanced_accuracy.minCoeff() == doctest::Approx(1.0));
  CHECK(good.auc.minCoeff() == doctest::Approx(1.0));
  CHECK(good.balanced_accuracy_std == doctest::Approx(0.0));
  CHECK(good.fold_of_shape == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(good.test_vertices[0] > 300);
  CHECK(good.test_vertices[0] < n);  // vertices near the median plane are dropped

  const SideResult chance = side_classifier(uninformative, labels);
  CHECK(std::abs(chance.balanced_accuracy_mean - 0.5) < 0.06);
  CHECK(std::abs(chance.auc_mean - 0.5) < 0.06);
  CHECK(chance.auc_std > 0.0);

  SideOptions folds;
  folds.folds = 3;
  folds.max_train_rows_per_shape = 100;
  const SideResult folded = side_classifier(informative, labels, folds);
  CHECK(folded.balanced_accuracy_mean == doctest::Approx(1.0));
  for (int f = 0; f < 3; ++f)
    CHECK(std::count(folded.fold_of_shape.begin(), folded.fold_of_shape.end(), f) == 2);
  const SideResult folded_again = side_classifier(informative, labels, folds);
  CHECK(folded_again.fold_of_shape == folded.fold_of_shape);
  const SideResult chance_folded = side_classifier(uninformative, labels, folds);
  const SideResult chance_folded_again = side_classifier(uninformative, labels, folds);
  CHECK((chance_folded.auc - chance_folded_again.auc).cwiseAbs().maxCoeff() == 0.0);

  std::vector<std::vector<int>> one_sided = labels;
  for (int& l : one_sided[2]) l = l < 0 ? 0 : l;
  CHECK_THROWS_AS(side_classifier(informative, one_sided), InvalidInputError);
}

// --- 0-D persistence and soft Voronoi (tab:ph-diagnostic, tab:information-compression) ---

namespace {
// A path graph 0 - 1 - ... - (n-1) with unit edge lengths.
pr::EdgeGraph path_graph(int n) {
  pr::EdgeGraph graph;
  graph.offsets.push_back(0);
  for (int v = 0; v < n; ++v) {
    if (v > 0) {
      graph.neighbors.push_back(v - 1);
      graph.lengths.push_back(1.0);
    }
    if (v + 1 < n) {
      graph.neighbors.push_back(v + 1);
      graph.lengths.push_back(1.0);
    }
    graph.offsets.push_back(static_cast<int>(graph.neighbors.size()));
  }
  return graph;
}
}  // namespace

TEST_CASE(
    "0-D persistence: one basin has total persistence 0, two basins the barrier above the higher minimum") {
  const pr::EdgeGraph graph = path_graph(7);
  pr::Vec single(7);
  single << 5, 4, 3, 0, 1, 2, 6;  // one minimum: every vertex joins the same component
  CHECK(pr::total_persistence(pr::zero_dimensional_persistence(graph, single)) == 0.0);
  pr::Vec two(7);
  two << 3, 1, 2, 7, 0.5, 4, 6;  // minima 1 (vertex 1) and 0.5 (vertex 4) separated by the barrier 7
  const auto pairs = pr::zero_dimensional_persistence(graph, two);
  // The younger basin (born at 1) dies at 7: persistence 6; everything else pairs at zero length.
  CHECK(pr::total_persistence(pairs) == doctest::Approx(6.0));
  int essential = 0;
  for (const auto& p : pairs) essential += std::isinf(p.death) ? 1 : 0;
  CHECK(essential == 1);
  CHECK(pairs.size() == 7);  // one pair per vertex: n − 1 merges/zero pairs + 1 essential
  // Invariance under a monotone increasing transform of the values (order only matters), up to scale.
  CHECK(pr::total_persistence(pr::zero_dimensional_persistence(graph, (2.0 * two.array() + 1.0).matrix())) ==
        doctest::Approx(12.0));
  CHECK_THROWS_AS(pr::zero_dimensional_persistence(graph, pr::Vec::Zero(3)), pr::InvalidInputError);
}

TEST_CASE("soft Voronoi: a hard assignment has entropy 0 and margin 1, equal responses entropy log k") {
  pr::Mat hard(3, 4);
  hard << 0, 5, 5, 5,  //
      5, 0, 5, 5,      //
      5, 5, 5, 0;
  const auto sharp = pr::soft_voronoi_stats(hard, 0.01, false);
  CHECK(sharp.mean_entropy == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(sharp.mean_margin == doctest::Approx(1.0));
  const pr::Mat equal = pr::Mat::Constant(5, 4, 0.3);
  const auto flat = pr::soft_voronoi_stats(equal, 0.01, false);
  CHECK(flat.mean_entropy == doctest::Approx(std::log(4.0)));
  CHECK(flat.mean_margin == doctest::Approx(0.0));
  CHECK(pr::soft_voronoi_stats(equal, 0.01, true).mean_entropy == doctest::Approx(1.0));
  // Raising the temperature spreads the assignment: entropy grows, the margin shrinks.
  const auto warm = pr::soft_voronoi_stats(hard, 5.0, false);
  CHECK(warm.mean_entropy > sharp.mean_entropy);
  CHECK(warm.mean_margin < sharp.mean_margin);
  CHECK_THROWS_AS(pr::soft_voronoi_stats(hard, 0.0, false), pr::InvalidInputError);
}

// --- mesh-quality proxies (tab:mechanism-probes) ---
#include "diagnostics/mesh_quality.h"

namespace {
// Unit-edge equilateral triangular lattice: the sheared grid with the short diagonals.
pr::TriMesh equilateral_lattice(int nx, int ny) {
  pr::TriMesh mesh;
  mesh.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.V.row(j * (nx + 1) + i) << i + 0.5 * j, j * std::sqrt(3.0) / 2.0, 0;
  mesh.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      mesh.F.row(f++) << a, b, c;
      mesh.F.row(f++) << b, d, c;
    }
  return mesh;
}
}  // namespace

TEST_CASE("vertex_quality: equilateral lattice is ideal in the interior") {
  const int n = 6;
  const pr::VertexQuality q = vertex_quality(equilateral_lattice(n, n));
  for (int v = 0; v < q.aspect_ratio.size(); ++v) CHECK(q.aspect_ratio[v] == doctest::Approx(1.0));
  const int interior = 3 * (n + 1) + 3;
  CHECK(q.valence_deviation[interior] == 0.0);
  CHECK(q.edge_length_cv[interior] == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(q.vertex_area[interior] == doctest::Approx(std::sqrt(3.0) / 2.0));  // 6 faces of √3/4, a third each
  CHECK(q.valence_deviation[0] == 4.0);                                     // corner (0,0): 2 neighbours
  CHECK(q.vertex_area.sum() == doctest::Approx(2 * n * n * std::sqrt(3.0) / 4.0));
}

TEST_CASE("vertex_quality: right-isosceles grid has the closed-form proxies") {
  const int n = 4;
  const pr::VertexQuality q = vertex_quality(pr::test::grid(n, n));
  const int interior = 2 * (n + 1) + 2;
  // Every face: legs 1, hypotenuse √2, area 1/2 → √2 (2 + √2) / (4√3 · ½) = (√2 + 1)/√3.
  CHECK(q.aspect_ratio[interior] == doctest::Approx((std::sqrt(2.0) + 1.0) / std::sqrt(3.0)));
  CHECK(q.valence_deviation[interior] == 0.0);
  // Four unit edges and two diagonals of √2.
  const double mean = (4.0 + 2.0 * std::sqrt(2.0)) / 6.0;
  const double sd = std::sqrt((4.0 + 2.0 * 2.0) / 6.0 - mean * mean);
  CHECK(q.edge_length_cv[interior] == doctest::Approx(sd / mean));
  CHECK(q.vertex_area[interior] == doctest::Approx(1.0));  // 6 faces of ½, a third each
  pr::TriMesh degenerate = pr::test::grid(1, 1);
  degenerate.V.row(3) = degenerate.V.row(0);
  CHECK_THROWS_AS(vertex_quality(degenerate), pr::InvalidInputError);
}

TEST_CASE("pearson_correlation: signs, invariance, constant and by-hand value") {
  pr::Vec x(5), y(5);
  x << 1, 2, 3, 4, 5;
  y << 2, 1, 4, 3, 5;
  // Σdx·dy = 8, Σdx² = Σdy² = 10.
  CHECK(pr::pearson_correlation(x, y) == doctest::Approx(0.8));
  CHECK(pr::pearson_correlation(x, (3.0 * x.array() + 1.0).matrix()) == doctest::Approx(1.0));
  CHECK(pr::pearson_correlation(x, (-x).eval()) == doctest::Approx(-1.0));
  CHECK(pr::pearson_correlation(x, pr::Vec::Constant(5, 2.0)) == 0.0);
  CHECK_THROWS_AS(pr::pearson_correlation(x, pr::Vec::Zero(4)), pr::InvalidInputError);
}
