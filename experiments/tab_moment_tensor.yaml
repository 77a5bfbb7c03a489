# tab:moment-tensor -- Moment-set and tensor-branch ablation (paper, Appendix "Field, Heat, and Moment
# Diagnostics"; "Field and Moment Ablations").
#
# Each variant keeps a subset of the six per-scale moments of descriptors.yaml (population moments,
# excess kurtosis), at the same four scales, seeds and per-shape normalisation:
#   mean+var        [mean, variance]                                 -> 8 channels
#   +skew+kurt.     [mean, variance, skewness, kurtosis]             -> 16 channels
#   +min/max        all six (the DGM default)                        -> 24 channels
# Tensor delta: pooled mAP of the variant with the tensor branch appended minus pooled mAP without it.
# The paper's text gives no formula for the branch ("coordinate-weighted covariance invariants of the
# seed fields"); the one used (src/descriptors/tensor.h): soft-Voronoi weights w_s(x) =
# softmax_s(-phi_s(x)/tau), C(x) = sum_s w_s (p_s - pbar)(p_s - pbar)^T over seed positions p_s, and
# its eigenvalues l1 >= l2 >= l3 per scale (3 extra channels per scale, extrinsic: they use
# coordinates, so they are rotation- but not bending-invariant).
#
#   paper_repro table tab:moment-tensor
#   paper_repro table tab:moment-tensor --datasets faust_reg,tosca

caption: >-
  Moment-set and tensor-branch ablation.  Retrieval metrics are higher-is-better ($\uparrow$). Tensor
  delta is pooled DGM mAP with tensor invariants minus pooled DGM mAP without them; larger deltas
  indicate a more helpful tensor branch.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

variants:
  - {moments: mean+var, descriptor: dgm, with: {moments: [mean, variance]}}
  - {moments: +skew+kurt., descriptor: dgm, with: {moments: [mean, variance, skewness, kurtosis]}}
  - {moments: +min/max, descriptor: dgm}

# The paper's "+min/max" VLAD row (0.344 / 0.575) is its tab:native DGM-VLAD entry: the native path,
# VLAD-16 without PCA.
vlad:
  kind: vlad
  clusters: 16
  seed: 13
  samples_per_shape: 1000
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 0

# Native pooled path: [mean, std, max] over vertices of each channel, cosine on the codes.
pooled:
  kind: pooling

tensor_branch:
  temperature: 0.1          # tau of the soft-Voronoi weights, in units of the normalised phi (q95 = 1)

published:
  faust_reg:
    mean+var: {vlad_map: 0.324, pooled_map: 0.224, tensor_delta: -0.017}
    +skew+kurt.: {vlad_map: 0.307, pooled_map: 0.215, tensor_delta: -0.006}
    +min/max: {vlad_map: 0.344, pooled_map: 0.239, tensor_delta: -0.009}
  tosca:
    mean+var: {vlad_map: 0.490, pooled_map: 0.349, tensor_delta: -0.006}
    +skew+kurt.: {vlad_map: 0.439, pooled_map: 0.367, tensor_delta: -0.003}
    +min/max: {vlad_map: 0.575, pooled_map: 0.393, tensor_delta: -0.005}
tolerance: 0.02
