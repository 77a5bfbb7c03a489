# tab:field-time -- Field and time-scale ablation for DGM-VLAD (paper, Appendix "Field, Heat, and
# Moment Diagnostics"; Method, "Seed-Conditioned Fields").
#
# Only the seed field phi_{s,t} and its time scales change; seeds (24, deterministic Euclidean FPS),
# the six moments, the per-shape z-score + signed log and the aggregation stay as in descriptors.yaml.
#   heat                   Eq. 1 implicit response -> Eq. 2 Varadhan-style transform (the default)
#   graph_geodesic         Dijkstra distances d on the edge graph, then log(1 + d/t), normalised by the
#                          95th percentile like Eq. 2 (src/fields/geodesic_fields.h)
#   heat_method_geodesic   CGAL Heat_method_3 distances (intrinsic Delaunay mode), then log(1 + d/t)
#   fixed                  t in {0.01, 0.03, 0.07, 0.15} (paper defaults)
#   adaptive_spectrum      four scales from each mesh's own spectrum. The paper gives no rule; the one
#                          used is pyFM's HKS grid: log-spaced from 4 ln10 / lambda_max to 4 ln10 / lambda_1
#                          over the 48 smallest eigenpairs (src/descriptors/dgm.h adaptive_scales).
#
#   paper_repro table tab:field-time
#   paper_repro table tab:field-time --datasets faust_reg,tosca

caption: >-
  Field and time-scale ablation for DGM-VLAD. mAP is higher-is-better ($\uparrow$), and the best
  field choice is dataset-dependent.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# Rows per dataset, in the paper's order.
variants:
  - field: graph_geodesic
    time_scales: fixed
    descriptor: dgm
    with: {field: graph_geodesic}
  - field: heat_method_geodesic
    time_scales: fixed
    descriptor: dgm
    with: {field: heat_method_geodesic, heat_method_mode: intrinsic_delaunay}
  - field: heat
    time_scales: adaptive_spectrum
    descriptor: dgm
    with: {scales_from_spectrum: true, spectrum: {count: 48, shift: -0.01}}
  - field: heat
    time_scales: fixed
    descriptor: dgm

# DGM-VLAD native path (tab:native): VLAD with 16 clusters, no PCA. The paper's "heat / fixed" row
# (0.344 / 0.575) equals its tab:native DGM-VLAD entry, not the fair-VLAD one (0.360 / 0.533), so
# this table used the native path.
aggregation:
  kind: vlad
  clusters: 16
  seed: 13
  samples_per_shape: 1000
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 0

published:
  faust_reg:
    graph_geodesic / fixed: {map: 0.128}
    heat_method_geodesic / fixed: {map: 0.125}
    heat / adaptive_spectrum: {map: 0.205}
    heat / fixed: {map: 0.344}
  tosca:
    graph_geodesic / fixed: {map: 0.515}
    heat_method_geodesic / fixed: {map: 0.555}
    heat / adaptive_spectrum: {map: 0.668}
    heat / fixed: {map: 0.575}
tolerance: 0.02
