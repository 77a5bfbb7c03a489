#include "experiments.h"

namespace pr {

void register_paper_experiments() {
  using namespace experiments;
  static bool done = false;
  if (done) return;
  done = true;
  register_experiment({"tab:fair-vlad", run_tab_fair_vlad});
  register_experiment({"tab:native", run_tab_native});
  register_experiment({"tab:extended-baselines", run_tab_extended_baselines});
  register_experiment({"tab:efficiency", run_tab_efficiency});
  register_experiment({"tab:datasets", run_tab_datasets});
  register_experiment({"tab:heat-response-diagnostics", run_tab_heat_response_diagnostics});
  register_experiment({"tab:extended-timing", run_tab_extended_timing});
  register_experiment({"tab:field-time", run_tab_field_time});
  register_experiment({"tab:field-mode-heat-method", run_tab_field_mode_heat_method});
  register_experiment({"tab:heat-steps", run_tab_heat_steps});
  register_experiment({"tab:moment-tensor", run_tab_moment_tensor});
  register_experiment({"tab:dgm-linear", run_tab_dgm_linear});
  register_experiment({"fig:field-channels", run_fig_field_channels});
  register_experiment({"tab:robustness-fixed", run_tab_robustness_fixed});
  register_experiment({"tab:robustness-full-grid", run_tab_robustness_full_grid});
  register_experiment({"tab:vlad-repeat", run_tab_vlad_repeat});
  register_experiment({"tab:codebook-transfer", run_tab_codebook_transfer});
  register_experiment({"tab:split-codebook-protocol", run_tab_split_codebook_protocol});
  register_experiment({"tab:seed-stability", run_tab_seed_stability});
  register_experiment({"tab:seed-permutation", run_tab_seed_permutation});
  register_experiment({"tab:protocol-cascade", run_tab_protocol_cascade});
  register_experiment({"fig:robustness-curves", run_fig_robustness_curves});
  register_experiment({"fig:native-fair", run_fig_native_fair});
  register_experiment({"fig:dimensionality", run_fig_dimensionality});
  register_experiment({"fig:protocol-audit", run_fig_protocol_audit});
  register_experiment({"tab:information-compression", run_tab_information_compression});
  register_experiment({"tab:ph-diagnostic", run_tab_ph_diagnostic});
  register_experiment({"tab:pyfm-correspondence", run_tab_pyfm_correspondence});
  register_experiment({"tab:pyfm-bandwidth", run_tab_pyfm_bandwidth});
  register_experiment({"tab:synchronized-seed-dgm", run_tab_synchronized_seed_dgm});
  register_experiment({"tab:spectral-compressibility", run_tab_spectral_compressibility});
  register_experiment({"tab:csas-extended", run_tab_csas_extended});
  register_experiment({"tab:symmetry-side", run_tab_symmetry_side});
  register_experiment({"tab:foundation-probe", run_tab_foundation_probe});
  register_experiment({"tab:followup-design-probes", run_tab_followup_design_probes});
  register_experiment({"tab:mechanism-probes", run_tab_mechanism_probes});
  register_experiment({"tab:negative-insights", run_tab_negative_insights});
  register_experiment({"tab:positioning", run_tab_positioning});
  register_experiment({"tab:conventions", run_tab_conventions});
}

}  // namespace pr
