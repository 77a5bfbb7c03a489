# tab:native -- Native implementation retrieval mAP (paper, "Native implementation protocol").
#
# "Each descriptor is evaluated with its default implementation path in this codebase. This protocol
# is useful for end-to-end engineering comparison, but it mixes descriptor differences and
# aggregation choices." The paper does not spell the native paths out; this artifact defines them:
#   DGM-VLAD: DGM local descriptors, VLAD (16 clusters), cosine -- no PCA (PCA belongs to the fair runs).
#   DGM, HKS, WKS, SI-HKS: mean/std/max pooling of the local descriptor, cosine.

caption: >-
  Native implementation retrieval mAP ($\uparrow$). These numbers use each descriptor in the
  implementation provided by the benchmark code.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}
  # Kids and SHREC20B have no synthetic stand-in: their columns say "n/a" until prepared
  # (`paper_repro data prepare kids --raw <dir>`), and --datasets can name them.
  - {role: kids, name: kids}
  - {role: shrec20b, name: shrec20b}

methods:
  - {name: DGM-VLAD, descriptor: dgm, aggregation: vlad}
  - {name: DGM, descriptor: dgm, aggregation: pooled}
  - {name: HKS, descriptor: hks, aggregation: pooled}
  - {name: WKS, descriptor: wks, aggregation: pooled}
  - {name: SI-HKS, descriptor: sihks, aggregation: pooled}

aggregations:
  vlad:
    kind: vlad
    clusters: 16                 # paper: 16 clusters, seed 13
    seed: 13
    samples_per_shape: 1000      # k-means fitting sample per shape (see tab_fair_vlad.yaml)
    sample_seed: 13
    normalization: [signed_sqrt, intra_l2, l2]
    pca_dimensions: 0            # native path: no projection
  pooled:
    kind: pooling                # [mean, std, max] over vertices of each local channel

published:
  faust_reg: {DGM-VLAD: {map: 0.344}, DGM: {map: 0.230}, HKS: {map: 0.261}, WKS: {map: 0.305}, SI-HKS: {map: 0.196}}
  tosca: {DGM-VLAD: {map: 0.575}, DGM: {map: 0.388}, HKS: {map: 0.725}, WKS: {map: 0.763}, SI-HKS: {map: 0.466}}
  kids: {DGM-VLAD: {map: 0.891}, DGM: {map: 0.668}, HKS: {map: 0.851}, WKS: {map: 0.792}, SI-HKS: {map: 0.570}}
  shrec20b: {DGM-VLAD: {map: 0.159}, DGM: {map: 0.095}, HKS: {map: 0.176}, WKS: {map: 0.163}, SI-HKS: {map: 0.158}}
tolerance: 0.02
