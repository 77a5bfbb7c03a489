# tab:fair-vlad -- Aggregation-matched VLAD retrieval (the paper's main fair comparison).
#
# Paper, Experimental Protocol, "Fair aggregation protocol": for FAUST-Reg and TOSCA, all descriptors
# are rebuilt with the same VLAD aggregation family and evaluated with the same metric (cosine
# retrieval, leave-one-out mAP and top-1).
#
#   paper_repro table tab:fair-vlad                              # built-in synthetic benchmark
#   paper_repro table tab:fair-vlad --datasets faust_reg,tosca   # prepared real datasets

caption: >-
  Aggregation-matched VLAD retrieval.  Both mAP and top-1 are higher-is-better ($\uparrow$).  This is
  the main fair comparison because all descriptors share the same aggregation family and evaluation
  metric.

# Columns. `role` is the paper's column; `name` the dataset used for it. The defaults are the
# built-in synthetic stand-ins; --datasets replaces the names in order.
datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# Rows, in the paper's order. Each refers to a definition in descriptors.yaml, where every
# convention (time grids, lambda_0, scaling, normalisation scope, sign of L) is written out.
methods:
  - {name: DGM, descriptor: dgm}
  - {name: HKS, descriptor: hks}
  - {name: WKS, descriptor: wks}
  - {name: SI-HKS, descriptor: sihks}

aggregation:
  kind: vlad
  # Codebook: k-means++ seeding + Lloyd iterations, the project's own small implementation
  # (src/aggregate/kmeans.h), chosen so the fit is readable and bitwise thread-independent.
  clusters: 16              # paper: VLAD with 16 clusters
  seed: 13                  # paper: runtime seed 13 (k-means++ initialisation)
  restarts: 1               # one k-means++ initialisation; tab:vlad-repeat measures the variance
  max_iterations: 100       # Lloyd iterations (stops earlier at convergence)
  # The k-means sample is open (docs/conventions.md#k-means-sample): 1000 vertices drawn per fitting shape,
  # from a per-shape stream of seed 13, so the codebook does not depend on thread count.
  samples_per_shape: 1000
  sample_seed: 13
  # VLAD normalisation order (docs/conventions.md#vlad-normalisation): signed square root, then
  # per-cluster L2, then global L2. Alternatives: any subset, e.g. [l2] (vl_vlad's default).
  normalization: [signed_sqrt, intra_l2, l2]
  # Paper: "principal component analysis (PCA) target dimension 96 in the fair runs". The PCA is
  # fitted on the same shapes as the codebook; with fewer shapes than 97 the rank caps it at n-1.
  pca_dimensions: 96
  pca_whiten: false

# Codebook and PCA are fitted on all evaluated shapes (the paper's "all-fit" protocol; the split-fit
# alternative is tab:split-codebook-protocol).
fit: all

# Published values (paper, Table tab:fair-vlad): used by `paper_repro verify` on real datasets only.
published:
  faust_reg:
    DGM: {map: 0.360, top1: 0.530}
    HKS: {map: 0.297, top1: 0.410}
    WKS: {map: 0.602, top1: 0.850}
    SI-HKS: {map: 0.335, top1: 0.400}
  tosca:
    DGM: {map: 0.533, top1: 0.750}
    HKS: {map: 0.608, top1: 0.812}
    WKS: {map: 0.835, top1: 0.950}
    SI-HKS: {map: 0.784, top1: 0.963}
tolerance: 0.02             # |reproduced - published| accepted by verify
