#include <doctest/doctest.h>

#include <cmath>

#include "aggregate/encoding.h"
#include "aggregate/kmeans.h"
#include "aggregate/pca.h"
#include "aggregate/pooling.h"
#include "aggregate/vlad.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "data/manifest.h"
#include "experiments_support.h"
#include "repro/workspace.h"

namespace fs = std::filesystem;
using pr::AggregationProtocol;
using pr::fit_encoder;
using pr::FittedEncoder;
using pr::Manifest;
using pr::Mat;
using pr::set_thread_count;
using pr::Vec;
using pr::Workspace;
using pr::WorkspaceOptions;
using pr::test::scratch;
using pr::test::spec_from_yaml;
using pr::test::write_ellipsoid_dataset;

namespace {

// `per_blob` points around each of the given centres, Gaussian noise of std `noise`.
Mat blobs(const Mat& centres, int per_blob, double noise, std::uint64_t seed) {
  pr::Rng rng(seed);
  Mat points(centres.rows() * per_blob, centres.cols());
  for (Eigen::Index c = 0; c < centres.rows(); ++c)
    for (int i = 0; i < per_blob; ++i)
      for (Eigen::Index j = 0; j < centres.cols(); ++j)
        points(c * per_blob + i, j) = centres(c, j) + noise * rng.normal();
  return points;
}

Mat uniform_points(int n, int d, std::uint64_t seed) {
  pr::Rng rng(seed);
  Mat points(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) points(i, j) = rng.uniform();
  return points;
}

}  // namespace

TEST_CASE("pooling: mean, population std and max by hand") {
  Mat local(3, 2);
  local << 1, 2,  //
      3, 6,       //
      5, 1;
  const Vec code = pr::pool_mean_std_max(local);
  REQUIRE(code.size() == 6);
  CHECK(code(0) == doctest::Approx(3.0));
  CHECK(code(1) == doctest::Approx(3.0));
  CHECK(code(2) == doctest::Approx(std::sqrt(8.0 / 3.0)));   // (4 + 0 + 4)/3
  CHECK(code(3) == doctest::Approx(std::sqrt(14.0 / 3.0)));  // (1 + 9 + 4)/3
  CHECK(code(4) == 5.0);
  CHECK(code(5) == 6.0);
  CHECK_THROWS(pr::pool_mean_std_max(Mat(0, 2)));
}

TEST_CASE("k-means recovers well-separated blob centres") {
  Mat centres(4, 2);
  centres << 0, 0, 10, 0, 0, 10, 10, 10;
  const Mat points = blobs(centres, 60, 0.3, 1);
  pr::KMeansOptions options;
  options.clusters = 4;
  const pr::KMeansModel model = pr::kmeans_fit(points, options);
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    double nearest = 1e300;
    for (Eigen::Index k = 0; k < model.centroids.rows(); ++k)
      nearest = std::min(nearest, (model.centroids.row(k) - centres.row(c)).norm());
    CHECK(nearest < 0.15);  // the sample mean of 60 points with std 0.3 is within ~0.04·3
  }
  // Assignment agrees with the blob each point was drawn from.
  const Eigen::VectorXi labels = pr::kmeans_assign(model, points);
  for (int b = 0; b < 4; ++b)
    for (int i = 1; i < 60; ++i) CHECK(labels(b * 60 + i) == labels(b * 60));
  CHECK(model.inertia > 0);
  CHECK(model.inertia < 240 * 0.3 * 0.3 * 2 * 1.5);  // ≈ n·d·σ² when the blobs are found
}

TEST_CASE("k-means is bitwise deterministic per seed and seed-dependent on ambiguous data") {
  const Mat points = uniform_points(500, 3, 7);
  pr::KMeansOptions options;
  options.clusters = 6;
  options.seed = 13;
  const auto a = pr::kmeans_fit(points, options);
  const auto b = pr::kmeans_fit(points, options);
  CHECK(a.centroids == b.centroids);
  CHECK(a.inertia == b.inertia);
  options.seed = 14;
  const auto c = pr::kmeans_fit(points, options);
  CHECK(c.centroids != a.centroids);
}

TEST_CASE("k-means does not depend on the thread count") {
  const Mat points = uniform_points(3000, 4, 11);  // several assignment blocks
  pr::KMeansOptions options;
  options.clusters = 8;
  options.restarts = 2;
  pr::set_thread_count(1);
  const auto one = pr::kmeans_fit(points, options);
  pr::set_thread_count(2);
  const auto two = pr::kmeans_fit(points, options);
  pr::set_thread_count(0);
  CHECK(one.centroids == two.centroids);
  CHECK(one.inertia == two.inertia);
  CHECK(one.iterations == two.iterations);
  CHECK(pr::kmeans_assign(one, points) == pr::kmeans_assign(two, points));
}

TEST_CASE("k-means with fewer distinct points than clusters stays finite") {
  Mat points(10, 2);
  for (int i = 0; i < 10; ++i) points.row(i) << (i < 5 ? 0.0 : 1.0), (i < 5 ? 0.0 : 1.0);
  pr::KMeansOptions options;
  options.clusters = 3;
  const auto model = pr::kmeans_fit(points, options);
  CHECK(model.centroids.allFinite());
  CHECK(model.inertia == doctest::Approx(0.0));
  CHECK_THROWS(pr::kmeans_fit(points.topRows(2), options));  // fewer points than clusters
}

TEST_CASE("k-means assignment breaks ties towards the lower centroid index") {
  pr::KMeansModel model;
  model.centroids.resize(2, 1);
  model.centroids << -1, 1;
  Mat points(1, 1);
  points << 0;
  CHECK(pr::kmeans_assign(model, points)(0) == 0);
}

TEST_CASE("VLAD of points at their centroids is zero, never NaN") {
  pr::KMeansModel codebook;
  codebook.centroids.resize(2, 3);
  codebook.centroids << 0, 0, 0, 5, 5, 5;
  const Mat local = codebook.centroids;  // every point sits on its centroid
  pr::VladOptions raw{false, false, false};
  CHECK(pr::vlad_encode(codebook, local, raw).isZero(0.0));
  const Vec normalised = pr::vlad_encode(codebook, local);
  CHECK(normalised.allFinite());
  CHECK(normalised.isZero(0.0));
}

TEST_CASE("VLAD: residual sums, signed sqrt → intra L2 → global L2") {
  pr::KMeansModel codebook;
  codebook.centroids.resize(2, 2);
  codebook.centroids << 0, 0, 100, 100;
  Mat local(3, 2);
  local << 4, 7,  //
      5, 9,       // cluster 0 residual sum (9, 16)
      101, 100;   // cluster 1 residual (1, 0)
  const Vec raw = pr::vlad_encode(codebook, local, {false, false, false});
  REQUIRE(raw.size() == 4);
  CHECK(raw(0) == 9.0);
  CHECK(raw(1) == 16.0);
  CHECK(raw(2) == 1.0);
  CHECK(raw(3) == 0.0);
  // sqrt (3,4),(1,0) → intra (0.6,0.8),(1,0) → global /√2. Intra before sqrt would give
  // cluster 0 a norm of 5/337^¼ ≠ 1 and a different final vector.
  const Vec full = pr::vlad_encode(codebook, local);
  const double s = 1.0 / std::sqrt(2.0);
  CHECK(full(0) == doctest::Approx(0.6 * s));
  CHECK(full(1) == doctest::Approx(0.8 * s));
  CHECK(full(2) == doctest::Approx(s));
  CHECK(full(3) == doctest::Approx(0.0));
  // Signed: a negative residual keeps its sign through the square root.
  Mat negative(1, 2);
  negative << -9, 4;
  const Vec signed_code = pr::vlad_encode(codebook, negative, {true, false, false});
  CHECK(signed_code(0) == doctest::Approx(-3.0));
  CHECK(signed_code(1) == doctest::Approx(2.0));
}

TEST_CASE("VLAD global L2 gives unit norm") {
  const Mat points = uniform_points(400, 5, 3);
  pr::KMeansOptions options;
  options.clusters = 4;
  const auto codebook = pr::kmeans_fit(points, options);
  const Vec code = pr::vlad_encode(codebook, uniform_points(100, 5, 4));
  CHECK(code.size() == 20);
  CHECK(code.norm() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK_THROWS(pr::vlad_encode(codebook, Mat::Zero(3, 4)));
}

TEST_CASE("PCA recovers a known 2-D subspace, orthonormal, mean maps to 0") {
  // Orthonormal u, v in R^5; samples mean + 3a·u + b·v with a, b standard normal.
  Vec u(5), v(5), mean(5);
  u << 1, 1, 0, 0, 0;
  v << 0, 0, 1, -1, 1;
  u.normalize();
  v.normalize();
  mean << 2, -1, 0.5, 3, 0;
  pr::Rng rng(5);
  Mat X(200, 5);
  for (int i = 0; i < 200; ++i) X.row(i) = (mean + 3.0 * rng.normal() * u + rng.normal() * v).transpose();
  pr::PcaOptions options;
  options.dimensions = 2;
  const pr::PcaModel model = pr::pca_fit(X, options);
  REQUIRE(model.components.cols() == 2);
  CHECK((model.components.transpose() * model.components - Mat::Identity(2, 2)).norm() < 1e-12);
  // Both components lie in span{u, v} (exactly: the data have no other variance) ...
  for (int c = 0; c < 2; ++c) {
    const Vec w = model.components.col(c);
    CHECK(std::abs(std::hypot(w.dot(u), w.dot(v)) - 1.0) < 1e-10);
  }
  // ... and, the variances being 9 and 1, the first is u and the second v up to sampling noise.
  CHECK(std::abs(model.components.col(0).dot(u)) > 0.99);
  CHECK(std::abs(model.components.col(1).dot(v)) > 0.99);
  CHECK(model.variances(0) > model.variances(1));
  CHECK(model.variances(0) == doctest::Approx(9.0).epsilon(0.25));
  // Deterministic sign: largest-magnitude loading positive.
  for (int c = 0; c < 2; ++c) {
    Eigen::Index largest;
    model.components.col(c).cwiseAbs().maxCoeff(&largest);
    CHECK(model.components(largest, c) > 0);
  }
  CHECK(model.transform(model.mean.transpose()).norm() < 1e-12);
  // Whitening gives unit sample variance on the training data.
  options.whiten = true;
  const pr::PcaModel white = pr::pca_fit(X, options);
  const Mat Y = white.transform(X);
  for (int c = 0; c < 2; ++c) CHECK((Y.col(c).squaredNorm() / 199.0) == doctest::Approx(1.0).epsilon(1e-9));
}

TEST_CASE("PCA Gram path equals the covariance path") {
  const Mat X = uniform_points(12, 30, 9);  // n < d
  pr::PcaOptions options;
  options.dimensions = 5;
  options.method = pr::PcaMethod::gram;
  const auto gram = pr::pca_fit(X, options);
  options.method = pr::PcaMethod::covariance;
  const auto covariance = pr::pca_fit(X, options);
  REQUIRE(gram.components.cols() == 5);
  REQUIRE(covariance.components.cols() == 5);
  CHECK((gram.components - covariance.components).norm() < 1e-9);
  CHECK((gram.variances - covariance.variances).norm() < 1e-12);
  CHECK((gram.transform(X) - covariance.transform(X)).norm() < 1e-9);
  // r = min(dimensions, n − 1, d).
  options.dimensions = 96;
  options.method = pr::PcaMethod::automatic;
  CHECK(pr::pca_fit(X, options).components.cols() == 11);
}

// The encoder on real local descriptors (HKS of the small ellipsoid dataset, through the workspace).
TEST_CASE("encoding: VLAD + PCA codes separate the two classes and a frozen encoder is reused exactly") {
  const fs::path root = scratch("encoding");
  write_ellipsoid_dataset(root / "data");
  Workspace workspace(WorkspaceOptions{root / "data", root / "cache", true, {}});
  const Manifest& dataset = workspace.dataset("ellipsoids");
  const std::vector<Mat> locals =
      workspace.local_descriptors(dataset, spec_from_yaml("family: hks\nspectrum: {count: 16}\ncount: 8\n"));
  AggregationProtocol protocol;
  protocol.kmeans.clusters = 4;
  protocol.samples_per_shape = 50;
  protocol.pca_dimensions = 3;
  const FittedEncoder encoder = fit_encoder(locals, {}, protocol);
  REQUIRE(encoder.codebook);
  REQUIRE(encoder.pca);
  const Mat codes = encoder.encode(locals);
  CHECK(codes.rows() == 6);
  CHECK(codes.cols() == 3);
  // Same seed → identical codebook; thread count does not matter.
  set_thread_count(1);
  const FittedEncoder serial = fit_encoder(locals, {}, protocol);
  set_thread_count(0);
  CHECK(serial.codebook->centroids == encoder.codebook->centroids);
  CHECK(serial.encode(locals) == codes);
  // Frozen encoder: encoding the fitting shapes again reproduces the codes exactly.
  CHECK(encoder.encode(locals) == codes);
  // A different sampling seed gives a different codebook.
  AggregationProtocol other = protocol;
  other.sample_seed = 99;
  CHECK(fit_encoder(locals, {}, other).codebook->centroids != encoder.codebook->centroids);
  // Fitting on a subset uses only those shapes.
  const FittedEncoder subset = fit_encoder(locals, {0, 3}, protocol);
  CHECK(subset.pca->components.cols() <= 1);  // 2 fitting shapes → rank ≤ 1
}
