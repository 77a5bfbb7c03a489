# tab:negative-insights -- negative results as design evidence (paper, "Negative Evidence as Design
# Signal"; Appendix summary table).
#
# Each row is a plausible shortcut the audit tested. The "Question tested" and "Design lesson"
# columns are the paper's words (below). The "Observation" column is written from the computed
# results of the tables named in `source`, run with their own configs on the same datasets (they are
# run first if they have not run in this process): every number in it comes from a run record,
# and the direction words ("faster"/"slower", "improves"/"does not improve", "best"/"not best")
# are chosen by those numbers, so the sentence cannot contradict the data it cites. The record
# says, per row, whether the computed observation agrees with the paper's (`agrees_with_paper`).
#
#   paper_repro table tab:negative-insights
#   paper_repro table tab:negative-insights --datasets faust_reg,tosca

caption: >-
  Negative results as design evidence.  Each row records a plausible shortcut that the audit tested
  and the design lesson suggested by the observed failure mode.

# Dataset roles of the source tables the observations cite (their first column is FAUST-Reg, the
# second TOSCA). --datasets is passed on to the source tables.
datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

rows:
  approximations:
    question: Can cheaper heat-kernel approximations replace eigensolvers directly?
    # retrieval (mAP), the approximations' extraction times, the eigensolver HKS extraction time
    source: [tab:extended-baselines, tab:extended-timing, tab:efficiency]
    approximations: [HKS-Cheb, "HKS-Pad\\'e", HKS-MR proxy]   # rows of the first two source tables
    references: [WKS, GMSD-HKS]                               # the matched-retrieval yardsticks
    exact: HKS                                                # eigensolver HKS, a row of tab:efficiency
    lesson: >-
      Runtime alone is not the right proxy; the descriptor signal induced by the approximation must
      be audited downstream.
  multistep:
    question: Does a more faithful or smoother heat evolution always help DGM?
    source: [tab:heat-steps]
    aggregation: vlad                                         # the fair VLAD block of tab:heat-steps
    # The paper's claim (Sec. multistep): one step is best on FAUST-Reg AND TOSCA is non-monotonic;
    # the row agrees only when both hold, each on its own column (a missing column does not agree).
    one_step_best_on: faust_reg
    nonmonotonic_on: tosca
    lesson: DGM benefits from finite-time contrast, not from the smoothest heat field available.
  linear_whitening:
    question: Can a simple learned linear substitute beat hand normalization?
    source: [tab:dgm-linear]
    linear: DGM-Linear
    nonlinear: DGM-NL
    lesson: Normalization and aggregation interact; they should be evaluated as a coupled block.
  foundation:
    question: Do lifted foundation features dominate classical geometry descriptors?
    source: [tab:foundation-probe]
    lifted: [DINOv2-small lift, normal lift]
    geometry: [WKS, DGM, GMSD-HKS]
    lesson: >-
      Pretrained image features need geometry-aware lifting and aggregation before replacing
      surface descriptors.
  solver:
    question: Does nearest-neighbor descriptor quality imply functional-map quality?
    source: [tab:pyfm-correspondence]
    descriptor: DGM
    lesson: >-
      Descriptor coordinates must be aligned with the assumptions of the solver, not only locally
      discriminative.
