# tab:protocol-cascade -- Protocol cascade audit (paper, "Protocol audit").
#
# Each factor is computed from the run records of the tables that measure it; running this table runs
# those tables first (with their own configs and the same datasets) unless they already ran in this
# process. Every number is therefore traceable: the record lists, per cell, the table, row and value
# it came from. A reference is {table, row, value}: row = the record key of that table's row, value =
# the reproduced quantity.
#
# The paper's numbers follow from its own tables this way: FAUST-Reg aggregation +0.115 = heat-steps
# VLAD 1-step 0.360 - pooled 1-step 0.245; input signal +0.261 = extended-baselines GMSD-HKS 0.621 -
# DGM 0.360; heat steps +0.000 / +0.045 = best VLAD step - one step; repeat std 0.009 / 0.014 =
# vlad-repeat DGM; transfer drop -0.068 = -(codebook-transfer gap on TOSCA).
#
#   paper_repro table tab:protocol-cascade
#   paper_repro table tab:protocol-cascade --datasets faust_reg,tosca

caption: >-
  Protocol cascade audit.  The final retrieval score changes when field construction, local
  descriptor signal, heat-step choice, aggregation, and codebook protocol are changed.  Signed mAP
  effects are shown in the last column; positive and negative effects are colored by sign, while
  codebook repeat reports standard deviation rather than a signed delta.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

factors:
  - name: "aggregation: VLAD - pooling"
    kind: difference
    minuend: {table: "tab:heat-steps", row: "vlad / 1", value: map}
    subtrahend: {table: "tab:heat-steps", row: "pooled / 1", value: map}
  - name: "input signal: GMSD-HKS - DGM"
    kind: difference
    minuend: {table: "tab:extended-baselines", row: GMSD-HKS, value: map}
    subtrahend: {table: "tab:extended-baselines", row: DGM, value: map}
  - name: "heat steps: best - one-step"
    kind: best_minus
    baseline: {table: "tab:heat-steps", row: "vlad / 1", value: map}
    candidates:
      - {table: "tab:heat-steps", row: "vlad / 1", value: map}
      - {table: "tab:heat-steps", row: "vlad / 2", value: map}
      - {table: "tab:heat-steps", row: "vlad / 4", value: map}
      - {table: "tab:heat-steps", row: "vlad / 8", value: map}
  - name: "codebook repeat std."
    kind: value                      # a spread, not a signed effect: printed without sign or colour
    of: {table: "tab:vlad-repeat", row: DGM, value: map_std}
  - name: "codebook transfer drop"
    kind: negated                    # drop = -(in-domain - transferred)
    of: {table: "tab:codebook-transfer", row: DGM, value: transfer_gap}
    roles: [tosca]                   # the codebook comes from the faust_reg role: no transfer row there

# xcolor specifications, as in the paper (its preamble loads xcolor).
colors:
  positive: "green!45!black"
  negative: "red!60!black"

published:
  faust_reg:
    "aggregation: VLAD - pooling": {effect: 0.115}
    "input signal: GMSD-HKS - DGM": {effect: 0.261}
    "heat steps: best - one-step": {effect: 0.000}
    "codebook repeat std.": {effect: 0.009}
  tosca:
    "aggregation: VLAD - pooling": {effect: 0.157}
    "input signal: GMSD-HKS - DGM": {effect: 0.333}
    "heat steps: best - one-step": {effect: 0.045}
    "codebook repeat std.": {effect: 0.014}
    "codebook transfer drop": {effect: -0.068}
tolerance: 0.02
