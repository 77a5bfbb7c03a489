# tab:symmetry-side -- left/right side proxy (paper, "Symmetry-Informative Side Diagnostic" and
# Appendix "Symmetry and Foundation-Feature Diagnostics"): does a local descriptor carry the side of
# a vertex on a mirror-symmetric shape? Purely intrinsic signatures (HKS, WKS, GMSD-HKS) give
# mirror points the same response; DGM's deterministic seed frame breaks the symmetry.
#
# Paper: 20 FAUST-Reg meshes, balanced accuracy and ROC-AUC as mean +- std, "logistic regression"
# predicting the side sign from the local descriptor. Open points, fixed in
# src/diagnostics/side_classifier.h and below: a linear logistic model (Ceres L-BFGS, L2 weight
# `lambda`, class-balanced weights), channels z-scored on the training rows, trained on the other
# shapes and scored on each held-out shape (leave-one-shape-out), vertices near the median plane
# (side label 0) dropped from training and scoring; the std is the population std over shapes.
#
# Side labels, one rule for every dataset (shared with tab:mechanism-probes,
# experiments/contract_common.h): the dataset's side/ files (the built-in benchmark writes them from
# the rest-pose lateral coordinate, |x| <= 0.75 mean edge -> 0), and then only the shapes that have
# one -- up to `shapes`, spread evenly over them; a table note says "k of n shapes" when some lack
# one, and labels of two sources are never mixed. When no shape has a side file (real FAUST-Reg),
# `side_fallback` labels every shape. With `side_fallback: none`, or fewer than two labelled shapes,
# the dataset's rows print "n/a: no side labels" and the run record says why
# (side_labels_<role>: source, shapes_used, shapes_with_side_files, dataset_shapes).
#
#   paper_repro table tab:symmetry-side
#   paper_repro table tab:symmetry-side --datasets faust_reg

caption: >-
  Left/right side proxy diagnostic on 20 FAUST-Reg meshes.  Balanced accuracy and
  receiver-operating-characteristic area under the curve (ROC-AUC) are higher-is-better ($\uparrow$).
  This is not a correspondence benchmark; it measures whether a descriptor carries
  symmetry-informative side information.

datasets:
  - {role: faust_reg, name: synth_faust_reg}

# Rows in the paper's order, descriptors as experiments/descriptors.yaml defines them (DGM with the
# deterministic Euclidean seed frame: the paper's "deterministic seed frame").
methods:
  - {name: DGM, descriptor: dgm}
  - {name: WKS, descriptor: wks}
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: HKS, descriptor: hks}

# Paper: 20 meshes, spread evenly over the manifest (all subjects, two poses each on the benchmark).
shapes: 20

classifier:
  lambda: 1.0e-3          # L2 weight on the mean log-loss; the paper gives none
  balance_classes: true   # class weights 1/(2 n_class): the threshold targets balanced accuracy
  max_iterations: 2000
  # On ||grad|| of the mean log-loss over 19 x 2000 rows. Below ~1e-7 the L-BFGS line search stalls
  # on round-off in the summed loss (the library default 1e-7 failed at 1.3e-7 on WKS/HKS-like
  # collinear channels); 1e-6 moves a score by far less than the printed 3 decimals.
  gradient_tolerance: 1.0e-6
  folds: 0                # 0 = leave-one-shape-out: every shape scored by a model that never saw it
  seed: 13                # fold assignment (folds > 0) and training-row subsampling
  # Labelled training rows drawn per training shape (0 = all). 2000 of ~3400 (benchmark) or 6890
  # (FAUST-Reg) bounds the 20 fits to seconds; 19 x 2000 rows >> the <= 25 parameters.
  max_train_rows_per_shape: 2000

# For datasets where no shape has a side/ file: the mass-centred coordinate along `axis`
# (FAUST-Reg's lateral axis is x) with |c| <= margin_edges x mean edge length labelled 0 (the
# benchmark's own margin). `side_fallback: none` turns it off. tab:mechanism-probes uses the same.
side_fallback:
  axis: 0
  margin_edges: 0.75

published:
  faust_reg:
    DGM: {balanced_accuracy: 0.836, balanced_accuracy_std: 0.057, auc: 0.906, auc_std: 0.049}
    WKS: {balanced_accuracy: 0.547, balanced_accuracy_std: 0.064, auc: 0.562, auc_std: 0.071}
    GMSD-HKS: {balanced_accuracy: 0.547, balanced_accuracy_std: 0.058, auc: 0.561, auc_std: 0.072}
    HKS: {balanced_accuracy: 0.526, balanced_accuracy_std: 0.039, auc: 0.533, auc_std: 0.060}
tolerance: 0.05
