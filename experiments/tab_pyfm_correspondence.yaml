# tab:pyfm-correspondence -- descriptor-solver compatibility (paper, "Descriptor--Solver
# Compatibility"): WKS, HKS and DGM as (1) nearest-neighbour maps in descriptor space and (2) the
# descriptor term of a pyFM functional map refined by ZoomOut, on same-subject FAUST-Reg pairs.
#
# The paper names pyFM and ZoomOut but gives neither the basis size nor the weights; the values
# below are pyFM's own example notebook (docs/methods.md#functional-maps) and are read by
# experiments/correspondence_common.cpp (every key is required). The matching code is
# src/matching/ (functional_map.h, zoomout.h, evaluation.h).
#
# Direction (docs/conventions.md#map-direction): "source" is pyFM's mesh1 and "target" its mesh2. C is
# k_target x k_source (source coefficients -> target coefficients); the point map is indexed by
# TARGET vertex and holds source vertices (pyFM p2p_21 = NN of the rows of Phi_2 among the rows of
# Phi_1 C^T). The NN baseline uses the same direction: each target vertex takes the source vertex
# with the nearest descriptor. Errors are geodesic distances on the SOURCE mesh.
#
# Partial ground truth (one rule for every table that uses it, experiments/common.h): pairs are
# drawn only among the shapes that have a correspondence file (gt/) or are the reference shape, and
# within a pair only the vertices that have a ground-truth image count (geodesic errors and hits are
# taken over the target vertices with an image).
# The shares used are in the run record (ground_truth.<dataset>: shapes_with_ground_truth, shapes,
# evaluated_vertex_fraction) and, when any is below 100 %, in a table note. A dataset where no label
# has two shapes with ground truth prints "n/a: <reason>" in its cells (not a failure).
#
#   paper_repro table tab:pyfm-correspondence
#   paper_repro table tab:pyfm-correspondence --datasets faust_reg

caption: >-
  pyFM and ZoomOut correspondence diagnostic on 20 FAUST-Reg same-subject pairs.  Geodesic error is
  lower-is-better ($\downarrow$), while hit@10\% is higher-is-better ($\uparrow$).  DGM NN
  descriptors are competitive, but the standard functional-map optimization favors WKS in this
  setting.

datasets:
  - {role: faust_reg, name: synth_faust_reg}

# Paper: "20 FAUST-Reg same-subject pairs". Rule (correspondence_common.h same_label_pairs): subjects
# in sorted order, round-robin; the r-th pair of a subject is its poses (2r, 2r+1) in manifest order.
# 20 pairs over FAUST-Reg's 10 subjects = poses (0,1) and (2,3) of every subject. Ground truth is read
# from the manifest's gt/ files (both shapes index the reference template), not assumed.
pairs: 20

# The descriptors exactly as experiments/descriptors.yaml defines them (24 channels each), with their
# per-shape normalisation (DGM: z-score + signed log; HKS/WKS: none). The same matrix feeds the NN
# baseline and the functional-map descriptor term.
methods:
  - {name: WKS, descriptor: wks}
  - {name: HKS, descriptor: hks}
  - {name: DGM, descriptor: dgm}

matching:
  # Eigenpairs per shape (cotan stiffness + lumped mass of the workspace geometry, shift-invert
  # sigma = -0.01 as pyFM's eigsh). Must cover fit.k + zoomout.iterations * zoomout.step = 50.
  spectrum: {count: 50, shift: -0.01}
  mass: barycentric
  fit:
    k: 35                        # pyFM notebook: preprocess(n_ev=(35, 35)); the basis of C
    w_descriptor: 1.0            # pyFM notebook fit_params (pyFM's fit() default would be 0.1)
    w_laplacian: 1.0e-2          # notebook (default 1e-3); pyFM's sum-normalised (lambda_s - lambda_t)^2 weights
    w_dcomm: 1.0e-1              # notebook (default 1)
    w_orient: 0                  # notebook and default for the paper's use: orientation term off
    descriptor_subsample: 1      # keep all 24 descriptor columns (pyFM subsample_step)
    normalize_descriptors: true  # pyFM preprocess: each column divided by sqrt(d^T M d)
    init: zeros                  # pyFM optinit default; C[0,0] = sign * sqrt(area_t/area_s) fixed
    # Solver: Ceres LBFGS with scipy fmin_l_bfgs_b's stopping rules (functional_map.h defaults).
  # pyFM notebook: model.zoomout_refine(nit=15, step=1) after the fit: 35 -> 50 modes.
  zoomout: {iterations: 15, step: 1}

evaluation:
  # Mean geodesic error / sqrt(source area) (docs/methods.md#geodesic-error) and hit@10% of the geodesic
  # diameter, on `samples` target vertices drawn once per pair (the same points score every map);
  # heat-method distances (intrinsic Delaunay) from their ground-truth images. 500 samples as in
  # the original ZoomOut evaluation (docs/methods.md#geodesic-error); 0 = every vertex.
  samples: 500
  hit_fraction: 0.1
  seed: 13

published:
  faust_reg:
    WKS: {nn_error: 1.155, nn_hit: 0.216, pyfm_error: 0.754, pyfm_hit: 0.381}
    HKS: {nn_error: 1.209, nn_hit: 0.203, pyfm_error: 0.864, pyfm_hit: 0.339}
    DGM: {nn_error: 0.782, nn_hit: 0.450, pyfm_error: 1.205, pyfm_hit: 0.066}
tolerance: 0.05
