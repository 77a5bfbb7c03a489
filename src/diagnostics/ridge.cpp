#include "diagnostics/ridge.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/library_log.h"
#include "core/parallel.h"

namespace pr {

Standardizer fit_standardizer(const Mat& X) {
  if (X.rows() == 0) throw InvalidInputError("fit_standardizer: no rows to fit the channel statistics on");
  Standardizer s;
  s.mean = X.colwise().mean().transpose();
  s.scale.resize(X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const double var = (X.col(j).array() - s.mean(j)).square().mean();
    s.scale(j) = var > 0.0 ? std::sqrt(var) : 1.0;
  }
  return s;
}

Mat standardize(const Standardizer& standardizer, const Mat& X) {
  if (X.cols() != standardizer.mean.size())
    throw InvalidInputError("standardize: " + std::to_string(X.cols()) + " columns, standardiser fitted on " +
                            std::to_string(standardizer.mean.size()));
  return (X.rowwise() - standardizer.mean.transpose()).array().rowwise() /
         standardizer.scale.transpose().array();
}

namespace {

void check_ridge_inputs(const Mat& X, const Mat& Y, double lambda) {
  if (X.rows() == 0 || X.rows() != Y.rows())
    throw InvalidInputError("fit_ridge: X has " + std::to_string(X.rows()) + " rows and Y " +
                            std::to_string(Y.rows()) + " (need equal and ≥ 1)");
  if (!(lambda > 0.0) || !std::isfinite(lambda))
    throw InvalidInputError("fit_ridge: lambda must be finite and > 0, got " + std::to_string(lambda));
  if (!X.allFinite() || !Y.allFinite()) throw InvalidInputError("fit_ridge: X or Y contains NaN/Inf");
}

// Centred sufficient statistics of the ridge objective.
struct RidgeStatistics {
  Vec x_mean, y_mean;
  Mat gram;         // XcᵀXc / n
  Mat cross;        // XcᵀYc / n
  double y_energy;  // ‖Yc‖²_F / n
};

RidgeStatistics ridge_statistics(const Mat& X, const Mat& Y) {
  RidgeStatistics s;
  const double n = static_cast<double>(X.rows());
  s.x_mean = X.colwise().mean().transpose();
  s.y_mean = Y.colwise().mean().transpose();
  const Mat Xc = X.rowwise() - s.x_mean.transpose();
  const Mat Yc = Y.rowwise() - s.y_mean.transpose();
  s.gram = (Xc.transpose() * Xc) / n;
  s.cross = (Xc.transpose() * Yc) / n;
  s.y_energy = Yc.squaredNorm() / n;
  return s;
}

// One refinement round of the ridge objective f(V) = tr(VᵀAV) − 2tr(VᵀC) + const in Jacobi-scaled
// coordinates (W = D⁻¹V, A = D⁻¹(G + λI)D⁻¹, C = D⁻¹XcᵀYc/n), expanded around the current iterate V₀
// with the constant f(V₀) dropped:  q(δ) = tr(δᵀ A δ) + tr(g₀ᵀ δ),  g₀ = ∇f(V₀) = 2(A V₀ − C).
// Its values are of the size of the remaining improvement, not of f itself, so the line search is
// not starved by round-off when the fit is nearly exact (R² → 1): iterative refinement.
class RidgeRefinement final : public ceres::FirstOrderFunction {
 public:
  RidgeRefinement(const Mat& A, const Mat& g0) : A_(A), g0_(g0) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::Map<const Mat> delta(parameters, g0_.rows(), g0_.cols());
    const Mat Ad = A_ * delta;
    *cost = (delta.array() * (Ad + g0_).array()).sum();
    if (gradient != nullptr) {
      Eigen::Map<Mat> g(gradient, g0_.rows(), g0_.cols());
      g = 2.0 * Ad + g0_;
    }
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return static_cast<int>(g0_.size()); }

 private:
  const Mat& A_;
  const Mat& g0_;
};

std::string format_g(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace

RidgeModel fit_ridge(const Mat& X, const Mat& Y, double lambda, const RidgeOptions& options) {
  check_ridge_inputs(X, Y, lambda);
  const RidgeStatistics stats = ridge_statistics(X, Y);
  const Eigen::Index dx = X.cols(), dy = Y.cols();
  RidgeModel model;
  model.lambda = lambda;
  model.W = Mat::Zero(dx, dy);
  if (stats.y_energy > 0.0 && dx > 0 && dy > 0) {
    // Jacobi scaling D = √diag(G + λI): the scaled Hessian A has a unit diagonal, so BFGS sees
    // unit-scale channels whatever their units (constant channels get D = √λ).
    const Vec d = (stats.gram.diagonal().array() + lambda).sqrt();
    const Vec d_inv = d.cwiseInverse();
    Mat A = d_inv.asDiagonal() * stats.gram * d_inv.asDiagonal();
    A.diagonal() += lambda * d_inv.cwiseAbs2();
    const Mat C = d_inv.asDiagonal() * stats.cross;

    // The Hessian is I ⊗ A: output columns decouple. Each column v_j minimises vᵀAv − 2c_jᵀv by
    // Ceres dense BFGS, whose quadratic termination (≈ d_x steps) is insensitive to the collinearity
    // of HKS/WKS channel blocks that makes L-BFGS crawl (cond(A) up to d_x/λ).
    init_library_logging();  // Ceres logs through glog: counted, not printed
    ceres::GradientProblemSolver::Options solver_options;
    solver_options.line_search_direction_type = ceres::BFGS;
    // No Oren–Luenberger rescaling: Ceres applies it to the dense BFGS matrix every step, which
    // discards the curvature BFGS has learned (measured: >3000 instead of ≈160 steps at d_x = 100).
    solver_options.use_approximate_eigenvalue_bfgs_scaling = false;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    // Stop on the gradient only: the cost of a well-fitted quadratic barely changes near the optimum.
    solver_options.function_tolerance = 1e-16;
    solver_options.parameter_tolerance = 1e-16;

    Mat V = Mat::Zero(dx, dy);
    std::vector<int> iterations(static_cast<std::size_t>(dy), 0), rounds(static_cast<std::size_t>(dy), 0);
    parallel_for(static_cast<std::size_t>(dy), [&](std::size_t column) {
      const auto j = static_cast<Eigen::Index>(column);
      const Mat c = C.col(j);
      const double target = options.relative_tolerance * c.norm();  // on ‖A v − c‖
      Mat v = Mat::Zero(dx, 1);
      int remaining = options.max_iterations;
      ceres::GradientProblemSolver::Options column_options = solver_options;
      for (int round = 0; round < options.max_refinements && remaining > 0; ++round) {
        const Mat g0 = 2.0 * (A * v - c);
        const double sigma = g0.norm();
        if (sigma <= 2.0 * target) break;
        // δ = σu keeps u and q(σu)/σ² of order 1: Ceres's line search refuses steps below an
        // absolute size, which the last digits of the fit would otherwise need.
        const Mat g0_unit = g0 / sigma;
        const ceres::GradientProblem problem(new RidgeRefinement(A, g0_unit));  // takes ownership
        Mat u = Mat::Zero(dx, 1);
        column_options.max_num_iterations = remaining;
        column_options.gradient_tolerance = target / (sigma * std::sqrt(static_cast<double>(dx)));
        ceres::GradientProblemSolver::Summary summary;
        ceres::Solve(column_options, problem, u.data(), &summary);
        const int used = std::max(static_cast<int>(summary.iterations.size()) - 1, 0);
        iterations[column] += used;
        rounds[column] += 1;
        remaining -= std::max(used, 1);
        v += sigma * u;
      }
      V.col(j) = v;
    });
    for (Eigen::Index j = 0; j < dy; ++j) {
      const auto column = static_cast<std::size_t>(j);
      model.iterations += iterations[column];
      model.refinements = std::max(model.refinements, rounds[column]);
      const double column_norm = C.col(j).norm();
      const double residual = (A * V.col(j) - C.col(j)).norm();
      if (!(residual <= options.relative_tolerance * column_norm))
        throw NumericalError("fit_ridge: Ceres BFGS stopped at relative normal-equation residual " +
                             format_g(residual / column_norm) + " > tolerance " +
                             format_g(options.relative_tolerance) + " for output column " +
                             std::to_string(j) + " after " + std::to_string(iterations[column]) +
                             " iterations");
    }
    const double c_norm = C.norm();
    model.relative_residual = c_norm > 0.0 ? (A * V - C).norm() / c_norm : 0.0;
    model.W = d_inv.asDiagonal() * V;
  }
  model.bias = stats.y_mean - model.W.transpose() * stats.x_mean;
  return model;
}

RidgeModel fit_ridge_closed_form(const Mat& X, const Mat& Y, double lambda) {
  check_ridge_inputs(X, Y, lambda);
  const RidgeStatistics stats = ridge_statistics(X, Y);
  Mat A = stats.gram;
  A.diagonal().array() += lambda;
  RidgeModel model;
  model.lambda = lambda;
  model.W = A.ldlt().solve(stats.cross);
  model.bias = stats.y_mean - model.W.transpose() * stats.x_mean;
  return model;
}

Mat predict(const RidgeModel& model, const Mat& X) {
  if (X.cols() != model.W.rows())
    throw InvalidInputError("predict: X has " + std::to_string(X.cols()) + " columns, the map expects " +
                            std::to_string(model.W.rows()));
  return (X * model.W).rowwise() + model.bias.transpose();
}

double r_squared(const Mat& Y_true, const Mat& Y_pred) {
  if (Y_true.rows() != Y_pred.rows() || Y_true.cols() != Y_pred.cols() || Y_true.size() == 0)
    throw InvalidInputError("r_squared: prediction is " + std::to_string(Y_pred.rows()) + "x" +
                            std::to_string(Y_pred.cols()) + ", truth " + std::to_string(Y_true.rows()) + "x" +
                            std::to_string(Y_true.cols()) + " (need equal, non-empty)");
  const double ss_res = (Y_true - Y_pred).squaredNorm();
  const double ss_tot = (Y_true.rowwise() - Y_true.colwise().mean()).squaredNorm();
  if (!(ss_tot > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - ss_res / ss_tot;
}

}  // namespace pr
