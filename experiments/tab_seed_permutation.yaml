# tab:seed-permutation -- Vertex-reordering stability of DGM per seed mode (paper, Appendix table;
# protocol in "Seed stability protocol": "Vertex reordering is tested by recomputing descriptors
# after a random permutation and aligning local descriptors back to the original order").
#
# For each checked shape and seed mode:
#   1. renumber the vertices with a random permutation (new vertex i = old vertex perm[i], faces
#      remapped, so the surface is the same);
#   2. recompute the DGM local descriptor of the renumbered mesh from scratch (operators, seeds,
#      Eq. 1-2, moments) and normalise it as the workspace does (per-shape z-score + signed log);
#   3. local rel. L2 = ||D_perm aligned back - D||_F / ||D||_F, with D the cached original descriptor;
#   4. global cosine = cos(g(D), g(D_perm)), g the global descriptor of `aggregation` below (the
#      same fitted encoder for both, so only the local descriptors differ).
# Both are averaged over the checked shapes; the run record keeps every shape's values, the minimum
# cosine and the maximum error.
# What to expect (paper): deterministic modes are invariant up to rounding (FPS ties are broken by
# coordinates, not indices); euclidean_random is not, because its random start is a vertex index.
#
#   paper_repro table tab:seed-permutation
#   paper_repro table tab:seed-permutation --datasets faust_reg,tosca

caption: >-
  Vertex-reordering stability. Global cosine is higher-is-better ($\uparrow$), while local relative
  $L_2$ error is lower-is-better ($\downarrow$). Deterministic seed modes are invariant up to numerical
  precision after aligning local descriptors back to the original vertex order; random Euclidean FPS
  is not.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# The descriptor checked: descriptors.yaml `dgm` (k = 24, the paper's default), with seeds.mode
# replaced by each mode below (random_seed stays 13 for euclidean_random, the paper's runtime seed).
descriptor:
  descriptor: dgm

modes: [euclidean_deterministic, euclidean_random, geodesic_deterministic]

# Shapes checked per dataset, spread evenly over the manifest (0 = all). The paper does not say how
# many; each check is one full extra DGM extraction per mode, so 10 keeps the table cheap while
# covering several subjects/classes.
shapes: 10

# The permutation of shape i is random_permutation(#V, Rng(permutation_seed).split(i)): fixed, and
# independent of which other shapes are checked.
permutation_seed: 13

# The global code: mean/std/max pooling of the local channels, cosine (tab:native's pooled DGM
# path; no fitted model, so "the same encoder" is automatic). The paper does not name the global
# descriptor; pooling is the reading its numbers support: on the small synthetic benchmark the
# random-FPS cosine is 0.992 / 0.993 pooled (paper: 0.994 / 0.977), but 0.43 / 0.78 through the fair
# VLAD-16 + PCA-96 encoder and 0.25 / 0.51 through VLAD-16 without PCA (the per-cluster residuals
# change much more than pooled statistics when the seeds move). Any aggregation protocol can be set
# here; a fitted one (VLAD, PCA) is fitted once on the original descriptors and applied unchanged to
# the permuted shape, so only the local descriptors differ.
aggregation:
  kind: pooling

cosine_decimals: 6          # the paper prints 1.000000 / 0.994013; rel. L2 is printed as 2.57e-12

# Published values (paper, Table tab:seed-permutation), keyed by seed mode. Compared on real
# datasets only; the tolerance is meant for the cosine (the deterministic rel. L2 values are
# rounding noise: any value below the tolerance reproduces them).
published:
  faust_reg:
    euclidean_deterministic: {global_cosine: 1.000000, local_rel_l2: 2.57e-12}
    euclidean_random: {global_cosine: 0.994013, local_rel_l2: 5.60e-01}
    geodesic_deterministic: {global_cosine: 1.000000, local_rel_l2: 2.89e-12}
  tosca:
    euclidean_deterministic: {global_cosine: 1.000000, local_rel_l2: 5.90e-11}
    euclidean_random: {global_cosine: 0.976712, local_rel_l2: 7.81e-01}
    geodesic_deterministic: {global_cosine: 1.000000, local_rel_l2: 1.52e-11}
tolerance: 0.02
