# fig:robustness-curves -- Frozen-codebook robustness curves (paper, "Robustness protocol": "the drop
# curves for partiality and decimation").
#
# The points are tab:robustness-full-grid's drops (that table runs first if it has not run in this
# process), plus the identity severity (partial/decimation 1.0, remeshing/noise 0.0) at drop 0 by
# definition. Severity meanings: see tab_robustness_full_grid.yaml. PDF + PNG, numbers in the CSV.
#
#   paper_repro figure fig:robustness-curves
#   paper_repro figure fig:robustness-curves --datasets faust_reg,tosca

caption: "Frozen-codebook robustness curves"

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# Panels per dataset; the paper's figure shows partiality and decimation. Add noise / remeshing to
# see the other two curves of the grid.
perturbations: [partial, decimation]

# Row names of tab_robustness_full_grid.yaml's methods.
methods: [DGM-VLAD, HKS-VLAD, WKS-VLAD]

columns: 2                  # panels per row
width: 1000                 # PNG pixels of the page
height: 760
