#pragma once
// Ridge-linear maps fitted with Ceres (BFGS line search on an analytic gradient), plus the per-channel
// standardisation and R² shared by the CSAS, moment-compression and side diagnostics.
#include "core/types.h"

namespace pr {

// Per-channel affine standardisation (x − mean) / scale, fitted on one set of rows.
struct Standardizer {
  Vec mean;   // per column
  Vec scale;  // per column population std; 1 where the std is 0 so a constant channel maps to 0
};

// Population (1/n) mean and std of each column of X; throws InvalidInputError on an empty X.
Standardizer fit_standardizer(const Mat& X);
Mat standardize(const Standardizer& standardizer, const Mat& X);

struct RidgeOptions {
  int max_iterations = 2000;  // Ceres BFGS iterations per output column (needs ≈ d_x)
  // Converged when every output column's relative normal-equation residual ‖Av − c‖ / ‖c‖
  // (Jacobi-scaled, see fit_ridge) is ≤ this; checked after Ceres returns, else NumericalError (a
  // half-fitted map would corrupt a table silently). Error in W ≲ cond(A)·tolerance: tight on purpose.
  double relative_tolerance = 1e-12;
  int max_refinements = 8;  // Ceres restarts on the residual problem (see fit_ridge)
};

struct RidgeModel {
  Mat W;     // d_x × d_y
  Vec bias;  // d_y
  double lambda = 0.0;
  int iterations = 0;              // Ceres BFGS iterations, all columns and rounds (0: constant Y)
  int refinements = 0;             // most Ceres solves (refinement rounds) one column needed
  double relative_residual = 0.0;  // final ‖AV − C‖_F / ‖C‖_F
};

// Minimises ‖X W + 1 bᵀ − Y‖²_F / n + λ ‖W‖²_F (bias not penalised; n = rows of X).
// Ceres minimises it on centred data (X − x̄, Y − ȳ; then b = ȳ − Wᵀx̄: same minimiser, bias
// decoupled), in Jacobi-scaled coordinates (W = D⁻¹V, D = √diag(XcᵀXc/n + λI): unit-diagonal
// Hessian), from the exact sufficient statistics XcᵀXc/n and XcᵀYc/n (O(d_x²) per step, not O(n d_x)).
// Output columns decouple and are solved separately (in parallel, deterministically) by Ceres dense
// BFGS; each Ceres solve minimises the objective expanded around the current iterate (iterative
// refinement), so round-off in the cost does not stall the line search when R² → 1.
// Requires λ > 0 (the problem is then strongly convex) and rows(X) == rows(Y) ≥ 1.
RidgeModel fit_ridge(const Mat& X, const Mat& Y, double lambda, const RidgeOptions& options = {});

// Closed-form reference for the same objective: (XcᵀXc/n + λI) W = XcᵀYc/n by LDLᵀ. The cross-check
// for fit_ridge in tests; tables always use the Ceres fit.
RidgeModel fit_ridge_closed_form(const Mat& X, const Mat& Y, double lambda);

Mat predict(const RidgeModel& model, const Mat& X);

// Pooled coefficient of determination 1 − SS_res / SS_tot, both summed over all output columns,
// with SS_tot taken around each column's own mean over the evaluated rows (so equal-variance
// columns weigh equally, as after standardisation; differs from sklearn's uniform average only when
// column variances differ). Returns NaN when SS_tot = 0 (constant targets: R² is undefined).
double r_squared(const Mat& Y_true, const Mat& Y_pred);

}  // namespace pr
