# fig:native-fair -- Native practical versus aggregation-matched retrieval (paper, "Retrieval":
# "The aggregation-matched tables give a more conservative view of the local descriptor signal, and
# Figure fig:native-fair visualizes this gap between native and fair protocol readings").
#
# Grouped bars: one panel per dataset, one group per method, one bar per protocol. The bars are not
# recomputed from a restated protocol: the module asks for the run-record values of tab:native and
# tab:fair-vlad (each run with its own YAML, the same --datasets and output folder, or reused when
# it already ran in this process), so the figure shows exactly the tables' numbers and cannot drift
# from them when either table's config changes.
#
#   paper_repro figure fig:native-fair
#   paper_repro figure fig:native-fair --datasets faust_reg,tosca
#
# Outputs: figures/fig_native_fair.pdf, .png and .csv (panel,category,series,value), and the run
# record .json naming the table row behind every bar.

caption: >-
  Native practical and aggregation-matched retrieval tell different stories.  This is the main
  protocol insight: global retrieval performance is a property of the descriptor plus the
  aggregation layer, not the local descriptor alone.

# Dataset roles drawn, one panel each: the two datasets tab:fair-vlad has (tab:native also has Kids
# and SHREC20B, which have no aggregation-matched counterpart). The dataset used for a role is the
# one the tables used (their `datasets:` lists, or --datasets, which replaces names in order).
panels: [faust_reg, tosca]

# The two protocols: `experiment` is the table whose values a series shows.
series:
  - {key: native, legend: native, experiment: "tab:native"}
  - {key: fair, legend: aggregation-matched, experiment: "tab:fair-vlad"}

# Methods (x groups) and, per series, the table row shown. DGM's native bar is tab:native's
# DGM-VLAD row, not its pooled DGM row: the paper calls DGM-VLAD the practical DGM pipeline ("The
# VLAD layer ... improves the practical DGM pipeline") and says tab:native "is favorable to DGM-VLAD";
# the gap the figure shows is that practical pipeline versus DGM under the matched protocol (VLAD-16
# + PCA-96). The spectral descriptors' native path is pooling (tab_native.yaml).
categories:
  - {name: DGM, native: DGM-VLAD, fair: DGM}
  - {name: HKS, native: HKS, fair: HKS}
  - {name: WKS, native: WKS, fair: WKS}
  - {name: SI-HKS, native: SI-HKS, fair: SI-HKS}

metric: map                 # tab:native reports mAP only
y_label: mAP

# The tables' published values (paper, Tables tab:native and tab:fair-vlad) for the plotted rows,
# compared on real datasets only.
published:
  faust_reg:
    DGM: {native: 0.344, fair: 0.360}
    HKS: {native: 0.261, fair: 0.297}
    WKS: {native: 0.305, fair: 0.602}
    SI-HKS: {native: 0.196, fair: 0.335}
  tosca:
    DGM: {native: 0.575, fair: 0.533}
    HKS: {native: 0.725, fair: 0.608}
    WKS: {native: 0.763, fair: 0.835}
    SI-HKS: {native: 0.466, fair: 0.784}
tolerance: 0.02
