# tab:extended-baselines -- Extended VLAD-cosine baselines (paper, "Moment and heat-approximation
# baselines"): spectral input signals (HKS, WKS, SI-HKS), moment statistics over them (GMSD-HKS,
# GMSD-WKS), and eigensolver-free heat-kernel approximations (HKS-Pade, HKS-MR proxy, HKS-Cheb),
# all under exactly the aggregation protocol of tab:fair-vlad.
#
# Note on HKS-Cheb / HKS-Pade: with 8 Hutchinson probes the per-vertex diagonal estimate is
# dominated by probe noise at these times (relative noise ~ sqrt(2 pi t / (m_x p)), see
# src/descriptors/heat_approximation.h); the paper's low scores for them are consistent with that.

caption: >-
  Extended VLAD-cosine baselines for separating moment statistics, spectral input signals, and
  heat-kernel approximations.  Both mAP and top-1 are higher-is-better ($\uparrow$).  GMSD rows are
  independent six-moment implementations over HKS/WKS signatures; HKS-Pad\'e, HKS-Cheb, and HKS-MR
  proxy avoid a full spectral basis but are controlled implementations rather than optimized
  reference solvers.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

# Rows in the paper's order; definitions (and every open choice) in descriptors.yaml.
methods:
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: WKS, descriptor: wks}
  - {name: GMSD-WKS, descriptor: gmsd_wks}
  - {name: SI-HKS, descriptor: sihks}
  - {name: DGM, descriptor: dgm}
  - {name: HKS, descriptor: hks}
  - {name: "HKS-Pad\\'e", descriptor: hks_pade}
  - {name: HKS-MR proxy, descriptor: hks_mr}
  - {name: HKS-Cheb, descriptor: hks_cheb}

# Identical to tab_fair_vlad.yaml (the same fair protocol).
aggregation:
  kind: vlad
  clusters: 16
  seed: 13
  restarts: 1
  max_iterations: 100
  samples_per_shape: 1000
  sample_seed: 13
  normalization: [signed_sqrt, intra_l2, l2]
  pca_dimensions: 96
  pca_whiten: false
fit: all

published:
  faust_reg:
    GMSD-HKS: {map: 0.621, top1: 0.820}
    WKS: {map: 0.602, top1: 0.850}
    GMSD-WKS: {map: 0.465, top1: 0.690}
    SI-HKS: {map: 0.335, top1: 0.400}
    DGM: {map: 0.360, top1: 0.530}
    HKS: {map: 0.297, top1: 0.410}
    "HKS-Pad\\'e": {map: 0.217, top1: 0.300}
    HKS-MR proxy: {map: 0.205, top1: 0.240}
    HKS-Cheb: {map: 0.152, top1: 0.130}
  tosca:
    GMSD-HKS: {map: 0.865, top1: 0.963}
    WKS: {map: 0.835, top1: 0.950}
    GMSD-WKS: {map: 0.799, top1: 0.975}
    SI-HKS: {map: 0.784, top1: 0.963}
    DGM: {map: 0.533, top1: 0.750}
    HKS: {map: 0.608, top1: 0.812}
    "HKS-Pad\\'e": {map: 0.446, top1: 0.688}
    HKS-MR proxy: {map: 0.432, top1: 0.637}
    HKS-Cheb: {map: 0.264, top1: 0.175}
tolerance: 0.02
