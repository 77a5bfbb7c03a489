# fig:field-channels -- Representative DGM fields and moment channels (paper, "Seed-Conditioned
# Fields", Eq. 1-2, and "Moments and Local Descriptors").
#
# One mesh, rendered several times: first coloured by a few seed-conditioned fields phi_{s,t} (one
# seed each) at a small and a large scale, then by the six moment channels taken over all k seeds at
# the same two scales. The point of the figure (paper text): the descriptor is built from moments
# over seed-conditioned, off-diagonal responses, not from a diagonal heat signature.
#
#   paper_repro figure fig:field-channels                       # built-in synthetic humanoid
#   paper_repro figure fig:field-channels --datasets faust_reg  # a prepared real dataset
#
# Outputs: figures/fig_field_channels.pdf and .png (same layout) and the run record .json with the
# seed vertex ids, the scales used and each panel's value range.

caption: >-
  Representative DGM fields and channels.  The visualization shows that the descriptor is built
  from moments over seed-conditioned fields rather than from a diagonal spectral signature.

# The mesh comes from the first column only (a figure has no per-dataset columns). `role` is the
# paper's dataset; `name` the dataset used; --datasets replaces the name (e.g. faust_reg).
datasets:
  - {role: faust_reg, name: synth_faust_reg}

# Which shape of that dataset to draw (position in its manifest). 0 = the first subject's first
# pose, a near-neutral stance in both the synthetic benchmark and FAUST-Reg.
shape_index: 0

# The descriptor whose fields and channels are shown: descriptors.yaml's `dgm`, unchanged (24 FPS
# seeds, scales 0.01/0.03/0.07/0.15, system `paper`, six moments), so the moment panels are exactly
# that descriptor's raw (unnormalised) channels. A `with:` mapping could override fields of it,
# e.g. `with: {field: graph_geodesic}` for the distance-field mode.
# Expected (docs/conventions.md#sign-of-l): with system `paper` (M - tL, the tables' choice) about half of
# the Eq. 1 responses are negative; Eq. 2 clips them all to the same largest value, so each seed
# field is close to two-level and the `max` channel is 1 at (almost) every vertex (its title then
# says "constant"). `with: {heat: {system: as_written}}` (M + tL, SPD) shows smooth distance-like
# fields instead.
descriptor:
  descriptor: dgm

# Seeds drawn as single fields: positions in the descriptor's farthest-point order (0 = the first
# FPS seed). Three well-separated ones out of the 24; the moment panels always use all 24.
seeds: [0, 5, 11]

# The two scales shown: positions in the descriptor's scale list (positions, not values, so
# adaptive `scales_from_spectrum` variants work too). 0 and 3 are t = 0.01 and t = 0.15, the
# smallest and largest of the paper's four DGM scales.
scale_indices: [0, 3]

render:
  # Per-panel raster in pixels; a standing humanoid is taller than wide.
  width: 220
  height: 330
  # Direction from the mesh towards the camera, and screen-up. The synthetic humanoid and FAUST-Reg
  # both stand along +y and face +z, so this is a frontal view.
  view_direction: [0, 0, 1]
  up: [0, 1, 0]
  # Perceptually uniform and readable in greyscale; fields and channels use the same map.
  colormap: viridis
  # Smooth diffuse shading so the body shape stays readable under the colours.
  shading: true
# Colour range: each panel spans its own robust range (1st-99th percentile of its values, the
# renderer's default), since the six channels have unrelated units and a shared range would leave
# most panels flat. The caption line under the grid says so; the record keeps every panel's range.
