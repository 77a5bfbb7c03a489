# tab:csas-extended -- Cross-Shape Alignment Score on same-subject pairs (paper, "Descriptor--Solver
# Compatibility"): are a descriptor's coordinates comparable functions across shapes, the
# assumption a functional-map solver makes when it enforces descriptor preservation linearly?
#
# Paper: "CSAS fits a ridge-linear map from source descriptor coordinates to target descriptor
# coordinates on ground-truth corresponding vertices and reports held-out R^2", on 20 FAUST-Reg
# same-subject pairs; columns direct cosine, linear CSAS R^2, relative residual, GT nearest-neighbour
# accuracy. Per pair (src/diagnostics/csas.h, which documents every open convention):
#   - the ground-truth pairs are split pr::Rng(seed) half/half into fit and held-out vertices;
#   - each shape's channels are z-scored with the mean/std of its own fitting rows;
#   - direct cosine: mean cosine of the z-scored source and target vectors of held-out pairs;
#   - CSAS R^2: pooled held-out R^2 of the ridge map (Ceres BFGS, src/diagnostics/ridge.h);
#   - rel. residual: ||Y_hat - Y||_F / ||Y||_F on the held-out pairs;
#   - NN acc.: share of held-out source vertices whose mapped vector's Euclidean nearest target
#     vertex (among ALL target vertices) is exactly the ground-truth one.
# Then the mean over pairs (the run record also has the std and the training R^2).
#
# Pairs: the same 20 pairs as tab:pyfm-correspondence (same_label_pairs: subjects in sorted order,
# round-robin, the r-th pair of a subject is its poses (2r, 2r+1); on FAUST-Reg poses (0,1) and (2,3)
# of every subject), so the CSAS and functional-map tables measure one set. Ground truth: the manifest's gt/ files
# (shape vertex -> reference vertex), composed source -> reference -> target; identity on the
# shared FAUST-Reg topology and on the built-in synth_faust_reg.
#
# Partial ground truth (one rule for every table that uses it, experiments/common.h): pairs are
# drawn only among the shapes that have a correspondence file (gt/) or are the reference shape, and
# within a pair only the vertices that have a ground-truth image count (CSAS fit and held-out rows
# are source vertices with an image on the target).
# The shares used are in the run record (ground_truth.<dataset>: shapes_with_ground_truth, shapes,
# evaluated_vertex_fraction) and, when any is below 100 %, in a table note. A dataset where no label
# has two shapes with ground truth prints "n/a: <reason>" in its cells (not a failure).
#
#   paper_repro table tab:csas-extended
#   paper_repro table tab:csas-extended --datasets faust_reg

caption: >-
  Expanded CSAS diagnostic on 20 FAUST-Reg same-subject pairs.  Direct cosine, CSAS, and
  ground-truth nearest-neighbor accuracy are higher-is-better ($\uparrow$); relative residual is
  lower-is-better ($\downarrow$).

datasets:
  - {role: faust_reg, name: synth_faust_reg}

# Rows in the paper's order, descriptors as experiments/descriptors.yaml defines them (DGM with its
# per-shape normalisation; CSAS z-scores per shape anyway, so only the signed log matters).
# `needs:` marks an optional row: when its descriptor is not defined in descriptors.yaml, cannot be
# parsed by this build, or its inputs are missing (DatasetError while computing it, e.g. no DINOv2
# features on this machine), the row prints "not available: needs <needs>" in every value cell and
# the run record gives the reason; the rest of the table is unaffected.
# The lift rows are the rendered-view lifts of tab:foundation-probe (Appendix): DINOv2-small patch
# tokens, or the rendered normals, from eight views lifted back to the vertices.
methods:
  - {name: WKS, descriptor: wks}
  - {name: HKS, descriptor: hks}
  - {name: GMSD-WKS, descriptor: gmsd_wks}
  - {name: SI-HKS, descriptor: sihks}
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: DGM, descriptor: dgm}
  - {name: DINOv2 lift, descriptor: dinov2_lift, needs: DINOv2 features}
  - {name: normal lift, descriptor: normal_lift, needs: the normal-lift descriptor}

pairs: 20  # paper: 20 same-subject pairs

csas:
  # Ridge weight on standardised channels (per-row-mean objective): ~0.1% shrinkage, a stabiliser
  # for the collinear HKS/WKS channel blocks; the paper gives none (csas.h).
  lambda: 1.0e-3
  train_fraction: 0.5  # half of the corresponding vertices fit the map, half are held out
  seed: 13             # the paper's runtime seed; the split permutation

published:
  faust_reg:
    WKS: {direct_cosine: 0.989, csas_r2: 0.982, relative_residual: 0.123, nn_accuracy: 0.012}
    HKS: {direct_cosine: 0.939, csas_r2: 0.965, relative_residual: 0.172, nn_accuracy: 0.001}
    GMSD-WKS: {direct_cosine: 0.968, csas_r2: 0.960, relative_residual: 0.185, nn_accuracy: 0.075}
    SI-HKS: {direct_cosine: 0.885, csas_r2: 0.942, relative_residual: 0.231, nn_accuracy: 0.004}
    GMSD-HKS: {direct_cosine: 0.727, csas_r2: 0.814, relative_residual: 0.431, nn_accuracy: 0.036}
    DGM: {direct_cosine: 0.601, csas_r2: 0.755, relative_residual: 0.494, nn_accuracy: 0.011}
    DINOv2 lift: {direct_cosine: 0.506, csas_r2: 0.510, relative_residual: 0.700, nn_accuracy: 0.052}
    normal lift: {direct_cosine: 0.586, csas_r2: 0.353, relative_residual: 0.804, nn_accuracy: 0.007}
tolerance: 0.05
