# tab:pyfm-bandwidth -- DGM bandwidth diagnostic (paper, "Descriptor--Solver Compatibility"): is
# DGM's functional-map failure a basis-size problem? For each basis size k:
#   spec. NN   -- each shape's DGM descriptor low-passed to its own first k Laplacian modes,
#                 Phi_k Phi_k^T M D (src/matching/evaluation.h spectral_lowpass), then the
#                 descriptor nearest-neighbour map (target vertex -> nearest source vertex);
#   spec. CSAS -- CSAS (src/diagnostics/csas.h, held-out ridge R^2) between the two low-passed
#                 descriptors at ground-truth corresponding vertices;
#   pyFM       -- fit_functional_map with a k x k basis, then ZoomOut for zoomout.iterations steps
#                 (k -> k + 15), the same pipeline as tab:pyfm-correspondence with fit.k = k. pyFM
#                 receives the (unprojected) descriptors as in any pyFM run; its descriptor term
#                 projects them onto the k modes anyway.
# The paper gives the k grid and nothing else; every other value is tab:pyfm-correspondence's
# (pyFM notebook weights, docs/methods.md#functional-maps). Direction: see tab_pyfm_correspondence.yaml
# (p2p indexed by target vertex, pyFM p2p_21; errors on the source mesh / sqrt(source area)).
#
# Partial ground truth (one rule for every table that uses it, experiments/common.h): pairs are
# drawn only among the shapes that have a correspondence file (gt/) or are the reference shape, and
# within a pair only the vertices that have a ground-truth image count (errors and hits over the
# target vertices with an image, CSAS rows over the source vertices with one).
# The shares used are in the run record (ground_truth.<dataset>: shapes_with_ground_truth, shapes,
# evaluated_vertex_fraction) and, when any is below 100 %, in a table note. A dataset where no label
# has two shapes with ground truth prints "n/a: <reason>" in its cells (not a failure).
#
#   paper_repro table tab:pyfm-bandwidth

caption: >-
  DGM bandwidth diagnostic on 20 FAUST-Reg same-subject pairs.  Error columns are lower-is-better
  ($\downarrow$); hit@10\% and CSAS are higher-is-better ($\uparrow$).  The unprojected DGM
  nearest-neighbor baseline is 0.782 mean geodesic error and 0.450 hit@10\% diameter.

datasets:
  - {role: faust_reg, name: synth_faust_reg}

pairs: 20                         # the pairs of tab:pyfm-correspondence (same rule)
descriptor: {descriptor: dgm}     # experiments/descriptors.yaml dgm, per-shape z-score + signed log
bases: [32, 64, 96, 128]          # paper: k in {32, 64, 96, 128}

matching:
  # Needs max(bases) + zoomout.iterations * zoomout.step = 143 eigenpairs per shape.
  spectrum: {count: 143, shift: -0.01}
  mass: barycentric
  fit:
    k: 32                        # replaced by each row's k (must still be a valid value)
    w_descriptor: 1.0            # pyFM notebook weights, as tab:pyfm-correspondence
    w_laplacian: 1.0e-2
    w_dcomm: 1.0e-1
    w_orient: 0
    descriptor_subsample: 1
    normalize_descriptors: true
    init: zeros
  zoomout: {iterations: 15, step: 1}   # pyFM notebook zoomout_refine(nit=15, step=1)

evaluation:
  samples: 500                   # as tab:pyfm-correspondence
  hit_fraction: 0.1
  seed: 13

# CSAS conventions (diagnostics/csas.h defaults; the paper gives none): ridge weight 1e-3 on
# standardised channels, half of the corresponding pairs train the map, the rest score it.
csas: {lambda: 1.0e-3, train_fraction: 0.5, seed: 13}

published:
  faust_reg:
    unprojected: {nn_error: 0.782, nn_hit: 0.450}
    k32: {spec_nn_error: 1.089, spec_nn_hit: 0.118, spec_csas: 0.743, pyfm_error: 1.169, pyfm_hit: 0.148}
    k64: {spec_nn_error: 1.080, spec_nn_hit: 0.163, spec_csas: 0.668, pyfm_error: 1.081, pyfm_hit: 0.221}
    k96: {spec_nn_error: 0.996, spec_nn_hit: 0.280, spec_csas: 0.669, pyfm_error: 1.056, pyfm_hit: 0.243}
    k128: {spec_nn_error: 0.788, spec_nn_hit: 0.446, spec_csas: 0.835, pyfm_error: 0.992, pyfm_hit: 0.264}
tolerance: 0.05
