# tab:datasets -- Datasets and protocols used in the experiments (paper, "Datasets").
#
# Shape and class counts are read from each dataset's manifest (never typed in); task and protocol
# are the paper's descriptions of each dataset's role. Datasets that are not prepared are listed
# with "n/a" counts and a pointer to `paper_repro data status`.

caption: Datasets and protocols used in the experiments.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}
  - {role: kids, name: kids}
  - {role: shrec20b, name: shrec20b}
  - {role: scape, name: scape}

# The paper's text for each role.
roles:
  faust_reg: {task: "non-rigid retrieval; registered check", protocol: "native, fair, correspondence diagnostic"}
  tosca: {task: "non-rigid retrieval; robustness", protocol: "native, fair, robustness"}
  kids: {task: "fine-grained retrieval", protocol: "native retrieval"}
  shrec20b: {task: "heterogeneous retrieval", protocol: "native retrieval"}
  scape: {task: "registered extraction/scaling check", protocol: "no class retrieval; one-label manifest"}

# Paper, Table tab:datasets (shapes, ids/classes), for verify on real data.
published:
  faust_reg: {shapes: 100, classes: 10}
  tosca: {shapes: 80, classes: 9}
  kids: {shapes: 32, classes: 2}
  shrec20b: {shapes: 14, classes: 11}
  scape: {shapes: 71, classes: 1}
