# Local descriptor definitions shared by the experiment configs (`descriptor: <name>`).
#
# Paper, "Implementation defaults": 24 seeds, four DGM scales {0.01, 0.03, 0.07, 0.15}, a six-channel
# moment set, 48 spectral eigenpairs for HKS/WKS/SI-HKS, 24 HKS times or WKS bins. Everything the
# paper leaves open is written out below with the value the paper experiments use and why
# (docs/conventions.md). Changing a value here changes the cache key, so results are recomputed.
#
# Every mesh is centred and scaled to unit total area before any descriptor (paper, Notation:
# "meshes are area-normalized by the benchmark preprocessing code").

dgm:
  family: dgm
  # Lumped mass: barycentric A_f/3 per corner (pyFM, geometry-central, CGAL). The paper says only
  # "lumped mass matrix"; `voronoi` (Meyer mixed areas) is the alternative.
  mass: barycentric
  seeds:
    count: 24                        # paper: k = 24
    # Paper, Seed Selection: deterministic Euclidean FPS is listed first in Algorithm 1 and is the
    # mode whose FAUST-Reg seed sweep (0.350 at k=24) sits closest to the fair-VLAD DGM row.
    # Alternatives: geodesic_deterministic, euclidean_random (variance probe only).
    mode: euclidean_deterministic
    random_seed: 13                  # used only by euclidean_random; paper runtime seed 13
  heat:
    scales: [0.01, 0.03, 0.07, 0.15]  # paper: four DGM scales
    epsilon: 1.0e-8                   # paper Eq. 1: eps = 1e-8
    # Sign of L (Eq. 1): docs/conventions.md#sign-of-l. `as_written` = M + tL_psd (SPD, the Notation section's
    # stiffness L); `paper` = M - tL_psd (indefinite, libigl-sign cotmatrix). Only `paper` reproduces
    # the paper's own tab:heat-response-diagnostics (mean negative fraction 0.47, responses ~1e4),
    # so the paper experiments use it. tab:heat-response-diagnostics reports both.
    system: paper
    # The indefinite system cannot use Cholesky but is symmetric: CHOLMOD simplicial LDL^T without
    # pivoting (the pattern analysed once for the four scales), every block solve checked; a scale
    # falls back to UMFPACK LU when a pivot is near zero or a backward error exceeds 1e-12 (run
    # records: heat_solves.<dataset>.lu_fallbacks). umfpack_lu is the alternative; both give the same
    # descriptor to round-off. (spd_factorization: cholmod_supernodal is used when system = as_written.)
    # mumps_ldlt (MUMPS multifrontal LDL^T) is faster on large meshes (0.57-0.87x the simplicial bound
    # at 110k vertices) but 1.5-2.3x slower at 7k, and its calls are serialised process-wide; see
    # mumps_min_vertices below for the size rule that picks it. Another kind here (umfpack_lu,
    # eigen_ldlt, mumps_ldlt) is used at every size and needs mumps_min_vertices: none.
    indefinite_factorization: cholmod_ldlt
    # The size rule: a mesh with at least this many vertices factorises the paper system with
    # mumps_ldlt, a smaller one with cholmod_ldlt. 45000 is where the two bounds cross
    # (scripts/bench-scale.sh, 1 thread, CPU medians of two runs: MUMPS/LDL^T bound 1.69-2.29 at
    # 6,910 vertices, 1.18-1.30 at 27,634, 0.57-0.58 at 110,530, interpolated to 1.0 at 38k-47k over
    # these and an earlier run), so a mesh takes the faster of the two up to that spread; the built-in
    # benchmark and FAUST (<7k) stay on cholmod_ldlt. `none` keeps cholmod_ldlt at every size (the
    # alternative; the descriptor agrees to 1e-9 either way). A descriptor's cache key names
    # mumps_ldlt only for a mesh the rule switches.
    mumps_min_vertices: 45000
    steps: 1                          # one implicit step; tab:heat-steps varies it
    # With steps > 1: every step solves at the full t (the paper's "sequential implicit smoothing":
    # the diffusion time grows to steps*t, one factorisation per scale) or at t/steps (`split`, the
    # total time stays t). tab:heat-steps' published rows are read as `full`.
    step_time: full
  # Paper: m_t(x) = [mean, variance, skew, kurtosis, min, max]; population moments, excess kurtosis.
  moments: [mean, variance, skewness, kurtosis, min, max]
  # Paper: "feature-wise z-score normalization and signed-log compression". The scope is open
  # (docs/conventions.md#z-score-scope). Algorithm 1 step 6 calls it a *fixed* normalisation applied at
  # extraction, i.e. per shape; `dataset` (statistics over the fitting shapes) is the alternative.
  normalization: per_shape

hks:
  family: hks
  mass: barycentric
  spectrum:
    count: 48                        # paper: 48 eigenpairs
    shift: -0.01                     # shift-invert sigma (pyFM's eigsh sigma = -0.01)
    # The stiffness sign handed to the eigensolver (descriptors/spectral.h SpectrumSign): psd, or
    # the libigl-sign matrix the DGM numbers imply, read by pyFM's code (libigl_pyfm: sorted |lambda|
    # beside the solver's reversed modes) or by code using the signed eigenvalues (libigl_signed).
    sign: psd
  count: 24                          # paper: 24 HKS times
  # pyFM's grid geomspace(4 ln10/lambda_max, 4 ln10/lambda_1, 24): the paper's functional-map
  # diagnostics name pyFM, so its signature conventions are the natural reading. Alternative: fixed.
  grid: pyfm
  keep_zero_mode: true               # pyFM keeps phi_0 (Rodola's calc_HKS drops it)
  scaled: true                       # pyFM mesh_HKS divides by the heat trace
  # Open: local z-score/signed-log before aggregation (docs/conventions.md#local-z-score); the baselines are
  # used as their reference implementations define them, i.e. without it. Alternative: per_shape.
  normalization: none

wks:
  family: wks
  mass: barycentric
  spectrum:
    count: 48
    shift: -0.01
    sign: psd                        # as for hks (WKS takes log|lambda|, so libigl_signed equals psd)
  count: 24                          # paper: 24 WKS bins
  # With only 24 energies pyFM's formula puts 2 sigma beyond half the log-range and its grid comes
  # out reversed and narrow (docs/conventions.md#wks-grid); Aubry's grid does not, so paper runs use `aubry`.
  grid: aubry
  variance_factor: 6.0               # Aubry: sigma = 6 * energy step (wks_variance = 6)
  zero_cutoff: 1.0e-5                # drop lambda <= 1e-5 (the zero mode)
  scaled: true                       # divide by C_e, as both references do
  normalization: none

sihks:
  family: sihks
  mass: barycentric
  spectrum:
    count: 48
    shift: -0.01
    sign: psd                        # as for hks
  # Bronstein & Kokkinos: t = t0 * alpha^tau, analytic d/dtau log h, |FFT| over tau. With t0 = 1 the
  # grid is nearly degenerate on unit-area meshes (lambda_1 ~ 10 makes h flat after tau ~ 2), so the
  # SHREC'11 setting t0 = 0.01, tau in [0, 15] step 1/16 is used.
  alpha: 2.0
  t0: 0.01
  tau_min: 0.0
  tau_max: 15.0
  tau_step: 0.0625
  count: 24                          # 24 frequency bins, matching the 24 HKS times / WKS bins
  drop_dc: true                      # the DC bin carries the scale-dependent mean: skip it
  # The scale derivative of log h before the |FFT|: analytic (Bronstein's sihks.m), the finite
  # difference of log h, or an extra difference (ChunyuanLI's Get_Signature.m); docs/conventions.md.
  derivative: analytic
  # Bronstein's sihks.m sums over all eigenpairs: phi_0 adds nothing to the numerator but keeps the
  # denominator from being dominated by lambda_1 at large tau (without it sc grows like lambda_1 t).
  keep_zero_mode: true
  normalization: none

# --- Extended baselines (paper, "Moment and heat-approximation baselines"; tab:extended-baselines) ---

gmsd_hks:
  family: gmsd
  # Paper: "a six-term GMSD-style baseline from the public definition: temporal mean, variance and
  # skewness over the signature scale axis, plus one-ring conditional expectation and variance".
  # No public code exists (docs/methods.md#gmsd); the open choices are pinned here:
  signature: hks
  signature_options: {count: 24, grid: pyfm, keep_zero_mode: true, scaled: true}  # the `hks` entry above
  mass: barycentric
  spectrum: {count: 48, shift: -0.01}
  # log(s): HKS spans orders of magnitude over t, so raw-value moments would be dominated by the
  # smallest times; in log space a global factor only shifts the mean.
  log_signature: true
  uniform_in_log_scale: true   # the HKS/WKS grids are log-spaced: uniform sample weights
  ring_weighting: uniform      # one-ring statistics as plain neighbourhood averages
  include_center: true         # x belongs to N(x) (closed star)
  normalization: none

gmsd_wks:
  family: gmsd
  signature: wks
  signature_options: {count: 24, grid: aubry, variance_factor: 6.0, zero_cutoff: 1.0e-5, scaled: true}
  mass: barycentric
  spectrum: {count: 48, shift: -0.01}
  log_signature: true
  uniform_in_log_scale: true
  ring_weighting: uniform
  include_center: true
  normalization: none

# Paper, Implementation defaults: "The heat-approximation baselines use the same four reported
# scales, 24 target times, 8 Hutchinson probes, Chebyshev degree 24, 4 backward-Euler/Pade steps,
# and 384 landmarks". tab:extended-timing lists local dim 4 for Cheb/Pade and 24 for the MR proxy,
# so Cheb and Pade run at the four DGM scales and the MR proxy at 24 times.
hks_cheb:
  family: hks_cheb
  mass: barycentric
  times: [0.01, 0.03, 0.07, 0.15]
  degree: 24
  probes: 8
  seed: 13
  normalization: none

hks_pade:
  family: hks_pade
  mass: barycentric
  times: [0.01, 0.03, 0.07, 0.15]
  steps: 4
  probes: 8
  seed: 13
  normalization: none

hks_mr:
  family: hks_mr
  mass: barycentric
  # 24 times, geometric with ratio 1.206, over the range pyFM's grid gives on unit-area meshes (4 ln10/lambda_48
  # to 4 ln10/lambda_1); no spectrum may be computed for this baseline, so the range is fixed.
  times: [0.0150, 0.0181, 0.0218, 0.0263, 0.0317, 0.0383, 0.0462, 0.0557, 0.0672, 0.0811, 0.0978, 0.1180,
          0.1424, 0.1717, 0.2072, 0.2500, 0.3016, 0.3639, 0.4390, 0.5297, 0.6390, 0.7710, 0.9302, 1.1223]
  landmarks: 384
  normalization: none

# --- Lifted view features (paper, "Foundation-Feature Probe"; tab:foundation-probe, tab:csas-extended) ---
# Paper: "render each FAUST-Reg mesh from eight views, extract DINOv2-small patch tokens, lift them
# back to vertices, and pool them into global descriptors". The paper gives no camera layout,
# renderer or lifting rule; the choices below are documented in src/lift/lift.h.

normal_lift:
  family: lift
  # Per-pixel feature = rendered surface normal in camera coordinates (3 channels, interpolated
  # vertex normals), splatted to the hit triangle's vertices with barycentric weights and averaged
  # over the views; vertices no pixel lands on take the mean of filled edge neighbours.
  features: normals
  views: 8                 # paper: eight views (zig-zag ring: azimuth 22.5 + 45k deg, elevation +-30 deg)
  resolution: 224          # orthographic 224x224 images, DINOv2-small's input size
  elevation_degrees: 30.0
  margin: 1.05             # half image width = 1.05 x bounding radius about the area centroid
  normalization: none      # the paper pools the lifted features directly

dinov2_lift:
  family: lift
  # DINOv2-small weights cannot be downloaded on the build machines: the per-vertex lifted patch
  # tokens (384 channels) are produced elsewhere and read from
  #   <dataset dir>/features/dinov2_small/<shape id>.npy
  # (NumPy .npy, dtype '<f4' or '<f8', C order, shape (#V, 384), rows in the vertex order of
  # meshes/<shape id>.off), e.g. in Python:
  #   np.save(f"{dataset_dir}/features/dinov2_small/{shape_id}.npy", np.ascontiguousarray(feats, dtype="<f4"))
  # Missing files make the row "not available: needs DINOv2 features". The renderer used to make
  # them should follow the views above so both lift rows see the same pixels.
  features: file
  feature_name: dinov2_small
  provider: DINOv2
  normalization: none
