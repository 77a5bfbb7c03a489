# tab:spectral-compressibility -- how much of each local descriptor channel's energy lives in the
# low-frequency band a functional-map solver keeps (paper, "Descriptor--Solver Compatibility").
#
# Paper: "Under the ground-truth registered FAUST topology, we project each local descriptor
# channel onto the first Laplacian eigenfunctions of the same mesh and measure retained
# mass-weighted energy" on 20 FAUST-Reg meshes, at k = 32, 64, 96 modes; roughness is "descriptive".
# src/diagnostics/compressibility.h fixes the open points:
#   R^2_k(d)     = ||Phi_k^T M d_c||^2 / (d_c^T M d_c), d_c the mass-weighted centring of channel d
#                  (phi_0 is in Phi_k, so an uncentred positive signature would score ~1 from its
#                  offset alone), Phi_k the first k M-orthonormal eigenfunctions (phi_0 included);
#   roughness(d) = d_c^T L d_c / d_c^T M d_c (the Dirichlet Rayleigh quotient: lambda_j for phi_j);
# both averaged over the non-constant channels of a shape, then over the shapes (unweighted).
# The paper does not say which average it uses; this is the simplest one that makes R^2_k a
# fraction in [0, 1].
#
#   paper_repro table tab:spectral-compressibility
#   paper_repro table tab:spectral-compressibility --datasets faust_reg

caption: >-
  Spectral compressibility diagnostic on 20 FAUST-Reg meshes.  $R^2$ columns are higher-is-better
  ($\uparrow$) as retained-energy measures.  Roughness is descriptive and is not ranked.

datasets:
  - {role: faust_reg, name: synth_faust_reg}

# Rows in the paper's order; each descriptor exactly as experiments/descriptors.yaml defines it.
methods:
  - {name: HKS, descriptor: hks}
  - {name: WKS, descriptor: wks}
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: DGM, descriptor: dgm}

# Paper: 20 meshes. Spread evenly over the manifest (spread_indices), so on the 100-shape benchmark
# (10 subjects x 10 poses) every second shape: all subjects, two poses each.
shapes: 20

# Paper: R^2_32, R^2_64, R^2_96 (ascending; the basis must have at least the largest).
ks: [32, 64, 96]

# The basis each descriptor is projected on: the smallest `count` eigenpairs of L phi = lambda M phi
# of the same mesh (cotangent stiffness, lumped barycentric mass as in descriptors.yaml), by the
# same shift-invert solver as the descriptors' 48-eigenpair spectra. Cached per shape.
basis:
  count: 96
  shift: -0.01
  mass: barycentric

# Which form of the descriptor is projected: `normalized` = the local descriptor as the method
# defines it (DGM: per-shape z-score + signed log; the spectral baselines: raw), i.e. what a solver
# would receive; `raw` = before normalisation. The paper says "each local descriptor channel".
descriptor_stage: normalized

roughness_decimals: 1  # the paper prints roughness with one decimal

published:
  faust_reg:
    HKS: {roughness: 660.2, r2_32: 0.165, r2_64: 0.323, r2_96: 0.772}
    WKS: {roughness: 357.5, r2_32: 0.088, r2_64: 0.174, r2_96: 0.877}
    GMSD-HKS: {roughness: 7944.1, r2_32: 0.059, r2_64: 0.110, r2_96: 0.699}
    DGM: {roughness: 968.2, r2_32: 0.026, r2_64: 0.101, r2_96: 0.891}
tolerance: 0.05
