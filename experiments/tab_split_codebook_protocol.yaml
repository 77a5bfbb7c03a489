# tab:split-codebook-protocol -- Split-aware codebook protocol check (paper, Appendix "Timing and
# Aggregation Diagnostics").
#
# all-fit:   the fitted models (PCA-96 projection; for VLAD also the k-means codebook) are fitted on
#            every evaluated shape -- the protocol of all other tables.
# split-fit: the same models fitted only on the fitting split, then applied to every shape.
# The local descriptors are the same in both (per-shape normalisation, nothing fitted), so the
# delta isolates what the fitted models see. Delta = split-fit - all-fit.
#
#   paper_repro table tab:split-codebook-protocol
#   paper_repro table tab:split-codebook-protocol --datasets faust_reg,tosca

caption: >-
  Split-aware codebook protocol check.  Retrieval mAP is higher-is-better ($\uparrow$).  The all-fit
  protocol fits the projection or codebook on all evaluated shapes, while the split-fit protocol fits
  it only on a held-out fitting split before evaluation.  The last column reports split-fit mAP minus
  all-fit mAP.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

methods:
  - {name: DGM, descriptor: dgm}
  - {name: HKS, descriptor: hks}
  - {name: SI-HKS, descriptor: sihks}
  - {name: WKS, descriptor: wks}

# Row blocks in this order. The paper's all-fit VLAD rows equal its tab:fair-vlad entries (DGM 0.360,
# WKS 0.602, ...), so VLAD is the fair protocol; its all-fit pooled DGM (0.245) is the pooled reading
# of tab:heat-steps / tab:dgm-linear: pooling followed by the fair PCA-96 (the fitted model here).
aggregations:
  pooled:
    kind: pooling
    pca_dimensions: 96
  VLAD:
    kind: vlad
    clusters: 16
    seed: 13
    restarts: 1
    max_iterations: 100
    samples_per_shape: 1000
    sample_seed: 13
    normalization: [signed_sqrt, intra_l2, l2]
    pca_dimensions: 96

# The fitting split. A manifest that marks shapes `split: fit` is used as is; otherwise (the built-in
# benchmark, and the paper's datasets, which ship no split) half of each class is drawn, stratified
# so every class is seen by the fitted models and keeps shapes to evaluate. The paper does not give
# its split; half is the natural "held-out" reading.
split:
  fit_fraction: 0.5
  seed: 13

# Scored shapes: `all` ranks every shape among all (so the all-fit column equals tab:fair-vlad, as in
# the paper); `held_out` scores only the shapes outside the fitting split, for both columns.
evaluate_on: all

published:
  faust_reg:
    pooled / DGM: {all_fit_map: 0.245, split_fit_map: 0.252, delta: 0.007}
    pooled / HKS: {all_fit_map: 0.327, split_fit_map: 0.306, delta: -0.021}
    pooled / SI-HKS: {all_fit_map: 0.330, split_fit_map: 0.366, delta: 0.036}
    pooled / WKS: {all_fit_map: 0.290, split_fit_map: 0.266, delta: -0.023}
    VLAD / DGM: {all_fit_map: 0.360, split_fit_map: 0.337, delta: -0.023}
    VLAD / HKS: {all_fit_map: 0.297, split_fit_map: 0.289, delta: -0.008}
    VLAD / SI-HKS: {all_fit_map: 0.335, split_fit_map: 0.336, delta: 0.001}
    VLAD / WKS: {all_fit_map: 0.602, split_fit_map: 0.555, delta: -0.047}
  tosca:
    pooled / DGM: {all_fit_map: 0.376, split_fit_map: 0.353, delta: -0.023}
    pooled / HKS: {all_fit_map: 0.729, split_fit_map: 0.689, delta: -0.041}
    pooled / SI-HKS: {all_fit_map: 0.613, split_fit_map: 0.506, delta: -0.107}
    pooled / WKS: {all_fit_map: 0.755, split_fit_map: 0.700, delta: -0.055}
    VLAD / DGM: {all_fit_map: 0.533, split_fit_map: 0.482, delta: -0.051}
    VLAD / HKS: {all_fit_map: 0.608, split_fit_map: 0.498, delta: -0.109}
    VLAD / SI-HKS: {all_fit_map: 0.784, split_fit_map: 0.760, delta: -0.024}
    VLAD / WKS: {all_fit_map: 0.835, split_fit_map: 0.793, delta: -0.043}
tolerance: 0.02
