# tab:synchronized-seed-dgm -- ground-truth seed synchronisation (paper, "Descriptor--Solver
# Compatibility"): "we select deterministic seeds on the source shape and copy the seed indices to
# the target through the known correspondence before recomputing DGM". Per seed frame:
#   independent  -- each shape's own deterministic FPS seeds (the cached descriptors.yaml DGM);
#   synchronized -- the target's DGM recomputed with the source's seeds mapped through the
#                   ground truth (DgmOptions::explicit_seeds), everything else unchanged.
# Columns: overlap = fraction of the target's seeds that are ground-truth images of the source's
# seeds (exactly 1 when synchronised); CSAS between the two descriptors (held-out ridge R^2,
# diagnostics/csas.h); NN err. = descriptor nearest-neighbour map; pyFM = fit at 128 modes + ZoomOut
# (the paper: "at 128 functional-map modes"), the pipeline of tab:pyfm-bandwidth's k = 128 row.
# Direction conventions: see tab_pyfm_correspondence.yaml (p2p indexed by target vertex).
#
# Partial ground truth (one rule for every table that uses it, experiments/common.h): pairs are
# drawn only among the shapes that have a correspondence file (gt/) or are the reference shape, and
# within a pair only the vertices that have a ground-truth image count (errors and hits over target
# vertices with an image, CSAS rows over source vertices with one).
# Seeds: in the synchronized policy a source seed with no ground-truth image on the target moves to
# the nearest source vertex (Euclidean, lowest index on ties) that has one, and the source DGM is
# recomputed on the moved seeds, so both shapes use the same seed frame; independent seeds need no
# ground truth (overlap counts the images of the source seeds that have one).
# The shares used are in the run record (ground_truth.<dataset>: shapes_with_ground_truth, shapes,
# evaluated_vertex_fraction, seeds_moved_fraction) and, when any is below 100 %, in a table note. A
# dataset where no label has two shapes with ground truth prints "n/a: <reason>" in its cells (not a
# failure).
#
#   paper_repro table tab:synchronized-seed-dgm

caption: >-
  Ground-truth seed synchronization diagnostic on 20 FAUST-Reg same-subject pairs at 128
  functional-map modes.  Overlap, CSAS, and hit@10\% are higher-is-better ($\uparrow$); error
  columns are lower-is-better ($\downarrow$).

datasets:
  - {role: faust_reg, name: synth_faust_reg}

pairs: 20                         # the pairs of tab:pyfm-correspondence (same rule)

# Deterministic seed frames (paper, Seed Selection): Euclidean FPS (the descriptors.yaml default) and
# graph-geodesic FPS; both start from the same rule, so the policies differ only in the target seeds.
seed_frames:
  - {name: Euclidean, descriptor: dgm}
  - {name: Geodesic, descriptor: dgm, with: {seeds: {mode: geodesic_deterministic}}}
policies: [independent, synchronized]

matching:
  spectrum: {count: 143, shift: -0.01}   # 128 + 15 ZoomOut steps
  mass: barycentric
  fit:
    k: 128                       # paper: 128 functional-map modes
    w_descriptor: 1.0            # pyFM notebook weights, as tab:pyfm-correspondence
    w_laplacian: 1.0e-2
    w_dcomm: 1.0e-1
    w_orient: 0
    descriptor_subsample: 1
    normalize_descriptors: true
    init: zeros
  zoomout: {iterations: 15, step: 1}

evaluation:
  samples: 500
  hit_fraction: 0.1
  seed: 13

csas: {lambda: 1.0e-3, train_fraction: 0.5, seed: 13}   # as tab:pyfm-bandwidth

published:
  faust_reg:
    Euclidean / independent: {overlap: 0.071, csas: 0.740, nn_error: 0.750, pyfm_error: 1.010, pyfm_hit: 0.248}
    Euclidean / synchronized: {overlap: 1.000, csas: 0.831, nn_error: 0.607, pyfm_error: 0.834, pyfm_hit: 0.375}
    Geodesic / independent: {overlap: 0.179, csas: 0.737, nn_error: 0.784, pyfm_error: 1.024, pyfm_hit: 0.227}
    Geodesic / synchronized: {overlap: 1.000, csas: 0.827, nn_error: 0.447, pyfm_error: 0.848, pyfm_hit: 0.381}
tolerance: 0.05
