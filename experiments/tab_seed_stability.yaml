# tab:seed-stability -- Seed-count and seed-initialisation stability of DGM-VLAD (paper, Experimental
# Protocol, "Seed stability protocol"; discussed under "Seed stability").
#
# "We run seed-count and seed-initialization sweeps on FAUST-Reg with k in {8,16,24,32}, five random
# starts for the Euclidean random mode, and one deterministic run for each deterministic mode. We also
# run a confirmatory TOSCA sweep at k in {16,24} with three random starts and the same deterministic
# alternatives."
#
# Each row is one DGM descriptor (descriptors.yaml `dgm` with seeds.count and seeds.mode replaced)
# through the same aggregation and cosine retrieval. A euclidean_random row is the mean ± std of its
# runs, one run per random seed listed below (the seed draws the first FPS vertex; the rest of FPS is
# deterministic given it).
#
#   paper_repro table tab:seed-stability
#   paper_repro table tab:seed-stability --datasets faust_reg,tosca

caption: >-
  Seed-count and seed-initialization stability for DGM-VLAD.  mAP is higher-is-better ($\uparrow$).

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# The descriptor every row starts from; each row overrides seeds.count and seeds.mode (and
# seeds.random_seed for the random mode) through the usual `with:` deep merge. Deterministic rows do
# not set random_seed (their seeds do not use it), so the euclidean_deterministic k=24 row is
# descriptors.yaml's `dgm` unchanged and shares its cache entries and score with tab:fair-vlad.
descriptor:
  descriptor: dgm

# Seed counts and random starts per dataset role (the paper's main and confirmatory sweeps). The
# paper does not list its random seeds; these are consecutive seeds starting at the paper's runtime
# seed 13: FAUST-Reg 13..17 (five starts), TOSCA 13..15 (three starts).
sweeps:
  faust_reg:
    counts: [8, 16, 24, 32]
    random_seeds: [13, 14, 15, 16, 17]
  tosca:
    counts: [16, 24]
    random_seeds: [13, 14, 15]

# Row order within each k, as in the paper's table.
modes: [euclidean_deterministic, euclidean_random, geodesic_deterministic]

# The "±" of the random rows: `population` (ddof 0, numpy's np.std default, which a Python benchmark
# most likely used) or `sample` (ddof 1). The run record keeps both (std_population, std_sample).
spread: population

# Aggregation. The paper's euclidean_deterministic k=24 rows are the default DGM configuration, yet
# they match no other table exactly: FAUST-Reg 0.350 vs tab:fair-vlad's DGM 0.360 (VLAD-16 + PCA-96)
# and tab:native's DGM-VLAD 0.344 (VLAD-16, no PCA); TOSCA 0.604 vs 0.533 and 0.575. The sweep was
# presumably a separate run. The fair protocol of tab_fair_vlad.yaml is used: it is the paper's
# matched DGM-VLAD comparison, and it makes the k=24 euclidean_deterministic row equal tab:fair-vlad's
# DGM entry by construction (a check the tests make). Open point: the native reading is numerically
# closer on both datasets (|diff| 0.006 / 0.029 against 0.010 / 0.071) and the caption's name
# "DGM-VLAD" is tab:native's row name; `pca_dimensions: 0` below switches to it.
aggregation:
  kind: vlad
  clusters: 16              # paper: VLAD with 16 clusters
  seed: 13                  # paper: runtime seed 13 (k-means++ initialisation)
  restarts: 1
  max_iterations: 100
  samples_per_shape: 1000   # k-means fitting sample per shape (see tab_fair_vlad.yaml)
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 96        # the fair runs' PCA target; capped at n_shapes - 1 by the rank
  pca_whiten: false

# Published values (paper, Table tab:seed-stability), keyed "<seed mode> / <k>". `std` is the
# paper's "±" (its ddof is not stated). Compared on real datasets only.
published:
  faust_reg:
    euclidean_deterministic / 8: {map: 0.240, runs: 1}
    euclidean_random / 8: {map: 0.253, std: 0.031, runs: 5}
    geodesic_deterministic / 8: {map: 0.324, runs: 1}
    euclidean_deterministic / 16: {map: 0.279, runs: 1}
    euclidean_random / 16: {map: 0.303, std: 0.011, runs: 5}
    geodesic_deterministic / 16: {map: 0.280, runs: 1}
    euclidean_deterministic / 24: {map: 0.350, runs: 1}
    euclidean_random / 24: {map: 0.353, std: 0.015, runs: 5}
    geodesic_deterministic / 24: {map: 0.336, runs: 1}
    euclidean_deterministic / 32: {map: 0.359, runs: 1}
    euclidean_random / 32: {map: 0.382, std: 0.015, runs: 5}
    geodesic_deterministic / 32: {map: 0.368, runs: 1}
  tosca:
    euclidean_deterministic / 16: {map: 0.500, runs: 1}
    euclidean_random / 16: {map: 0.486, std: 0.009, runs: 3}
    geodesic_deterministic / 16: {map: 0.525, runs: 1}
    euclidean_deterministic / 24: {map: 0.604, runs: 1}
    euclidean_random / 24: {map: 0.582, std: 0.042, runs: 3}
    geodesic_deterministic / 24: {map: 0.620, runs: 1}
tolerance: 0.02             # |reproduced - published| accepted by verify (mAP)
