# How `paper_repro verify` (and `paper_repro explain`) compare a published value with its
# reproduction, by the kind of value (src/repro/verify.h). A value's kind comes from its last key
# (`map`, `drop`, `map_std`, `seconds_per_shape`, ...): an exact key below first, then the globs in
# file order, else `default_kind`. A table's `tolerance:` sets the absolute tolerance of the default
# kind for that table (e.g. 0.05 for the correspondence tables' geodesic errors); a table may refine
# anything here in its own `tolerances:` block with the same layout.
default_kind: score

kinds:
  # mAP, top-1, fractions, drops, accuracies, R^2, cosines: bounded, unit-free values, where the
  # paper prints three decimals and a codebook reseed alone moves mAP by ~0.01 (tab:vlad-repeat).
  score: {absolute: 0.02}
  # Standard deviations over a handful of repeats: the estimate itself is noisy (the standard error
  # of a std from 3-5 runs is 35-50 % of it), so a fraction of the published value, not +-0.02 on 0.009.
  spread: {relative: 0.5}
  # Large unbounded quantities (spectral roughness ~1e2-1e4, raw near-resonant heat responses
  # ~1e4): an absolute +-0.02 would be meaningless, so 25 % of the published value.
  magnitude: {relative: 0.25}
  # Dataset sizes (tab:datasets): the prepared dataset has exactly these many shapes and classes.
  count: {exact: true}
  # Seconds per shape depend on the machine: shown beside the paper's, never passed or failed.
  runtime: {informational: true}
  # Values the config fixes rather than measures (descriptor dimensions, repeat counts, a
  # best_sigma read off a grid the config chose to contain it, pair counts): not cells to verify.
  fixed: {fixed: true}

keys:
  "*_std": spread
  std: spread
  roughness: magnitude
  min_response: magnitude
  max_response: magnitude
  shapes: count
  classes: count
  seconds_per_shape: runtime
  runs: fixed
  dim: fixed
  local_dim: fixed
  best_sigma: fixed
  topology_hashes: fixed
  shapes_timed: fixed
  pairs: fixed
