# The declared convention space of `paper_repro explain` (src/repro/explain.h): every choice the
# paper's text leaves open (docs/conventions.md), each with the
# value the paper configs use FIRST and its alternatives, written as config overrides:
#
#   set:    {<path>: <value>}   `descriptors:<path>` replaces a key of experiments/descriptors.yaml
#                               (created if absent; its parent must exist); a table path replaces
#                               the key only where the table's YAML has it (`*` = every key/element)
#   create: {<path>: <value>}   a table path created where its parent exists (keys a table may omit)
#
# The path syntax is the one of `paper_repro table <label> --set <path>=<value>` (repro/config.h).
# `explain` checks that every first value changes nothing in the configs (so the defaults are the
# published pipeline exactly) and that every alternative changes something in each table it touches.
#
# A convention touches the cells of its `methods` in every explained table, or only in `tables`
# when that is given. `methods:` below says which published cells belong to which method.

search:
  exhaustive_limit: 32     # at most this many combinations: all of them are evaluated
  restarts: 2              # coordinate search: the defaults plus 2 seeded random starts
  max_sweeps: 4            # sweeps over the conventions per start (stops earlier when none moves)
  max_evaluations: 150     # distinct combinations scored per search, at most
  seed: 13
  search_when_defaults_fit: false   # a method whose cells all reproduce with the configs' values is not searched

# `paper_repro explain` without labels explains these tables.
tables: [tab:fair-vlad, tab:native, tab:pyfm-correspondence, tab:robustness-fixed, tab:heat-steps]

# Which published cells are whose. rows/keys are globs on the record's rows and dotted keys;
# `entries` are the names of a table's `methods:` list kept when it is re-run for one method.
methods:
  DGM:
    tab:fair-vlad: {rows: [DGM]}
    tab:native: {rows: [DGM-VLAD, DGM]}
    tab:pyfm-correspondence: {rows: [DGM]}
    tab:robustness-fixed: {rows: ["*"], keys: ["DGM-VLAD.*"], entries: [DGM-VLAD]}
    tab:heat-steps: {rows: ["*"]}
  HKS:
    tab:fair-vlad: {rows: [HKS]}
    tab:native: {rows: [HKS]}
    tab:pyfm-correspondence: {rows: [HKS]}
    tab:robustness-fixed: {rows: ["*"], keys: ["HKS-VLAD.*"], entries: [HKS-VLAD]}
  WKS:
    tab:fair-vlad: {rows: [WKS]}
    tab:native: {rows: [WKS]}
    tab:pyfm-correspondence: {rows: [WKS]}
    tab:robustness-fixed: {rows: ["*"], keys: ["WKS-VLAD.*"], entries: [WKS-VLAD]}
  SI-HKS:
    tab:fair-vlad: {rows: [SI-HKS]}
    tab:native: {rows: [SI-HKS]}

conventions:
  # ---------------------------------------------------------------- DGM (descriptors.yaml `dgm`)
  - name: heat_system
    text: sign of L in Eq. 1
    methods: [DGM]
    values:
      - {name: paper, text: "M - tL_psd (libigl-sign cotmatrix; indefinite)", set: {"descriptors:dgm.heat.system": paper}}
      - {name: as_written, text: "M + tL_psd (the Notation's L; SPD)", set: {"descriptors:dgm.heat.system": as_written}}
  - name: dgm_zscore_scope
    text: DGM z-score scope (Algorithm 1 step 6)
    methods: [DGM]
    values:
      - {name: per_shape, set: {"descriptors:dgm.normalization": per_shape}}
      - {name: dataset, text: statistics over the fitting shapes, set: {"descriptors:dgm.normalization": dataset}}
      - {name: none, text: raw moments, set: {"descriptors:dgm.normalization": none}}
  - name: dgm_mass
    text: DGM lumped mass matrix
    methods: [DGM]
    values:
      - {name: barycentric, set: {"descriptors:dgm.mass": barycentric}}
      - {name: voronoi, text: Meyer mixed Voronoi areas, set: {"descriptors:dgm.mass": voronoi}}
  - name: seed_mode
    text: DGM seed selection
    methods: [DGM]
    values:
      - {name: euclidean_deterministic, set: {"descriptors:dgm.seeds.mode": euclidean_deterministic}}
      - {name: geodesic_deterministic, set: {"descriptors:dgm.seeds.mode": geodesic_deterministic}}
      - {name: euclidean_random, text: "random Euclidean FPS start (seed 13)", set: {"descriptors:dgm.seeds.mode": euclidean_random}}
  - name: step_time
    text: multistep time splitting (each step at t or at t/steps)
    methods: [DGM]
    tables: [tab:heat-steps]   # with one step both readings are the same solve
    values:
      - {name: full, text: every step at the full t, set: {"descriptors:dgm.heat.step_time": full}}
      - {name: split, text: each step at t/steps, set: {"descriptors:dgm.heat.step_time": split}}

  # ---------------------------------------------------------------- HKS (descriptors.yaml `hks`)
  - name: hks_grid
    text: HKS time grid
    methods: [HKS]
    values:
      - {name: pyfm, text: "pyFM auto_HKS: geomspace(4 ln10/|l|_max, 4 ln10/|l|_1)", set: {"descriptors:hks.grid": pyfm}}
      - {name: fixed, text: "fixed t = 1024 * 1.32^k (Shape Google)", set: {"descriptors:hks.grid": fixed}}
      - {name: sun, text: "Sun et al.: the same bounds from the signed eigenvalues", set: {"descriptors:hks.grid": sun}}
  - name: hks_zero_mode
    text: HKS keeps lambda_0
    methods: [HKS]
    values:
      - {name: kept, text: kept (pyFM), set: {"descriptors:hks.keep_zero_mode": true}}
      - {name: dropped, text: "dropped (Rodola's calc_HKS)", set: {"descriptors:hks.keep_zero_mode": false}}
  - name: hks_scaling
    text: HKS heat-trace scaling
    methods: [HKS]
    values:
      - {name: scaled, text: divided by the heat trace (pyFM mesh_HKS), set: {"descriptors:hks.scaled": true}}
      - {name: unscaled, set: {"descriptors:hks.scaled": false}}
  - name: hks_spectrum_size
    text: HKS eigenpairs
    methods: [HKS]
    values:
      - {name: "48", text: the paper's 48, set: {"descriptors:hks.spectrum.count": 48}}
      - {name: "100", set: {"descriptors:hks.spectrum.count": 100}}
  - name: hks_spectrum_sign
    text: sign of L in the HKS spectrum
    methods: [HKS]
    values:
      - {name: psd, set: {"descriptors:hks.spectrum.sign": psd}}
      - {name: libigl_pyfm, text: "-L into pyFM (sorted |l| beside reversed modes)", set: {"descriptors:hks.spectrum.sign": libigl_pyfm}}
      - {name: libigl_signed, text: "-L, signed eigenvalues (HKS = sum e^{+tl} phi^2)", set: {"descriptors:hks.spectrum.sign": libigl_signed}}
  - name: hks_local_normalization
    text: HKS local z-score + signed log before aggregation
    methods: [HKS]
    values:
      - {name: none, set: {"descriptors:hks.normalization": none}}
      - {name: per_shape, set: {"descriptors:hks.normalization": per_shape}}
  - name: hks_mass
    text: HKS lumped mass matrix
    methods: [HKS]
    values:
      - {name: barycentric, set: {"descriptors:hks.mass": barycentric}}
      - {name: voronoi, set: {"descriptors:hks.mass": voronoi}}

  # ---------------------------------------------------------------- WKS (descriptors.yaml `wks`)
  - name: wks_grid
    text: WKS energy grid
    methods: [WKS]
    values:
      - {name: aubry, text: "Aubry: linspace(log l_1, log l_max/1.02), sigma = f * step", set: {"descriptors:wks.grid": aubry}}
      - {name: pyfm, text: "pyFM: sigma = 7 (log range)/n, e in [log l_1 + 2 sigma, log l_max - 2 sigma]", set: {"descriptors:wks.grid": pyfm}}
  - name: wks_sigma
    text: WKS bandwidth factor (Aubry grid)
    methods: [WKS]
    values:
      - {name: "6", text: "wks_variance = 6 (Aubry)", set: {"descriptors:wks.variance_factor": 6.0}}
      - {name: "3", set: {"descriptors:wks.variance_factor": 3.0}}
      - {name: "12", set: {"descriptors:wks.variance_factor": 12.0}}
  - name: wks_spectrum_size
    text: WKS eigenpairs
    methods: [WKS]
    values:
      - {name: "48", set: {"descriptors:wks.spectrum.count": 48}}
      - {name: "100", set: {"descriptors:wks.spectrum.count": 100}}
  - name: wks_spectrum_sign
    text: sign of L in the WKS spectrum
    methods: [WKS]
    values:
      - {name: psd, set: {"descriptors:wks.spectrum.sign": psd}}
      - {name: libigl_pyfm, text: "-L into pyFM auto_WKS (sorted |l| beside reversed modes)", set: {"descriptors:wks.spectrum.sign": libigl_pyfm}}
  - name: wks_local_normalization
    text: WKS local z-score + signed log before aggregation
    methods: [WKS]
    values:
      - {name: none, set: {"descriptors:wks.normalization": none}}
      - {name: per_shape, set: {"descriptors:wks.normalization": per_shape}}
  - name: wks_mass
    text: WKS lumped mass matrix
    methods: [WKS]
    values:
      - {name: barycentric, set: {"descriptors:wks.mass": barycentric}}
      - {name: voronoi, set: {"descriptors:wks.mass": voronoi}}

  # ---------------------------------------------------------------- SI-HKS (descriptors.yaml `sihks`)
  - name: sihks_grid
    text: SI-HKS time grid
    methods: [SI-HKS]
    values:
      - name: shrec11
        text: "t0 = 0.01, tau = 0..15 step 1/16 (SHREC'11)"
        set: {"descriptors:sihks.t0": 0.01, "descriptors:sihks.tau_min": 0.0, "descriptors:sihks.tau_max": 15.0}
      - name: bronstein
        text: "t = 2^tau, tau = 1..25 step 1/16 (Bronstein's sihks.m)"
        set: {"descriptors:sihks.t0": 1.0, "descriptors:sihks.tau_min": 1.0, "descriptors:sihks.tau_max": 25.0}
  - name: sihks_log_fft_step
    text: SI-HKS derivative of log h before the |FFT|
    methods: [SI-HKS]
    values:
      - {name: analytic, text: "analytic d/dtau log h (sihks.m)", set: {"descriptors:sihks.derivative": analytic}}
      - {name: finite_difference, text: "diff(log h)", set: {"descriptors:sihks.derivative": finite_difference}}
      - {name: second_difference, text: "an extra difference (Get_Signature.m)", set: {"descriptors:sihks.derivative": second_difference}}
  - name: sihks_spectrum_sign
    text: sign of L in the SI-HKS spectrum
    methods: [SI-HKS]
    values:
      - {name: psd, set: {"descriptors:sihks.spectrum.sign": psd}}
      - {name: libigl_pyfm, set: {"descriptors:sihks.spectrum.sign": libigl_pyfm}}
      - {name: libigl_signed, set: {"descriptors:sihks.spectrum.sign": libigl_signed}}
  - name: sihks_local_normalization
    text: SI-HKS local z-score + signed log before aggregation
    methods: [SI-HKS]
    values:
      - {name: none, set: {"descriptors:sihks.normalization": none}}
      - {name: per_shape, set: {"descriptors:sihks.normalization": per_shape}}

  # ---------------------------------------------------------------- aggregation (the tables' YAML)
  - name: vlad_normalization
    text: VLAD normalisation
    methods: [DGM, HKS, WKS, SI-HKS]
    tables: [tab:fair-vlad, tab:native, tab:robustness-fixed, tab:heat-steps]
    values:
      - name: ssr_intra_l2
        text: signed sqrt + intra-L2 + L2
        set: {"aggregation.normalization": [signed_sqrt, intra_l2, l2], "aggregations.*.normalization": [signed_sqrt, intra_l2, l2]}
      - name: l2
        text: plain L2 (vl_vlad default)
        set: {"aggregation.normalization": [l2], "aggregations.*.normalization": [l2]}
      - name: ssr_l2
        text: signed sqrt + L2
        set: {"aggregation.normalization": [signed_sqrt, l2], "aggregations.*.normalization": [signed_sqrt, l2]}
  - name: pca_whitening
    text: PCA whitening of the global codes
    methods: [DGM, HKS, WKS, SI-HKS]
    tables: [tab:fair-vlad, tab:robustness-fixed, tab:heat-steps]
    values:
      - {name: "off", create: {"aggregation.pca_whiten": false, "aggregations.*.pca_whiten": false}}
      - {name: "on", create: {"aggregation.pca_whiten": true, "aggregations.*.pca_whiten": true}}

  # ---------------------------------------------------------------- correspondence tables
  - name: map_direction
    text: point-map direction
    methods: [DGM, HKS, WKS]
    tables: [tab:pyfm-correspondence]
    values:
      - {name: target_to_source, text: "p2p_21, errors on the source", create: {"evaluation.map_direction": target_to_source}}
      - {name: source_to_target, text: pair roles swapped, create: {"evaluation.map_direction": source_to_target}}
      - {name: misread, text: p2p_21 read as p2p_12, create: {"evaluation.map_direction": misread}}
  - name: error_normalization
    text: geodesic-error normalisation
    methods: [DGM, HKS, WKS]
    tables: [tab:pyfm-correspondence]
    values:
      - {name: sqrt_area, text: "/ sqrt(area) (pyFM eval)", create: {"evaluation.error_normalization": sqrt_area}}
      - {name: diameter, text: / geodesic diameter, create: {"evaluation.error_normalization": diameter}}

  # ---------------------------------------------------------------- robustness tables
  - name: perturbed_scale
    text: unit-area rescale after a perturbation
    methods: [DGM, HKS, WKS]
    tables: [tab:robustness-fixed]
    values:
      - {name: unit_area, text: re-centred and rescaled to unit area, create: {perturbed_scale: unit_area}}
      - {name: none, text: "kept in the clean shape's frame", create: {perturbed_scale: none}}
  - name: perturbed_normalization
    text: per-shape statistics of the perturbed shapes
    methods: [DGM]
    tables: [tab:robustness-fixed]
    values:
      - {name: own, text: each perturbed shape's own z-score, create: {perturbed_normalization: own}}
      - {name: clean_shape, text: statistics frozen from the clean shape, create: {perturbed_normalization: clean_shape}}
      - {name: skipped, text: no normalisation of the perturbed descriptors, create: {perturbed_normalization: skipped}}
