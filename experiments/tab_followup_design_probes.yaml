# tab:followup-design-probes -- three follow-up probes motivated by the failure analysis (paper,
# "Negative Evidence as Design Signal", paragraphs "Structured roughness" and "Protocol-aware fusion").
#
# All three use the fair protocol of tab:fair-vlad (VLAD, 16 clusters, PCA-96, cosine, all-fit).
#   1. Raw-response DGM noise: zero-mean Gaussian noise of sigma * rms(column) is added to each seed
#      column of the raw implicit response (Eq. 1) BEFORE clipping and the Eq. 2 log transform
#      (DgmOptions::noise_sigma). Cell: clean mAP; best mAP over the sigma grid.
#   2. Local concatenation: the per-vertex local descriptors of each method (as each method's own
#      descriptors.yaml entry normalises them) are stacked column-wise and ONE VLAD codebook + PCA is
#      fitted on the stack. Cell: the spectral stack alone; the stack with DGM added.
#   3. Late distance fusion: each method keeps its own VLAD + PCA encoder; its cosine distance matrix
#      is divided by its off-diagonal median and summed (retrieval/metrics.h fuse_distances). Base:
#      the spectral methods, weight 1 each; then + w * DGM over the weight grid. Cell: base; best w.
# The interpretation column keeps the paper's wording (`interpretations`, below) only where the
# computed effects support it and quotes the recorded differences.
#
#   paper_repro table tab:followup-design-probes
#   paper_repro table tab:followup-design-probes --datasets faust_reg,tosca

caption: >-
  Follow-up design probes motivated by the failure analysis.  Values are mAP ($\uparrow$).  The probes
  separate three possible responses to DGM's limitations: adding random roughness, concatenating
  signals before a shared codebook, and fusing scores after each descriptor has its own aggregation.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# The fair-VLAD protocol, exactly as experiments/tab_fair_vlad.yaml (so the clean DGM value and the
# per-method encoders are shared cache entries with that table).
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

noise:
  method: {descriptor: dgm}
  # The paper does not give its grid. This one spans the two sigmas the paper quotes for the
  # heat-method probe (0.01 and 0.20) with one step in between; noise is relative to each column's
  # rms, so 0.2 is a strong perturbation. Each sigma is one full DGM pass over the dataset.
  sigmas: [0.01, 0.05, 0.2]
  seed: 13                 # noise stream (mixed with a per-shape coordinate fingerprint in dgm.cpp)

concatenation:
  # The paper's spectral pair (GMSD-HKS + WKS) and the stack with DGM added in front.
  spectral:
    - {name: GMSD-HKS, descriptor: gmsd_hks}
    - {name: WKS, descriptor: wks}
  added:
    - {name: DGM, descriptor: dgm}
  # The paper does not say how the blocks are balanced. unit_rms: each block scaled by one
  # dataset-wide factor to unit mean squared row norm (so magnitude alone does not decide the
  # k-means distances); none: raw stack.
  block_scaling: unit_rms

fusion:
  base:
    - {name: GMSD-HKS, descriptor: gmsd_hks}
    - {name: WKS, descriptor: wks}
  auxiliary:
    - {name: DGM, descriptor: dgm}
  # DGM weight grid (the base methods have weight 1 each; distances are median-normalised first).
  # The paper reports that a small weight helps slightly and large weights degrade.
  weights: [0.05, 0.1, 0.2, 0.35, 0.5, 1.0]

# Interpretation threshold for "small gains only" in the noise row (mAP difference).
small_gain: 0.03

# The interpretation column, per probe: `supported` is the paper's reading, printed when the
# computed effects support it on every available dataset; `contrary` is printed otherwise.
# {effect} is replaced by the recorded differences (signed, per dataset) the sentence cites,
# {auxiliary} by the fusion's auxiliary method name.
interpretations:
  raw_response_noise:
    # supported: the best-sigma gain is below small_gain on every dataset
    supported: Small gains only ({effect}); random noise is not the main source of useful roughness.
    contrary: Noise helps noticeably here ({effect}); random roughness carries part of the useful signal.
  local_concatenation:
    # supported: adding DGM to the stack lowers the shared-codebook mAP on every dataset
    supported: Naive local concatenation lets weaker high-dimensional channels dilute the shared codebook ({effect}).
    contrary: Concatenation does not uniformly hurt the shared codebook here ({effect}).
  late_fusion:
    # supported: the best DGM weight improves on the base ensemble on every dataset
    supported: >-
      {auxiliary} is more useful as weak auxiliary evidence than as an equal local codebook input ({effect}).
    contrary: Fusion with {auxiliary} does not improve the base ensemble here ({effect}).

# Published values (paper, Table tab:followup-design-probes).
published:
  faust_reg:
    raw_response_noise: {clean: 0.361, best: 0.377}
    local_concatenation: {spectral: 0.697, with_dgm: 0.425}
    late_fusion: {base: 0.662, best: 0.673}
  tosca:
    raw_response_noise: {clean: 0.583, best: 0.597}
    local_concatenation: {spectral: 0.864, with_dgm: 0.818}
    late_fusion: {base: 0.857, best: 0.862}
tolerance: 0.02
