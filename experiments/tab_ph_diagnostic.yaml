# tab:ph-diagnostic -- 0-D persistent homology of DGM seed-field filtrations (paper, "Information
# Compression and Soft Voronoi Behavior"; Appendix).
#
# The raw (unnormalised) DGM mean and variance channels at t = 0.01 and 0.15 are used as vertex
# functions on the mesh's edge graph; their sublevel-set 0-D persistence is computed by union-find
# with the elder rule (src/diagnostics/persistence.h), and the total finite persistence is averaged
# over `shapes` shapes spread evenly over each dataset (8, as in the paper). Raw channels, because
# the per-shape z-score would rescale each shape's persistence by its own spread.
#
# smal_toy: the paper's local synthetic-animal set; here the quadruped classes of the built-in
# synth_tosca view (cat, dog, horse, wolf) stand in for it (`class_filter`).
#
#   paper_repro table tab:ph-diagnostic
#   paper_repro table tab:ph-diagnostic --datasets faust_reg,smal_toy=tosca,tosca

caption: >-
  0D persistent-homology diagnostic on DGM seed-field filtrations.  Values are mean total persistence
  over eight shapes per dataset; SMAL-toy is a local synthetic-animal sanity-check set.  The drop
  from short to long diffusion scales is consistent with the view that DGM scales move from local
  textured fields to smoother global context.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: smal_toy, name: synth_tosca}
  - {role: tosca, name: synth_tosca}

class_filter:
  smal_toy: [cat, dog, horse, wolf]

descriptor: {descriptor: dgm}
scales: [0.01, 0.15]
shapes: 8

published:
  faust_reg: {total_persistence: {mean_t0.01: 1.988, mean_t0.15: 0.355, var_t0.01: 1.103, var_t0.15: 0.313}}
  smal_toy: {total_persistence: {mean_t0.01: 1.780, mean_t0.15: 0.459, var_t0.01: 0.811, var_t0.15: 0.191}}
  tosca: {total_persistence: {mean_t0.01: 3.064, mean_t0.15: 0.402, var_t0.01: 2.415, var_t0.15: 0.435}}
tolerance: 0.05
