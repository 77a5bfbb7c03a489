# tab:heat-response-diagnostics -- Raw implicit heat-response statistics before positive-part
# clipping and the log transform (paper, Appendix "Field, Heat, and Moment Diagnostics").
#
# docs/conventions.md#sign-of-l: the sign of L in Eq. 1 decides these numbers. With the Notation section's PSD
# stiffness L, M + tL + eps I is SPD and close to an M-matrix, so point-source responses are almost
# never negative; the paper's 0.47 mean negative fraction and responses of order 1e4 appear with
# M - tL_psd + eps I (libigl's cotmatrix sign), an indefinite system that is singular when 1/t is a
# generalised eigenvalue. Both systems are shown so a reader sees which one the paper's numbers
# came from; the last column is the smallest distance of 1/t to a computed eigenvalue of (L, M).
#
# Statistics: per shape, the fraction of negative entries among all vertex x seed x scale responses
# (the four scales weigh equally); mean and max of that fraction over the dataset's shapes; the
# smallest and largest raw response over all shapes.

caption: >-
  Raw implicit heat-response diagnostics before positive-part clipping and log normalization, for
  both signs of $L$ in Eq.~1.  These columns are descriptive rather than accuracy metrics.

datasets:
  - {role: faust_reg, name: synth_faust_reg}
  - {role: tosca, name: synth_tosca}

systems:
  - {name: "M - tL (paper)", descriptor: dgm}        # descriptors.yaml's dgm uses system: paper
  - name: "M + tL (as written)"
    descriptor: dgm
    with: {heat: {system: as_written}}

published:
  faust_reg: {"M - tL (paper)": {mean_negative_fraction: 0.473, max_negative_fraction: 0.541, min_response: -5.08e+04, max_response: 1.66e+04}}
  tosca: {"M - tL (paper)": {mean_negative_fraction: 0.468, max_negative_fraction: 0.544, min_response: -3.48e+04, max_response: 3.42e+04}}
