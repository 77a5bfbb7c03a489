// tab:robustness-fixed: frozen-codebook mAP drop at one fixed severity per perturbation (the same
// computation as tab:robustness-full-grid, whose cached perturbed descriptors it shares).
#include "experiments.h"

namespace pr::experiments {
ExperimentOutput run_tab_robustness_fixed(ExperimentContext& context) {
  return run_robustness_table(context, false);
}
}  // namespace pr::experiments
