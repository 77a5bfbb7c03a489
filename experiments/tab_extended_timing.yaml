# tab:extended-timing -- Extraction time per shape of the extended baselines (paper, Appendix
# "Timing and Aggregation Diagnostics").
#
# Wall time of a fresh extraction from a loaded, area-normalised mesh (operator assembly included,
# cache bypassed), averaged over `timing.shapes` shapes spread evenly over each dataset. GMSD rows
# include the 48-eigenpair spectrum and the HKS/WKS signature they are computed over; HKS-Cheb,
# HKS-Pade and HKS-MR proxy never call the eigensolver. `local dim` is the number of columns of the
# computed local descriptor (Cheb/Pade: one per target time; MR proxy: one per time; GMSD: 6).
# `paper_repro bench` times the same methods on the 6,890-vertex benchmark mesh against the
# eigen-based HKS in the same run.
#
#   paper_repro table tab:extended-timing
#   paper_repro table tab:extended-timing --datasets faust_reg,tosca

caption: >-
  Average descriptor extraction time per shape for the extended baselines. Runtime columns are
  lower-is-better ($\downarrow$). GMSD rows include the repository's spectral HKS/WKS construction;
  HKS-Cheb, HKS-Pad\'e, and HKS-MR proxy avoid a full spectral basis but are simple controlled
  implementations.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# Rows in the paper's order; definitions (times, probes, degree, landmarks) in descriptors.yaml.
methods:
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: GMSD-WKS, descriptor: gmsd_wks}
  - {name: HKS-Cheb, descriptor: hks_cheb}
  - {name: "HKS-Pad\\'e", descriptor: hks_pade}
  - {name: HKS-MR proxy, descriptor: hks_mr}

timing:
  shapes: 10       # shapes timed per dataset (0 = all); the mean over 10 is stable to a few percent here
  decimals: 3      # the paper prints three decimals

# Published values (paper, Table tab:extended-timing), seconds per shape on the authors' machine.
# Absolute times depend on the machine: they are recorded beside ours for comparison, with no tolerance.
published:
  faust_reg:
    GMSD-HKS: {local_dim: 6, seconds_per_shape: 0.499}
    GMSD-WKS: {local_dim: 6, seconds_per_shape: 0.596}
    HKS-Cheb: {local_dim: 4, seconds_per_shape: 0.084}
    "HKS-Pad\\'e": {local_dim: 4, seconds_per_shape: 0.302}
    HKS-MR proxy: {local_dim: 24, seconds_per_shape: 0.153}
  tosca:
    GMSD-HKS: {local_dim: 6, seconds_per_shape: 2.998}
    GMSD-WKS: {local_dim: 6, seconds_per_shape: 2.934}
    HKS-Cheb: {local_dim: 4, seconds_per_shape: 0.413}
    "HKS-Pad\\'e": {local_dim: 4, seconds_per_shape: 2.169}
    HKS-MR proxy: {local_dim: 24, seconds_per_shape: 0.630}
