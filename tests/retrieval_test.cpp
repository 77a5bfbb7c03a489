#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "core/errors.h"
#include "core/rng.h"
#include "retrieval/metrics.h"
#include "retrieval/nearest.h"

using pr::Mat;

namespace {

// Six shapes, classes A = {0,1,2}, B = {3,4}, C = {5} (a singleton, R = 0, skipped).
Mat hand_distances() {
  Mat d = Mat::Zero(6, 6);
  auto set = [&](int i, int j, double v) { d(i, j) = d(j, i) = v; };
  set(0, 1, 0.10);
  set(0, 2, 0.50);
  set(0, 3, 0.30);
  set(0, 4, 0.60);
  set(0, 5, 0.90);
  set(1, 2, 0.40);
  set(1, 3, 0.20);
  set(1, 4, 0.70);
  set(1, 5, 0.80);
  set(2, 3, 0.35);
  set(2, 4, 0.25);
  set(2, 5, 0.45);
  set(3, 4, 0.50);
  set(3, 5, 0.15);
  set(4, 5, 0.55);
  return d;
}
const std::vector<int> kHandLabels = {0, 0, 0, 1, 1, 2};

}  // namespace

TEST_CASE("mAP and top-1 on a hand-computed example") {
  // Rankings (query excluded), relevant items marked *:
  //  q0 (R=2): 1* .10, 3 .30, 2* .50, 4, 5        AP = (1/1 + 2/3)/2 = 5/6      top-1 hit
  //  q1 (R=2): 0* .10, 3 .20, 2* .40, 4, 5        AP = (1/1 + 2/3)/2 = 5/6      top-1 hit
  //  q2 (R=2): 4 .25, 3 .35, 1* .40, 5 .45, 0* .50 AP = (1/3 + 2/5)/2 = 11/30   miss
  //  q3 (R=1): 5 .15, 1 .20, 0 .30, 2 .35, 4* .50  AP = 1/5                     miss
  //  q4 (R=1): 2 .25, 3* .50                       AP = 1/2                     miss
  //  q5: singleton class, skipped.
  //  mAP = (25 + 25 + 11 + 6 + 15)/30 / 5 = 82/150; top-1 = 2/5.
  const pr::RetrievalScores s = pr::evaluate_retrieval(hand_distances(), kHandLabels);
  CHECK(s.map == doctest::Approx(82.0 / 150.0).epsilon(1e-12));
  CHECK(s.top1 == doctest::Approx(0.4).epsilon(1e-12));
  REQUIRE(s.average_precision.size() == 6);
  CHECK(s.average_precision[0] == doctest::Approx(5.0 / 6.0));
  CHECK(s.average_precision[1] == doctest::Approx(5.0 / 6.0));
  CHECK(s.average_precision[2] == doctest::Approx(11.0 / 30.0));
  CHECK(s.average_precision[3] == doctest::Approx(0.2));
  CHECK(s.average_precision[4] == doctest::Approx(0.5));
  CHECK(std::isnan(s.average_precision[5]));
}

TEST_CASE("the query is excluded from its own ranking whatever its diagonal value") {
  Mat d = hand_distances();
  const double reference = pr::evaluate_retrieval(d, kHandLabels).map;
  d.diagonal().setConstant(-1.0);  // would rank the query first if it were not excluded
  CHECK(pr::evaluate_retrieval(d, kHandLabels).map == reference);
  d.diagonal().setConstant(10.0);  // would rank it last
  CHECK(pr::evaluate_retrieval(d, kHandLabels).map == reference);
}

TEST_CASE("ties are broken by the lower shape index") {
  Mat d = Mat::Zero(3, 3);
  d(0, 1) = d(1, 0) = 0.5;
  d(0, 2) = d(2, 0) = 0.5;
  d(1, 2) = d(2, 1) = 0.9;
  // Query 0 sees shapes 1 and 2 at the same distance: 1 ranks first.
  const auto relevant_first = pr::evaluate_retrieval(d, {0, 0, 1});
  CHECK(relevant_first.average_precision[0] == doctest::Approx(1.0));
  const auto relevant_second = pr::evaluate_retrieval(d, {0, 1, 0});
  CHECK(relevant_second.average_precision[0] == doctest::Approx(0.5));
  // Same input, same answer.
  CHECK(pr::evaluate_retrieval(d, {0, 1, 0}).map == relevant_second.map);
}

TEST_CASE("perfectly clustered codes give mAP 1 and top-1 1") {
  Mat codes(6, 3);
  codes << 1, 0.01, 0, 2, 0.03, 0, 1, -0.02, 0.01,  //
      0, 1, 0.02, 0, 3, -0.01, 0.01, 0, 5;          // class 0: x-axis, class 1: y-axis, class 2: z
  const Mat d = pr::cosine_distance_matrix(codes);
  const auto s = pr::evaluate_retrieval(d, {0, 0, 0, 1, 1, 2});
  CHECK(s.map == doctest::Approx(1.0));
  CHECK(s.top1 == doctest::Approx(1.0));
}

TEST_CASE("cosine distance: parallel 0, orthogonal 1, opposite 2, zero rows 1") {
  Mat codes(5, 3);
  codes << 1, 2, 3,  //
      3, 6, 9,       // parallel to row 0
      -2, 1, 0,      // orthogonal to row 0
      -1, -2, -3,    // opposite to row 0
      0, 0, 0;
  const Mat d = pr::cosine_distance_matrix(codes);
  CHECK(d(0, 1) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(d(0, 2) == doctest::Approx(1.0));
  CHECK(d(0, 3) == doctest::Approx(2.0));
  CHECK(d(4, 0) == doctest::Approx(1.0));
  CHECK(d(4, 4) == 0.0);
  CHECK(d.allFinite());
  CHECK((d - d.transpose()).norm() == 0.0);
  CHECK(d.minCoeff() >= 0.0);
}

TEST_CASE("fusion is scale-free and weights each matrix by its median") {
  Mat a(3, 3), b(3, 3);
  a << 0, 1, 2, 1, 0, 3, 2, 3, 0;  // off-diagonal median 2
  b << 0, 4, 4, 4, 0, 8, 4, 8, 0;  // off-diagonal median 4
  const Mat fused = pr::fuse_distances({a, b}, {1.0, 0.5});
  CHECK(fused(0, 2) == doctest::Approx(2.0 / 2.0 + 0.5 * 4.0 / 4.0));
  CHECK(fused(1, 2) == doctest::Approx(3.0 / 2.0 + 0.5 * 8.0 / 4.0));
  const Mat rescaled = pr::fuse_distances({a * 10.0, b * 0.1}, {1.0, 0.5});
  CHECK((rescaled - fused).norm() == doctest::Approx(0.0).epsilon(1e-12));
  CHECK_THROWS(pr::fuse_distances({a}, {1.0, 2.0}));
}

TEST_CASE("bad input is rejected") {
  CHECK_THROWS(pr::evaluate_retrieval(Mat::Zero(3, 2), {0, 0, 1}));
  CHECK_THROWS(pr::evaluate_retrieval(Mat::Zero(3, 3), {0, 0}));
}

TEST_CASE(
    "exact_nearest_rows: the argmin of a hand-made case, ties to the lowest index, equal to brute force") {
  Mat candidates(4, 2), queries(3, 2);
  candidates << 0, 0, 1, 0, 1, 0, 5, 5;
  queries << 0.9, 0.1, 4, 4, -1, 0;
  CHECK(pr::exact_nearest_rows(queries, candidates) == std::vector<int>{1, 3, 0});
  // Unstructured points with exact duplicates, large enough for the clustered path.
  pr::Rng rng(43);
  Mat cloud(1200, 6), probes(300, 6);
  for (Eigen::Index i = 0; i < cloud.size(); ++i) cloud.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < probes.size(); ++i) probes.data()[i] = rng.normal();
  cloud.row(1100) = cloud.row(7);
  cloud.row(900) = cloud.row(7);
  probes.row(5) = cloud.row(7);
  pr::NearestRowsStats stats;
  const std::vector<int> found = pr::exact_nearest_rows(probes, cloud, &stats);
  CHECK(stats.clusters > 0);
  CHECK(found == pr::brute_force_nearest_rows(probes, cloud));
  CHECK(found[5] == 7);
  CHECK_THROWS_AS(pr::exact_nearest_rows(queries, Mat(0, 2)), pr::InvalidInputError);
  CHECK_THROWS_AS(pr::exact_nearest_rows(queries, Mat(4, 3)), pr::InvalidInputError);
}
