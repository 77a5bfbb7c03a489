# fig:protocol-audit -- the protocol cascade diagram (paper, Introduction / "Protocol audit").
#
# Stages and their order come from the code (protocol_cascade() in src/repro/protocols.h), the
# settings printed in each box from the parsed descriptor and aggregation below (the paper's
# defaults), and the numbers under the boxes from tab:protocol-cascade's run record (which this
# figure runs first if needed). Nothing in the drawing is typed in.
#
#   paper_repro figure fig:protocol-audit
#   paper_repro figure fig:protocol-audit --datasets faust_reg,tosca

caption: "Protocol cascade: field -> local descriptor -> normalisation -> aggregation -> codebook -> metric -> solver interface (red: measured mAP effects, tab:protocol-cascade)"

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

descriptor: {descriptor: dgm}

# The fair protocol (tab_fair_vlad.yaml).
aggregation:
  kind: vlad
  clusters: 16
  seed: 13
  samples_per_shape: 1000
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 96

# Which tab:protocol-cascade factor is drawn under which stage, with its short label.
effects:
  field:
    - {factor: "heat steps: best - one-step", short: "steps"}
  local descriptor:
    - {factor: "input signal: GMSD-HKS - DGM", short: "GMSD-HKS - DGM"}
  aggregation:
    - {factor: "aggregation: VLAD - pooling", short: "VLAD - pool"}
  codebook:
    - {factor: "codebook repeat std.", short: "repeat std"}
    - {factor: "codebook transfer drop", short: "transfer"}
