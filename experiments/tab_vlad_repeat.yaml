# tab:vlad-repeat -- VLAD codebook repeat stability (paper, Protocol audit; Appendix).
#
# Each row refits the VLAD codebook with five k-means++ initialisation seeds; the local descriptors,
# the k-means fitting sample (sample_seed), the PCA dimensionality and the metric stay fixed, so the
# spread is the codebook-initialisation variance alone. Cells: mean ± population std (ddof 0) over
# the seeds. tab:protocol-cascade reads the DGM std from this table's record.
#
#   paper_repro table tab:vlad-repeat
#   paper_repro table tab:vlad-repeat --datasets faust_reg,tosca

caption: >-
  VLAD codebook repeat stability.  mAP and top-1 are higher-is-better ($\uparrow$).  Each row refits
  the VLAD codebook with five different initialization seeds while keeping descriptors, PCA
  dimensionality, and retrieval metric fixed.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

methods:
  - {name: WKS, descriptor: wks}
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: DGM, descriptor: dgm}
  - {name: HKS, descriptor: hks}

# The paper lists each dataset's rows by descending mAP; `config` keeps the order above.
row_order: map_descending

# The fair protocol of tab_fair_vlad.yaml; `seed` there (13) is replaced by each codebook seed.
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

# Five initialisation seeds: the paper's runtime seed 13 and the next four (the paper does not list
# them). With seed 13 included, the first repeat is exactly the tab:fair-vlad codebook.
codebook_seeds: [13, 14, 15, 16, 17]

published:
  faust_reg:
    WKS: {map: 0.616, map_std: 0.033, top1: 0.862, top1_std: 0.044}
    GMSD-HKS: {map: 0.603, map_std: 0.022, top1: 0.832, top1_std: 0.013}
    DGM: {map: 0.349, map_std: 0.009, top1: 0.488, top1_std: 0.045}
    HKS: {map: 0.285, map_std: 0.028, top1: 0.414, top1_std: 0.067}
  tosca:
    GMSD-HKS: {map: 0.869, map_std: 0.003, top1: 0.985, top1_std: 0.006}
    WKS: {map: 0.845, map_std: 0.008, top1: 0.985, top1_std: 0.014}
    HKS: {map: 0.582, map_std: 0.054, top1: 0.745, top1_std: 0.056}
    DGM: {map: 0.562, map_std: 0.014, top1: 0.825, top1_std: 0.029}
tolerance: 0.02
