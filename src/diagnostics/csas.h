#pragma once
// Cross-Shape Alignment Score (CSAS, paper "Descriptor–Solver Compatibility", tab:csas-extended):
// how well the descriptor coordinates of one shape are a linear function of those of another at
// ground-truth corresponding vertices — the comparability a functional-map solver assumes.
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "core/types.h"
#include "diagnostics/ridge.h"

namespace pr {

struct CsasOptions {
  // Ridge weight in the per-row-mean objective on standardised channels (ridge.h): shrinks unit-
  // variance channels by ~0.1%, a stabiliser for the strongly collinear HKS/WKS channel blocks
  // rather than a prior (≈ sklearn Ridge(alpha=1) at n ≈ 1000 training pairs). The paper gives none.
  double lambda = 1e-3;
  // Share of corresponding pairs used to fit the map; the rest is held out. Half/half: FAUST-Reg has
  // 6890 pairs, so both halves are ≫ the d_x·d_y map parameters. The paper gives no split.
  double train_fraction = 0.5;
  std::uint64_t seed = kDefaultSeed;  // pr::Rng permutation of the corresponding pairs
  RidgeOptions ridge;
};

struct CsasResult {
  // Held-out metrics (paper tab:csas-extended columns), all on standardised channels:
  double direct_cosine = 0.0;      // mean cos(x̃_i, ỹ_c(i)) without a map; NaN if d_x ≠ d_y
  double csas_r2 = 0.0;            // pooled held-out R² of the ridge map (ridge.h r_squared)
  double relative_residual = 0.0;  // ‖Ŷ − Ỹ‖_F / ‖Ỹ‖_F over held-out pairs
  double nn_accuracy = 0.0;        // fraction of held-out i whose mapped ŷ_i has c(i) as exact NN
  double train_r2 = 0.0;           // the same R² on the training pairs (overfitting check)
  int train_pairs = 0;
  int test_pairs = 0;
  int ridge_iterations = 0;
};

// source_desc: n_s × d_x, target_desc: n_t × d_y, correspondence[i] = target vertex of source vertex
// i or −1 (size n_s; at least 2 valid pairs). Conventions, each open in the paper:
//  - split: pr::Rng(seed) permutation of the valid pairs, first round(train_fraction·n) train (≥1 each);
//  - standardisation: each shape's channels z-scored with the mean/std of its own training rows (the
//    descriptors are compared as the solver receives them per shape; no cross-shape statistics);
//  - direct cosine: per held-out pair on those z-scored vectors (raw positive descriptors such as HKS
//    would score ≈1 from their common offset alone); a zero vector contributes cosine 0;
//  - NN accuracy: candidates are ALL target vertices (z-scored), Euclidean, exact vertex hit, lowest
//    index wins ties — the paper's values (0.001–0.075) are only plausible for exact hits.
CsasResult csas(const Mat& source_desc, const Mat& target_desc, const std::vector<int>& correspondence,
                const CsasOptions& options = {});

}  // namespace pr
