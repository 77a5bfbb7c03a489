#pragma once
// Left/right side proxy (paper tab:symmetry-side and the "symmetry seed curve" probe): does a local
// descriptor carry side information on a mirror-symmetric shape? A linear logistic classifier,
// fitted with Ceres, is trained on some shapes and evaluated on held-out shapes.
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "core/types.h"

namespace pr {

struct LogisticOptions {
  // L2 weight in the mean-log-loss objective (bias unpenalised). 1e-3 keeps the separable case (a
  // descriptor that encodes the side exactly) finite while barely shrinking unit-variance weights;
  // the paper gives none.
  double lambda = 1e-3;
  // Weight each class by 1/(2 n_class) (sklearn class_weight="balanced") so the 0.5 threshold targets
  // the balanced accuracy the paper reports even when one side has more vertices.
  bool balance_classes = true;
  int max_iterations = 2000;
  double gradient_tolerance = 1e-7;  // on ‖∇f‖₂ of the objective (a mean loss, O(1) at w = 0)
};

struct LogisticModel {
  Vec weights;
  double bias = 0.0;
  int iterations = 0;
  double gradient_norm = 0.0;
};

// Minimises Σ ω_i log(1 + exp(−s_i (x_iᵀw + b))) / Σ ω_i + λ‖w‖² with s_i = ±1 from labels (0 → −1,
// 1 → +1) by Ceres L-BFGS with the analytic gradient. Needs both classes; throws NumericalError if the
// gradient tolerance is not reached.
LogisticModel fit_logistic(const Mat& X, const std::vector<int>& labels01,
                           const LogisticOptions& options = {});
Vec decision_scores(const LogisticModel& model, const Mat& X);  // x_iᵀw + b (> 0 predicts class 1)

// Rank-based ROC-AUC (Mann–Whitney U / (n₁ n₀), tied scores get their average rank). Labels 0/1;
// throws InvalidInputError when a class is absent (AUC undefined).
double roc_auc(const Vec& scores, const std::vector<int>& labels01);
// ½ (TPR + TNR) of 0/1 predictions; throws InvalidInputError when a class is absent from labels.
double balanced_accuracy(const std::vector<int>& predicted01, const std::vector<int>& labels01);

// −1 / 0 / +1 from a signed side coordinate (e.g. distance to the median plane): |c| ≤ margin → 0.
std::vector<int> side_labels_from_coordinate(const Vec& signed_coordinate, double margin);

struct SideOptions {
  LogisticOptions logistic;
  // Shapes are split into folds (each held out once, trained on the others): 0 or ≥ #shapes means
  // leave-one-shape-out, the default, so every shape is scored by a model that never saw it, and
  // the per-shape mean ± std in tab:symmetry-side is over all shapes.
  int folds = 0;
  std::uint64_t seed = kDefaultSeed;  // fold assignment (if folds > 0) and training-row subsampling
  // Labelled training rows drawn per training shape (0 = all): bounds the fit cost on 6890-vertex
  // meshes; a pr::Rng(seed).split(shape) sample, so it does not depend on the fold.
  int max_train_rows_per_shape = 0;
};

struct SideResult {
  Vec balanced_accuracy;  // per shape, predicted side = sign of the score (> 0 → +1)
  Vec auc;                // per shape
  double balanced_accuracy_mean = 0.0, balanced_accuracy_std = 0.0;
  double auc_mean = 0.0, auc_std = 0.0;  // std: population (÷ #shapes, numpy's default)
  std::vector<int> fold_of_shape;
  std::vector<int> test_vertices;  // labelled (±1) vertices scored per shape
};

// descriptors_per_shape[s]: #V_s × d (same d for all shapes); side_labels[s]: −1/0/+1 per vertex,
// 0 = near the median plane, dropped from training and testing. Standardisation (z-score) is fitted
// on each fold's training rows and applied to its held-out shapes. Needs ≥ 2 shapes, each with both
// sides labelled. Folds are fitted in parallel; the result does not depend on the thread count.
SideResult side_classifier(const std::vector<Mat>& descriptors_per_shape,
                           const std::vector<std::vector<int>>& side_labels, const SideOptions& options = {});

}  // namespace pr
