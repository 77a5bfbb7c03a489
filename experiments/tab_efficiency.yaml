# tab:efficiency -- Average descriptor runtime per shape (paper, "Complexity").
#
# Wall time per shape of the whole extraction from a loaded, area-normalised mesh: operator assembly
# (cotangent L, lumped M, edge graph), then for DGM seeds + 4 factorisations + block solves +
# moments, and for HKS / WKS / SI-HKS the 48-eigenpair spectrum plus the signature. Times are
# measured fresh (the cache is bypassed), one shape at a time, on this machine; they are not
# comparable with the paper's machine, only with each other. `paper_repro bench` times the same
# stages against their bare lower bounds.

caption: >-
  Average descriptor runtime per shape. Runtime is reported in seconds per shape and is
  lower-is-better ($\downarrow$). The spectral baselines are the eigendecomposition-based
  implementations in this repository.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}
  - {role: kids, name: kids}
  - {role: shrec20b, name: shrec20b}

methods:
  - {name: DGM, descriptor: dgm}
  - {name: HKS, descriptor: hks}
  - {name: WKS, descriptor: wks}
  - {name: SI-HKS, descriptor: sihks}

timing:
  # Shapes timed per dataset, spread evenly over the manifest (0 = all). 20 keeps the table fast;
  # the mean over 20 shapes is stable to a few percent on these meshes.
  shapes: 20
  decimals: 3

published:
  faust_reg: {DGM: 0.655, HKS: 2.059, WKS: 1.972, SI-HKS: 1.925}
  tosca: {DGM: 3.377, HKS: 7.416, WKS: 7.578, SI-HKS: 7.649}
  kids: {DGM: 4.665, HKS: 7.252, WKS: 7.485, SI-HKS: 7.269}
  shrec20b: {DGM: 2.835, HKS: 4.223, WKS: 4.236, SI-HKS: 4.502}
