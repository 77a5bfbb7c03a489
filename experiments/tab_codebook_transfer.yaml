# tab:codebook-transfer -- DGM-VLAD codebook transfer from FAUST-Reg to other datasets (paper,
# Appendix "Timing and Aggregation Diagnostics"; "Protocol audit").
#
# The codebook (k-means on the source's local descriptors) and the PCA-96 projection are fitted on
# the source dataset only (all its shapes), then applied unchanged to each target, whose shapes are
# ranked among themselves with the target's labels. In-domain: the same protocol fitted on the
# target itself (= tab:fair-vlad's DGM entry). Gap = in-domain mAP - transferred mAP.
# Local descriptors use the per-shape z-score + signed log, so nothing is refitted on the target.
#
#   paper_repro table tab:codebook-transfer
#   paper_repro table tab:codebook-transfer --datasets faust_reg,kids,tosca

caption: >-
  DGM-VLAD codebook transfer from FAUST-Reg to other datasets. Retrieval mAP is higher-is-better
  ($\uparrow$); transfer gap is in-domain mAP minus FAUST-codebook mAP, so lower is better
  ($\downarrow$).

# The first entry is the codebook source, the others the targets (paper's rows: kids, tosca). Kids
# has no synthetic stand-in: its row says n/a until it is prepared.
datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: kids, name: kids}
  - {role: tosca, name: synth_tosca}

method: {name: DGM, descriptor: dgm}

# The fair protocol of tab_fair_vlad.yaml (VLAD-16, seed 13, PCA-96).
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

published:
  kids: {DGM: {transfer_map: 0.683, in_domain_map: 0.864, transfer_gap: 0.181}}
  tosca: {DGM: {transfer_map: 0.465, in_domain_map: 0.533, transfer_gap: 0.068}}
tolerance: 0.02
