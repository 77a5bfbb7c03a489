# tab:conventions -- a table the paper does not have: each open convention of docs/conventions.md, one at
# a time, and its effect on fair-VLAD mAP (the tab:fair-vlad protocol, same codebook settings).
#
# Every row keeps the paper configs' choice (`used`, exactly the descriptor of tab:fair-vlad) and
# swaps ONE convention (`alternative`) -- a key in descriptors.yaml or in the aggregation block. The
# Δ column is alternative − used. A reader sees which published numbers follow from the text alone
# and which depend on a choice the text leaves open; `paper_repro verify` uses these runs to name,
# for a published tab:fair-vlad cell it cannot match, the single convention that comes nearest.
#
#   paper_repro table tab:conventions                              # built-in synthetic benchmark
#   paper_repro table tab:conventions --datasets faust_reg,tosca   # every prepared dataset you have

caption: >-
  Open conventions of the paper's text, one at a time, under the fair VLAD protocol.
  Values are mAP ($\uparrow$) with the paper configs' choice, with the alternative, and their
  difference.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# The fair protocol of tab:fair-vlad (kept identical so the `used` runs are that table's runs, cached).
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
  pca_whiten: false

conventions:
  - key: sign_of_L
    convention: sign of $L$ in Eq.~1
    method: DGM
    used: {descriptor: dgm}                                    # system: paper, M - tL_psd (indefinite)
    used_text: "$M - tL$ (paper's numbers)"
    alternative: {descriptor: dgm, with: {heat: {system: as_written}}}   # M + tL_psd (SPD), as the text writes it
    alternative_text: "$M + tL$ (as written)"
  - key: zscore_scope
    convention: DGM z-score scope
    method: DGM
    used: {descriptor: dgm}                                    # per shape (Algorithm 1 step 6)
    used_text: per shape
    alternative: {descriptor: dgm, with: {normalization: dataset}}
    alternative_text: over the dataset
  - key: vlad_normalisation
    convention: VLAD normalisation
    method: DGM
    used: {descriptor: dgm}
    used_text: ssr + intra-L2 + L2
    alternative: {descriptor: dgm}
    alternative_text: plain L2 (vl\_vlad default)
    alternative_aggregation:
      kind: vlad
      clusters: 16
      seed: 13
      restarts: 1
      max_iterations: 100
      samples_per_shape: 1000
      sample_seed: 13
      normalization: [l2]
      pca_dimensions: 96
      pca_whiten: false
  - key: hks_grid
    convention: HKS time grid
    method: HKS
    used: {descriptor: hks}                                    # pyFM geomspace over the spectrum
    used_text: pyFM grid
    alternative: {descriptor: hks, with: {grid: fixed}}
    alternative_text: fixed times
  - key: hks_zero_mode
    convention: HKS keeps $\lambda_0$
    method: HKS
    used: {descriptor: hks}
    used_text: kept (pyFM)
    alternative: {descriptor: hks, with: {keep_zero_mode: false}}
    alternative_text: dropped
  - key: hks_scaling
    convention: HKS heat-trace scaling
    method: HKS
    used: {descriptor: hks}
    used_text: scaled (pyFM)
    alternative: {descriptor: hks, with: {scaled: false}}
    alternative_text: unscaled
  - key: wks_grid
    convention: WKS energy grid
    method: WKS
    used: {descriptor: wks}                                    # Aubry's grid
    used_text: Aubry
    alternative: {descriptor: wks, with: {grid: pyfm}}
    alternative_text: pyFM formula
  - key: sihks_grid
    convention: SI-HKS time grid
    method: SI-HKS
    used: {descriptor: sihks}                                  # t0 = 0.01 (SHREC'11 setting)
    used_text: "$t_0 = 0.01$"
    alternative: {descriptor: sihks, with: {t0: 1.0, tau_min: 1.0, tau_max: 25.0, tau_step: 0.0625}}
    alternative_text: "$t = 2^\\tau$, $\\tau = 1..25$"
  - key: spectral_zscore
    convention: local z-score before VLAD
    method: WKS
    used: {descriptor: wks}                                    # none (reference implementations)
    used_text: none
    alternative: {descriptor: wks, with: {normalization: per_shape}}
    alternative_text: per-shape z-score + signed log
