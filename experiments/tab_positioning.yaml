# tab:positioning -- positioning of the descriptor families the paper discusses (Related Work).
#
# Not a measurement: a small catalogue of descriptor families. What can be checked is checked: for
# every family that this project implements, `methods` names its descriptors in descriptors.yaml,
# and the module derives the "eig.?" column (does the descriptor need a Laplacian eigendecomposition?)
# and the "seed?" column (is it conditioned on seed vertices?) from those descriptor specs. A claim
# below that contradicts the implementation is an error naming this file, so the table cannot drift
# from the code. Families without an implementation here (geodesic distribution / eccentricity
# descriptors) give both columns as text and say so in the record.
#
#   paper_repro table tab:positioning

caption: >-
  Positioning of descriptor families discussed in this paper. The table separates the input signal
  from the statistics and aggregation stages, which is the main distinction needed to compare DGM
  with GMSD and classical spectral signatures.

families:
  - family: HKS / SI-HKS / WKS
    signal: pointwise spectral response
    methods: [hks, sihks, wks]        # descriptors.yaml; all three need eigenpairs, none has seeds
    eig: "yes"
    seed: "no"
    role: canonical spectral baselines
  - family: GMSD / moment spectral descriptors
    signal: moments of spectral signatures
    methods: [gmsd_hks, gmsd_wks]     # moments over HKS / WKS signatures
    eig: "yes"
    seed: "no"
    role: closest moment prior art
  - family: Geodesic distribution / eccentricity descriptors
    signal: geodesic maps/statistics
    # Rabin et al. 2010, Ion et al. 2008: not implemented here (the DGM geodesic-field modes are
    # the closest relatives), so the two columns below are the paper's words, not derived.
    methods: []
    eig: "no"
    seed: often
    role: geodesic-statistics prior art
  - family: DGM (this work)
    signal: seed-conditioned heat/\allowbreak geodesic fields
    methods: [dgm]
    eig: "no"
    seed: "yes"
    role: seed-field descriptor study
