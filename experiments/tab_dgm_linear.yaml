# tab:dgm-linear -- Hand nonlinear DGM normalisation versus a learned linear whitening substitute
# (paper, "Field and Moment Ablations").
#
#   DGM-NL      the default: per-shape feature-wise z-score, then signed log sign(x) log(1 + |x|)
#   DGM-Linear  the raw 24 moment channels, whitened by one PCA fitted on the vertices of all fitting
#               shapes (centre, rotate onto the principal axes, divide by sqrt of each eigenvalue;
#               all 24 components kept), no signed log (src/descriptors/normalization.h PcaWhitener).
# Both then go through the same aggregations. The whitening is a fitted model like the codebook: it
# is fitted on the same shapes (all, the paper's all-fit protocol).
#
#   paper_repro table tab:dgm-linear
#   paper_repro table tab:dgm-linear --datasets faust_reg,tosca

caption: >-
  Hand nonlinear DGM normalization versus a simple learned linear whitening substitute.  All
  retrieval metrics are higher-is-better ($\uparrow$).  DGM-NL denotes the nonlinear default variant
  with z-score plus signed-log local normalization.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

variants:
  - {variant: DGM-Linear, descriptor: dgm, with: {normalization: pca_whiten}}
  - {variant: DGM-NL, descriptor: dgm}

# Column groups, in this order. The paper's DGM-NL VLAD entry (0.360 / 0.533) is its fair-VLAD DGM
# row, so `VLAD` is the fair protocol (VLAD-16 + PCA-96); its DGM-NL pooled entry (0.245 / 0.380)
# equals tab:heat-steps' one-step pooled row, read the same way (pooling + the fair PCA-96).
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

published:
  faust_reg:
    DGM-Linear: {pooled: {map: 0.160, top1: 0.230}, VLAD: {map: 0.375, top1: 0.480}}
    DGM-NL: {pooled: {map: 0.245, top1: 0.380}, VLAD: {map: 0.360, top1: 0.530}}
  tosca:
    DGM-Linear: {pooled: {map: 0.288, top1: 0.412}, VLAD: {map: 0.648, top1: 0.800}}
    DGM-NL: {pooled: {map: 0.376, top1: 0.562}, VLAD: {map: 0.533, top1: 0.750}}
tolerance: 0.02
