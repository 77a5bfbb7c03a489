# tab:foundation-probe -- Foundation-feature probe (paper, "Foundation-Feature Probe" and Appendix).
#
# Paper: "render each FAUST-Reg mesh from eight views, extract DINOv2-small patch tokens, lift them
# back to vertices, and pool them into global descriptors. DINOv2 improves over rendered normal
# features, but it remains below the geometry-specific descriptors in this simple lifting protocol."
# Caption: "Foundation-feature probe on the same 100 FAUST-Reg shapes."
#
#   paper_repro table tab:foundation-probe                       # built-in synthetic FAUST-like view
#   paper_repro table tab:foundation-probe --datasets faust_reg  # prepared real FAUST-Reg
#
# DINOv2 weights cannot be downloaded on these machines. The DINOv2 row reads per-vertex features
# produced elsewhere from <dataset dir>/features/dinov2_small/<shape id>.npy (NumPy .npy, '<f4' or
# '<f8', C order, shape (#V, 384), rows in the vertex order of the dataset's meshes/<shape id>.off;
# see the dinov2_lift entry of descriptors.yaml and src/lift/npy.h). For the synthetic view the
# dataset dir is the generated view's folder under the cache (<cache dir>/synthetic/...). Without the
# files the row prints "not available: needs DINOv2 features" instead of numbers, and the .tex
# header and the run record name the first file expected.

caption: >-
  Foundation-feature probe on the same 100 FAUST-Reg shapes.  Retrieval metrics are
  higher-is-better ($\uparrow$).  Lifted DINOv2 features improve over rendered normal features,
  but geometry-specific descriptors remain stronger in this zero-shot lifting protocol.

# One column: the paper's FAUST-Reg (all 100 shapes; the synthetic stand-in also has 100).
datasets:
  - {role: faust_reg, name: synth_faust_reg}

# Rows in the paper's order; definitions in descriptors.yaml.
methods:
  - {name: WKS, descriptor: wks}
  - {name: DGM, descriptor: dgm}
  - {name: GMSD-HKS, descriptor: gmsd_hks}
  - {name: DINOv2-small lift, descriptor: dinov2_lift}
  - {name: normal lift, descriptor: normal_lift}

# One global protocol for every row: [mean, std (population), max] over vertices of each local
# channel, then cosine retrieval. The paper's dims fit this reading for four rows: WKS 72 = 24 x 3,
# GMSD-HKS 18 = 6 x 3, DINOv2-small 1152 = 384 x 3, normal lift 9 = 3 x 3, and the paper's WKS
# mAP 0.290 equals its pooled all-fit WKS entry of tab:split-codebook-protocol. The paper's DGM dim 144
# does not: the default 24-channel DGM (4 scales x 6 moments) pools to 72 here. 144 = 48 x 3 would
# need 48 local channels (e.g. 8 scales), which the paper does not describe; the DGM row therefore
# uses the descriptors.yaml default and prints its own dim (its mAP, 0.237, is also below the
# 0.245 of the pooled DGM elsewhere in the paper, so that row came from a different DGM setting).
aggregation:
  kind: pooling

# Recorded with each normal-lift row: the mean fraction of vertices some pixel lands on, over this
# many shapes spread evenly over the dataset (the rest are filled from their neighbours).
coverage_shapes: 5

published:
  faust_reg:
    WKS: {map: 0.290, top1: 0.370, dim: 72}
    DGM: {map: 0.237, top1: 0.310, dim: 144}
    GMSD-HKS: {map: 0.222, top1: 0.310, dim: 18}
    DINOv2-small lift: {map: 0.151, top1: 0.200, dim: 1152}
    normal lift: {map: 0.119, top1: 0.090, dim: 9}
tolerance: 0.02
