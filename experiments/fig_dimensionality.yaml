# fig:dimensionality -- Dimensionality sensitivity of the fair retrieval pipeline (paper, "Field and
# Moment Ablations": "a separate protocol check on projection dimensionality, showing that absolute
# retrieval scores can move with the dimensionality cap even when descriptor families and metrics
# are fixed").
#
# mAP of every fair-protocol method (DGM, HKS, WKS, SI-HKS through VLAD-16 + PCA + cosine) as the
# PCA target dimension varies; everything else is tab:fair-vlad's protocol. One line per method and
# dataset. The point at 96 is tab:fair-vlad's own entry.
#
#   paper_repro figure fig:dimensionality
#   paper_repro figure fig:dimensionality --datasets faust_reg,tosca
#
# Outputs: figures/fig_dimensionality.pdf, .png and .csv (series,x,y with x the requested target),
# and the run record .json with, per point, the requested and the effective dimension and mAP/top-1.

caption: >-
  Dimensionality sensitivity for the fair retrieval pipeline.  The curve is included as a protocol
  check: projection and aggregation settings can move absolute scores, so conclusions are drawn from
  matched protocols rather than isolated native settings.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# Methods and aggregation are read from this file (its `methods:` and `aggregation:`), so the curve
# is the fair table's protocol with only pca_dimensions replaced, and follows any change to it.
protocol_from: tab_fair_vlad.yaml

# PCA target dimensions (x axis). The paper's figure gives no grid; powers of two around the fair
# runs' 96 plus 48 and 96 themselves. PCA keeps min(target, #shapes - 1, code dimension) components
# (the codes are centred, so n shapes span at most n - 1 directions): FAUST-Reg's 100 shapes cap at
# 99, so 128 equals 99 there; the small synthetic benchmark (9 FAUST shapes) caps everything at 8.
# The run record keeps each point's effective dimension.
dimensions: [8, 16, 32, 48, 64, 96, 128]

# Powers of two are evenly spaced on a log axis.
log_x: true

# No published values: the paper's figure has no numbers (its 96 point is tab:fair-vlad's table).
