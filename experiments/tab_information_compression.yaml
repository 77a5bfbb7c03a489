# tab:information-compression -- Moment compression and soft-Voronoi diagnostics of the DGM fields
# (paper, "Information Compression and Soft Voronoi Behavior").
#
# Per dataset and scale t, over `sampling.shapes` shapes spread evenly over the dataset:
#   sorted responses  for `vertices_per_shape` vertices drawn per shape (seeded), the k = 24 seed
#                     fields phi_{s,t}(x) (Eq. 2) sorted ascending: one row per vertex
#   PCA-6 var.        fraction of the total variance of those rows captured by 6 principal axes
#   moment R^2        held-out R^2 of a ridge map (Ceres, src/diagnostics/ridge.h) from the six moments
#                     of the same k values to the sorted responses; both sides standardised on the
#                     training rows; rows shuffled with `seed`, `train_fraction` for fitting
#   soft entropy      mean over all vertices of the entropy of p_{s,t,tau}(x) (paper, soft Voronoi),
#                     divided by log k (`entropy: normalized`; `nats` keeps it raw)
#   top1-top2 margin  mean of the gap between the two largest p_{s,t,tau}(x)
#
#   paper_repro table tab:information-compression
#   paper_repro table tab:information-compression --datasets faust_reg,tosca

caption: >-
  Moment-compression and soft-Voronoi diagnostics for DGM fields.  PCA-6 variance and moment $R^2$
  are higher-is-better ($\uparrow$) as compression diagnostics; entropy and margin are descriptive
  soft-Voronoi statistics rather than accuracy metrics.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

descriptor: {descriptor: dgm}   # the paper's DGM: 24 seeds, four scales, paper sign of L

sampling:
  shapes: 10
  vertices_per_shape: 200
  seed: 13
  train_fraction: 0.7

pca_components: 6        # as many as the moment channels
ridge_lambda: 1.0e-3     # on standardised features; small, the map is well determined (6 -> 24)
temperature: 0.01        # paper: tau = 0.01
# The paper's entropies (0.36 ... 0.69) read as fractions of the maximum log k; `normalized` is that.
entropy: normalized

published:
  faust_reg:
    t=0.01: {pca_variance: 0.843, moment_r2: 0.727, soft_entropy: 0.355, margin: 0.399}
    t=0.03: {pca_variance: 0.805, moment_r2: 0.701, soft_entropy: 0.405, margin: 0.206}
    t=0.07: {pca_variance: 0.816, moment_r2: 0.688, soft_entropy: 0.594, margin: 0.076}
    t=0.15: {pca_variance: 0.814, moment_r2: 0.686, soft_entropy: 0.666, margin: 0.024}
  tosca:
    t=0.01: {pca_variance: 0.829, moment_r2: 0.713, soft_entropy: 0.402, margin: 0.353}
    t=0.03: {pca_variance: 0.825, moment_r2: 0.701, soft_entropy: 0.463, margin: 0.182}
    t=0.07: {pca_variance: 0.798, moment_r2: 0.684, soft_entropy: 0.575, margin: 0.069}
    t=0.15: {pca_variance: 0.815, moment_r2: 0.577, soft_entropy: 0.685, margin: 0.037}
tolerance: 0.02
