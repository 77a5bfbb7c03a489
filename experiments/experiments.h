#pragma once
// One function per paper table/figure; register_paper_experiments() adds them all to the registry.
#include "repro/registry.h"

namespace pr::experiments {

ExperimentOutput run_method_grid(ExperimentContext& context);  // methods × datasets, mAP / top-1
ExperimentOutput run_robustness_table(ExperimentContext& context,
                                      bool severity_column);  // frozen-codebook drops
ExperimentOutput run_tab_fair_vlad(ExperimentContext& context);
ExperimentOutput run_tab_extended_baselines(ExperimentContext& context);
ExperimentOutput run_tab_native(ExperimentContext& context);
ExperimentOutput run_tab_efficiency(ExperimentContext& context);
ExperimentOutput run_tab_datasets(ExperimentContext& context);
ExperimentOutput run_tab_heat_response_diagnostics(ExperimentContext& context);
ExperimentOutput run_tab_extended_timing(ExperimentContext& context);
ExperimentOutput run_tab_field_time(ExperimentContext& context);
ExperimentOutput run_tab_field_mode_heat_method(ExperimentContext& context);
ExperimentOutput run_tab_heat_steps(ExperimentContext& context);
ExperimentOutput run_tab_moment_tensor(ExperimentContext& context);
ExperimentOutput run_tab_dgm_linear(ExperimentContext& context);
ExperimentOutput run_fig_field_channels(ExperimentContext& context);
ExperimentOutput run_tab_robustness_fixed(ExperimentContext& context);
ExperimentOutput run_tab_robustness_full_grid(ExperimentContext& context);
ExperimentOutput run_tab_vlad_repeat(ExperimentContext& context);
ExperimentOutput run_tab_codebook_transfer(ExperimentContext& context);
ExperimentOutput run_tab_split_codebook_protocol(ExperimentContext& context);
ExperimentOutput run_tab_seed_stability(ExperimentContext& context);
ExperimentOutput run_tab_seed_permutation(ExperimentContext& context);
ExperimentOutput run_tab_protocol_cascade(ExperimentContext& context);
ExperimentOutput run_fig_robustness_curves(ExperimentContext& context);
ExperimentOutput run_fig_native_fair(ExperimentContext& context);
ExperimentOutput run_fig_dimensionality(ExperimentContext& context);
ExperimentOutput run_fig_protocol_audit(ExperimentContext& context);
ExperimentOutput run_tab_information_compression(ExperimentContext& context);
ExperimentOutput run_tab_ph_diagnostic(ExperimentContext& context);
ExperimentOutput run_tab_pyfm_correspondence(ExperimentContext& context);
ExperimentOutput run_tab_pyfm_bandwidth(ExperimentContext& context);
ExperimentOutput run_tab_synchronized_seed_dgm(ExperimentContext& context);
ExperimentOutput run_tab_spectral_compressibility(ExperimentContext& context);
ExperimentOutput run_tab_csas_extended(ExperimentContext& context);
ExperimentOutput run_tab_symmetry_side(ExperimentContext& context);
ExperimentOutput run_tab_foundation_probe(ExperimentContext& context);
ExperimentOutput run_tab_followup_design_probes(ExperimentContext& context);
ExperimentOutput run_tab_mechanism_probes(ExperimentContext& context);
ExperimentOutput run_tab_negative_insights(ExperimentContext& context);
ExperimentOutput run_tab_positioning(ExperimentContext& context);
ExperimentOutput run_tab_conventions(ExperimentContext& context);  // not in the paper

}  // namespace pr::experiments

namespace pr {
void register_paper_experiments();
}
