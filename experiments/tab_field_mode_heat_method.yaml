# tab:field-mode-heat-method -- Heat-method geodesic field inside the DGM pipeline (paper, Appendix
# "Field, Heat, and Moment Diagnostics"; "Field and Moment Ablations").
#
# The seed field is the CGAL Heat_method_3 geodesic distance d from each of the 24 seeds, turned into
# a field by log(1 + d/t) and the q95 normalisation of Eq. 2, at the four fixed scales; moments,
# per-shape z-score + signed log, and the aggregations are the DGM defaults. The runtime is the
# whole extraction (operators, CGAL heat-method precomputation, 24 distance solves, moments) and is
# the same for both aggregations because they share the extraction.
#
#   paper_repro table tab:field-mode-heat-method
#   paper_repro table tab:field-mode-heat-method --datasets faust_reg,tosca

caption: >-
  Heat-method geodesic field diagnostic using an external heat-method solver.  mAP and top-1 are
  higher-is-better ($\uparrow$); runtime is lower-is-better ($\downarrow$).  Runtime is identical
  within each dataset because pooling and VLAD share the same field extraction.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

variants:
  - field_mode: heat_method_geodesic
    descriptor: dgm
    # CGAL's intrinsic-Delaunay mode (Sharp et al.'s robust variant) rather than `direct`: scanned and
    # synthetic meshes have obtuse triangles, where the direct cotan heat method loses accuracy.
    with: {field: heat_method_geodesic, heat_method_mode: intrinsic_delaunay}

# Rows per dataset, in this order. The VLAD entry is the native DGM-VLAD path (16 clusters, no PCA):
# the paper's VLAD row here (0.125 / 0.555) equals the heat-method row of tab:field-time.
aggregations:
  pooled:
    kind: pooling           # [mean, std, max] over vertices of each local channel, cosine on the codes
  vlad:
    kind: vlad
    clusters: 16
    seed: 13
    samples_per_shape: 1000
    sample_seed: 13
    normalization: [signed_sqrt, intra_l2, l2]
    pca_dimensions: 0

timing:
  shapes: 10                # shapes timed per dataset (0 = all)
  decimals: 2               # the paper prints two decimals

published:
  faust_reg:
    heat_method_geodesic / pooled: {map: 0.122, top1: 0.090, seconds_per_shape: 0.39}
    heat_method_geodesic / vlad: {map: 0.125, top1: 0.110, seconds_per_shape: 0.39}
  tosca:
    heat_method_geodesic / pooled: {map: 0.505, top1: 0.613, seconds_per_shape: 2.00}
    heat_method_geodesic / vlad: {map: 0.555, top1: 0.812, seconds_per_shape: 2.00}
tolerance: 0.02
