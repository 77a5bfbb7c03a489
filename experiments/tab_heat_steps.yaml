# tab:heat-steps -- One-step versus multistep implicit heat responses inside DGM (paper, Appendix
# "Field, Heat, and Moment Diagnostics"; "Field and Moment Ablations").
#
# `steps: n` replaces the single solve of Eq. 1 by n sequential backward-Euler steps with the same
# matrix A = M - tL + eps I (paper system, descriptors.yaml):  u_1 = A^-1 e_s,  u_{j+1} = A^-1 (M u_j).
# Each step uses the full scale t (the paper's "sequential implicit smoothing"; the diffusion time
# grows to n t), so one factorisation per scale serves every step and the runtime grows by n - 1
# extra block solves per scale. Eq. 2, moments, normalisation and aggregation are unchanged.
#
#   paper_repro table tab:heat-steps
#   paper_repro table tab:heat-steps --datasets faust_reg,tosca

caption: >-
  One-step versus multistep implicit heat responses inside the DGM pipeline.  mAP and top-1 are
  higher-is-better ($\uparrow$); runtime is lower-is-better ($\downarrow$).  Best and second-best mAP
  are marked within each dataset/aggregation block.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

variants:
  - {steps: 1, descriptor: dgm}
  - {steps: 2, descriptor: dgm, with: {heat: {steps: 2}}}
  - {steps: 4, descriptor: dgm, with: {heat: {steps: 4}}}
  - {steps: 8, descriptor: dgm, with: {heat: {steps: 8}}}

# Blocks per dataset, in this order. The paper's one-step VLAD row (0.360 / 0.533) is its fair-VLAD
# DGM entry, so `vlad` is the fair protocol of tab_fair_vlad.yaml (VLAD-16 + PCA-96). Its one-step
# pooled row (0.245 / 0.376) is not tab:native's pooled DGM (0.230 / 0.388); the reading taken here
# is pooling followed by the same fair PCA-96 projection (an inference: the paper does not say).
aggregations:
  pooled:
    kind: pooling
    pca_dimensions: 96
  vlad:
    kind: vlad
    clusters: 16
    seed: 13
    restarts: 1
    max_iterations: 100
    samples_per_shape: 1000
    sample_seed: 13
    normalization: [signed_sqrt, intra_l2, l2]
    pca_dimensions: 96

timing:
  shapes: 10                # shapes timed per dataset (0 = all)
  decimals: 2

published:
  faust_reg:
    pooled / 1: {map: 0.245, top1: 0.380, seconds_per_shape: 0.60}
    pooled / 2: {map: 0.233, top1: 0.280, seconds_per_shape: 0.69}
    pooled / 4: {map: 0.192, top1: 0.200, seconds_per_shape: 0.91}
    pooled / 8: {map: 0.148, top1: 0.110, seconds_per_shape: 1.38}
    vlad / 1: {map: 0.360, top1: 0.530, seconds_per_shape: 0.60}
    vlad / 2: {map: 0.348, top1: 0.530, seconds_per_shape: 0.69}
    vlad / 4: {map: 0.337, top1: 0.490, seconds_per_shape: 0.91}
    vlad / 8: {map: 0.272, top1: 0.420, seconds_per_shape: 1.38}
  tosca:
    pooled / 1: {map: 0.376, top1: 0.562, seconds_per_shape: 3.44}
    pooled / 2: {map: 0.464, top1: 0.650, seconds_per_shape: 4.08}
    pooled / 4: {map: 0.310, top1: 0.362, seconds_per_shape: 5.65}
    pooled / 8: {map: 0.195, top1: 0.250, seconds_per_shape: 8.71}
    vlad / 1: {map: 0.533, top1: 0.750, seconds_per_shape: 3.44}
    vlad / 2: {map: 0.578, top1: 0.838, seconds_per_shape: 4.08}
    vlad / 4: {map: 0.452, top1: 0.675, seconds_per_shape: 5.65}
    vlad / 8: {map: 0.278, top1: 0.375, seconds_per_shape: 8.71}
tolerance: 0.02
