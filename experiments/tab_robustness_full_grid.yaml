# tab:robustness-full-grid -- Full robustness severity grid (paper, "Robustness protocol"; Appendix).
#
# Frozen codebook: for each method the encoder (VLAD codebook + PCA-96) is fitted on the clean
# shapes exactly as in tab:fair-vlad, then applied unchanged to the perturbed shapes;
# drop = clean mAP - perturbed mAP (negative: the perturbed run scored higher). Every perturbed mesh
# is validated like an input, reduced to its largest component, re-centred and scaled to unit area,
# and its descriptors are computed from scratch (cached by the perturbed mesh's hash).
#
# Severity meanings (src/perturb/perturb.h; the paper gives only the numbers):
#   partial    s = fraction of surface area kept, cut by a random plane (PCL PlaneClipper3D)
#   decimation s = fraction of vertices kept (OpenMesh Decimater + ModQuadric, no fold-overs)
#   remeshing  s: CGAL isotropic remeshing to target edge length (1 + s) x the mesh's mean edge length
#              -- a relative change of resolution, so sampling stays comparable across shapes
#   noise      s: Gaussian displacement along PCL-estimated normals, sigma = s x bounding-box diagonal
#              (the usual convention of robustness benchmarks; note s = 0.05 is a very strong noise)
# Each shape draws its perturbation from its own stream of `seed`, so it does not depend on the
# other shapes or the thread count.
#
#   paper_repro table tab:robustness-full-grid
#   paper_repro table tab:robustness-full-grid --datasets faust_reg,tosca

caption: >-
  Full non-clean robustness severity grid, reported as mAP drop from the clean run ($\downarrow$).
  Clean identity severities are omitted because their drop is zero by definition.  Negative values
  mean the perturbed run scored slightly higher than the clean run.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

methods:
  - {name: DGM-VLAD, descriptor: dgm}
  - {name: HKS-VLAD, descriptor: hks}
  - {name: WKS-VLAD, descriptor: wks}

# The fair protocol of tab_fair_vlad.yaml (the clean run is tab:fair-vlad's).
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

# Rows per dataset in the paper's order (alphabetical by perturbation).
perturbations:
  - {kind: decimation, severities: [0.6, 0.8]}
  - {kind: noise, severities: [0.01, 0.02, 0.05]}
  - {kind: partial, severities: [0.6, 0.8]}
  - {kind: remeshing, severities: [0.2, 0.4]}
seed: 13

# perturbed_set: all shapes perturbed and ranked among themselves (the paper's "perturbed run");
# perturbed_queries_clean_gallery: perturbed queries against the clean shapes (own clean twin excluded).
retrieval: perturbed_set

mark_best: false            # the paper's full grid has no best/second marks

published:
  faust_reg:
    decimation / 0.600: {DGM-VLAD: {drop: 0.231}, HKS-VLAD: {drop: 0.158}, WKS-VLAD: {drop: 0.480}}
    decimation / 0.800: {DGM-VLAD: {drop: 0.229}, HKS-VLAD: {drop: 0.168}, WKS-VLAD: {drop: 0.480}}
    noise / 0.010: {DGM-VLAD: {drop: 0.213}, HKS-VLAD: {drop: 0.175}, WKS-VLAD: {drop: 0.453}}
    noise / 0.020: {DGM-VLAD: {drop: 0.221}, HKS-VLAD: {drop: 0.171}, WKS-VLAD: {drop: 0.461}}
    noise / 0.050: {DGM-VLAD: {drop: 0.244}, HKS-VLAD: {drop: 0.171}, WKS-VLAD: {drop: 0.470}}
    partial / 0.600: {DGM-VLAD: {drop: 0.234}, HKS-VLAD: {drop: 0.166}, WKS-VLAD: {drop: 0.470}}
    partial / 0.800: {DGM-VLAD: {drop: 0.224}, HKS-VLAD: {drop: 0.151}, WKS-VLAD: {drop: 0.455}}
    remeshing / 0.200: {DGM-VLAD: {drop: 0.005}, HKS-VLAD: {drop: 0.044}, WKS-VLAD: {drop: -0.034}}
    remeshing / 0.400: {DGM-VLAD: {drop: 0.014}, HKS-VLAD: {drop: 0.051}, WKS-VLAD: {drop: -0.035}}
  tosca:
    decimation / 0.600: {DGM-VLAD: {drop: 0.332}, HKS-VLAD: {drop: 0.258}, WKS-VLAD: {drop: 0.621}}
    decimation / 0.800: {DGM-VLAD: {drop: 0.351}, HKS-VLAD: {drop: 0.317}, WKS-VLAD: {drop: 0.526}}
    noise / 0.010: {DGM-VLAD: {drop: -0.136}, HKS-VLAD: {drop: 0.101}, WKS-VLAD: {drop: 0.214}}
    noise / 0.020: {DGM-VLAD: {drop: -0.125}, HKS-VLAD: {drop: 0.052}, WKS-VLAD: {drop: 0.143}}
    noise / 0.050: {DGM-VLAD: {drop: -0.019}, HKS-VLAD: {drop: 0.083}, WKS-VLAD: {drop: 0.151}}
    partial / 0.600: {DGM-VLAD: {drop: 0.316}, HKS-VLAD: {drop: 0.374}, WKS-VLAD: {drop: 0.598}}
    partial / 0.800: {DGM-VLAD: {drop: 0.297}, HKS-VLAD: {drop: 0.349}, WKS-VLAD: {drop: 0.534}}
    remeshing / 0.200: {DGM-VLAD: {drop: 0.012}, HKS-VLAD: {drop: 0.061}, WKS-VLAD: {drop: -0.003}}
    remeshing / 0.400: {DGM-VLAD: {drop: 0.040}, HKS-VLAD: {drop: 0.052}, WKS-VLAD: {drop: -0.009}}
tolerance: 0.02
