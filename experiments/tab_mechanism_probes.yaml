# tab:mechanism-probes -- mechanism probes extracted from non-leading experiments (paper, Appendix
# "Design Probe and Negative-Insight Summaries"; main text "Negative Evidence as Design Signal" and
# the decimation sanity check at the end of the correspondence section).
#
# Every cell is text; every number in it is computed here and recorded in the run record:
#   Noisy heat-method fields  heat-method DGM field + Gaussian noise (sigma * rms of each seed's
#                             geodesic-distance column, before the log transform; DgmOptions::noise_sigma):
#                             VLAD mAP clean vs the best sigma of the grid (and the pooled mAP, which
#                             the paper quotes for TOSCA), per dataset.
#   Cross-shape alignment     the linear CSAS R^2 ordering recorded by tab:csas-extended (run as a
#                             dependency); "not available" when that table cannot run.
#   Symmetry seed curve       left/right side balanced accuracy (diagnostics/side_classifier.h, linear
#                             logistic, leave-one-shape-out) of the per-shape-normalised DGM local
#                             descriptor for k seeds in three seed modes, on the FAUST view's side
#                             labels (tab:symmetry-side's rule: side/ files, else side_fallback).
#   Negative heat values      the fraction of raw Eq. 1 responses (vertex x seed x scale) that are < 0,
#                             over the dataset, and the Pearson correlation of each vertex's negative
#                             fraction with mesh-quality proxies (diagnostics/mesh_quality.h).
#   Decimated FAUST           every FAUST shape jittered (normal noise) then quadric-decimated to 50 %
#                             of its vertices: distinct topology hashes (face list only) and implicit
#                             vs heat-method DGM-VLAD mAP, codebook fitted on the decimated set.
#
# Each probe's `interpretation` holds the Interpretation column's two sentences: `supported`, the
# paper's reading, printed when the computed numbers support it (the test is named beside it), and
# `contrary`, printed otherwise. {name} placeholders are filled with computed text.
#
#   paper_repro table tab:mechanism-probes
#   paper_repro table tab:mechanism-probes --datasets faust_reg,tosca

caption: >-
  Mechanism probes extracted from non-leading experiments.  The probes turn ranking shortfalls into
  testable statements about descriptor design, solver compatibility, and discretization.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# The DGM-VLAD native path of tab:field-time (VLAD 16, no PCA): the paper's clean FAUST heat-method
# value (0.125) is that table's heat_method_geodesic entry.
aggregation:
  kind: vlad
  clusters: 16
  seed: 13
  samples_per_shape: 1000
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 0

# "Pooled descriptors" (the paper's TOSCA 0.505 -> 0.547): mean pooling of the local descriptors.
pooled_aggregation:
  kind: pooling

noisy_heat_method:
  method: {descriptor: dgm, with: {field: heat_method_geodesic, heat_method_mode: intrinsic_delaunay}}
  # The paper quotes sigma = 0.01 (FAUST) and 0.20 (TOSCA) as the best of its grid, which it does not
  # list; this grid contains both and one value between. One full heat-method DGM pass per sigma.
  sigmas: [0.01, 0.05, 0.2]
  seed: 13
  # supported: on every dataset the best-sigma gain is below the implicit-DGM gap (implicit mAP minus
  # the clean heat-method mAP); {comparison}: "<dataset>: gain <g> vs implicit-DGM gap <d>; ...".
  interpretation:
    supported: >-
      Small perturbations can improve precise distance fields, but the gain is much smaller than the
      gap to implicit DGM ({comparison}).  Useful roughness is therefore structured, not arbitrary noise.
    contrary: >-
      Noise gains are not small against the implicit-DGM gap here ({comparison}), so this probe does
      not separate structured from arbitrary roughness.

cross_shape_alignment:
  table: tab:csas-extended
  role: faust_reg
  metric: csas_r2          # the record key of the linear CSAS R^2 in tab:csas-extended's rows
  # supported: DGM ranks in the less aligned half of the ordering (no placeholders).
  interpretation:
    supported: >-
      DGM can be locally discriminative while violating the coordinate-comparability assumption used
      by functional maps; CSAS diagnoses this interface independently of retrieval accuracy.
    contrary: >-
      DGM is not among the least aligned descriptors here, so the coordinate-comparability reading is
      not supported.

symmetry:
  role: faust_reg          # the view whose side labels are used (synthetic: side/<id>.txt from the generator)
  method: {descriptor: dgm}
  seed_counts: [4, 8, 16, 24, 48]
  random_seeds: [13, 14, 15, 16, 17]   # euclidean_random: five repeats, mean reported
  shapes: 20               # as tab:symmetry-side (20 FAUST-Reg meshes), spread evenly over the view
  folds: 0                 # leave-one-shape-out
  max_train_rows_per_shape: 500   # training rows sampled per shape (bounds the logistic fits)
  # Interpretation threshold: a largest across-mode spread at fixed k above this is a seed-frame effect.
  seed_frame_effect: 0.05
  # Side labels follow tab:symmetry-side's rule (experiments/contract_common.h): the view's side/
  # files, only the shapes that have one (up to `shapes`, spread over them; a note says k of n when
  # some lack one); when no shape has one (real FAUST-Reg), this coordinate rule -- the same as
  # tab:symmetry-side's side_fallback, so both tables label real data alike; `none` turns it off and
  # the row then reads "n/a: <dataset>: no side labels ...".
  side_fallback:
    axis: 0
    margin_edges: 0.75
  # supported: the largest across-mode spread at one k exceeds seed_frame_effect; {spreads}: "the seed
  # mode moves it by up to <a> at fixed k, k by up to <b> within a mode".
  interpretation:
    supported: >-
      Symmetry information is a controllable design axis governed by the seed frame, not simply by the
      number of seeds ({spreads}).
    contrary: The seed frame barely changes side information here ({spreads}).

negative_heat:
  method: {descriptor: dgm}  # the paper's Eq. 1 system (system: paper in descriptors.yaml)
  correlation_shapes: 8      # shapes (spread evenly) whose vertexwise negative fraction is correlated
  near_zero: 0.2             # |r| below this reads as "near zero" in the interpretation
  # supported: the largest mean |r| over the proxies and datasets is below near_zero; {largest}:
  # "largest |r| = <r>".
  interpretation:
    supported: >-
      The sign pattern is not just a local bad-triangle artifact ({largest}).  The practical ``heat''
      response is a signed cotangent-resolvent signal.
    contrary: The sign pattern follows mesh quality in part ({largest}), so bad triangles contribute to it.

decimation:
  role: faust_reg
  vertex_fraction: 0.5     # "50 % simplification": half the vertices kept (perturb.h decimation)
  # "Tiny random geometric jitter": normal displacement of 1e-4 x bounding-box diagonal (the noise
  # perturbation), applied before decimation so the collapse order differs between shapes.
  jitter: 1.0e-4
  seed: 13
  # supported: implicit DGM-VLAD beats heat-method VLAD on the decimated set (no placeholders).
  interpretation:
    supported: >-
      The implicit-field advantage is not explained solely by the original shared FAUST tessellation,
      although benchmark homogeneity still affects the magnitude of the effect.
    contrary: >-
      After re-tessellation the implicit field no longer beats the heat-method field, so the shared
      tessellation may explain the implicit-field advantage.

# Published values (paper, Table tab:mechanism-probes and the main text).
published:
  faust_reg:
    noisy_heat_method: {clean: 0.125, best: 0.133, best_sigma: 0.01}
    # Paper: "Euclidean seed frames reach 0.868-0.887 side balanced accuracy at k=4" (the two Euclidean
    # modes, which one is which is not said) and "geodesic seeds rise from 0.650 at k=4 to about 0.81 by k=16".
    symmetry_seed_curve:
      geodesic_deterministic: {"4": 0.650, "16": 0.81}
    negative_heat: {negative_fraction: 0.475}
    decimated: {implicit_dgm: 0.344, heat_method: 0.136, topology_hashes: 100}
  tosca:
    noisy_heat_method: {clean: 0.534, best: 0.555, best_sigma: 0.20, clean_pooled: 0.505, best_pooled: 0.547}
    negative_heat: {negative_fraction: 0.462}
tolerance: 0.02
