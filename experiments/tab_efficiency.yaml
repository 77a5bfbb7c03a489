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

# Published seconds per shape (paper, Table tab:efficiency), keyed like the run record's values
# (`seconds_per_shape`, a runtime: verify shows it beside the measured one and never passes or fails
# it, experiments/tolerances.yaml).
published:
  faust_reg:
    DGM: {seconds_per_shape: 0.655}
    HKS: {seconds_per_shape: 2.059}
    WKS: {seconds_per_shape: 1.972}
    SI-HKS: {seconds_per_shape: 1.925}
  tosca:
    DGM: {seconds_per_shape: 3.377}
    HKS: {seconds_per_shape: 7.416}
    WKS: {seconds_per_shape: 7.578}
    SI-HKS: {seconds_per_shape: 7.649}
  kids:
    DGM: {seconds_per_shape: 4.665}
    HKS: {seconds_per_shape: 7.252}
    WKS: {seconds_per_shape: 7.485}
    SI-HKS: {seconds_per_shape: 7.269}
  shrec20b:
    DGM: {seconds_per_shape: 2.835}
    HKS: {seconds_per_shape: 4.223}
    WKS: {seconds_per_shape: 4.236}
    SI-HKS: {seconds_per_shape: 4.502}
