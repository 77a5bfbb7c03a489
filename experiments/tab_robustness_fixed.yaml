# tab:robustness-fixed -- Fixed-severity robustness (paper, "Robustness protocol").
#
# One severity per perturbation, the grid point whose drops the paper's tab:robustness-fixed repeats
# (partial 0.6, decimation 0.6, remeshing 0.4, noise 0.05: its cells equal those rows of
# tab:robustness-full-grid). Same protocol and cached perturbed descriptors as the full grid.
#
# Frozen codebook: for each method the encoder (VLAD codebook + PCA-96) is fitted on the clean
# shapes exactly as in tab:fair-vlad, then applied unchanged to the perturbed shapes;
# drop = clean mAP - perturbed mAP (negative: the perturbed run scored higher). Every perturbed mesh
# is validated like an input, reduced to its largest component, re-centred and scaled to unit area,
# and its descriptors are computed from scratch (cached by the perturbed mesh's hash).
#
# Severity meanings (src/perturb/perturb.h; the paper gives only the numbers):
#   partial    s = fraction of surface area kept, cut by a random plane (PCL PlaneClipper3D)
#   decimation s = fraction of vertices kept (OpenMesh Decimater + ModQuadric, no fold-overs)
#   remeshing  s: CGAL isotropic remeshing to target edge length (1 + s) x the mesh's mean edge length
#              -- a relative change of resolution, so sampling stays comparable across shapes
#   noise      s: Gaussian displacement along PCL-estimated normals, sigma = s x bounding-box diagonal
#              (the usual convention of robustness benchmarks; note s = 0.05 is a very strong noise)
# Each shape draws its perturbation from its own stream of `seed`, so it does not depend on the
# other shapes or the thread count.
#
#   paper_repro table tab:robustness-fixed
#   paper_repro table tab:robustness-fixed --datasets faust_reg,tosca

caption: >-
  Fixed-severity robustness, reported as mAP drop from the clean run ($\downarrow$). Negative values
  mean the perturbed run scored slightly higher.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

methods:
  - {name: DGM-VLAD, descriptor: dgm}
  - {name: HKS-VLAD, descriptor: hks}
  - {name: WKS-VLAD, descriptor: wks}

# The fair protocol of tab_fair_vlad.yaml (the clean run is tab:fair-vlad's).
aggregation:
  kind: vlad
  clusters: 16
  seed: 13
  restarts: 1
  max_iterations: 100
  samples_per_shape: 1000
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 96

# Rows per dataset in the paper's order.
perturbations:
  - {kind: partial, severity: 0.6}
  - {kind: decimation, severity: 0.6}
  - {kind: remeshing, severity: 0.4}
  - {kind: noise, severity: 0.05}
seed: 13
retrieval: perturbed_set
mark_best: true             # best/second (smallest drop) marked per row, as in the paper

published:
  faust_reg:
    partial: {DGM-VLAD: {drop: 0.234}, HKS-VLAD: {drop: 0.166}, WKS-VLAD: {drop: 0.470}}
    decimation: {DGM-VLAD: {drop: 0.231}, HKS-VLAD: {drop: 0.158}, WKS-VLAD: {drop: 0.480}}
    remeshing: {DGM-VLAD: {drop: 0.014}, HKS-VLAD: {drop: 0.051}, WKS-VLAD: {drop: -0.035}}
    noise: {DGM-VLAD: {drop: 0.244}, HKS-VLAD: {drop: 0.171}, WKS-VLAD: {drop: 0.470}}
  tosca:
    partial: {DGM-VLAD: {drop: 0.316}, HKS-VLAD: {drop: 0.374}, WKS-VLAD: {drop: 0.598}}
    decimation: {DGM-VLAD: {drop: 0.332}, HKS-VLAD: {drop: 0.258}, WKS-VLAD: {drop: 0.621}}
    remeshing: {DGM-VLAD: {drop: 0.040}, HKS-VLAD: {drop: 0.052}, WKS-VLAD: {drop: -0.009}}
    noise: {DGM-VLAD: {drop: -0.019}, HKS-VLAD: {drop: 0.083}, WKS-VLAD: {drop: 0.151}}
tolerance: 0.02
