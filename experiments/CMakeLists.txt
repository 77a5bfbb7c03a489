# One module per paper table/figure (see registry.cpp); the YAML configs beside them are read at run time.
add_library(pr_experiments STATIC
  registry.cpp common.cpp standalone.cpp
  tab_fair_vlad.cpp tab_native.cpp tab_efficiency.cpp tab_datasets.cpp tab_heat_response_diagnostics.cpp
  tab_extended_timing.cpp tab_field_time.cpp tab_field_mode_heat_method.cpp tab_heat_steps.cpp
  tab_moment_tensor.cpp tab_dgm_linear.cpp fig_field_channels.cpp
  tab_robustness_fixed.cpp tab_robustness_full_grid.cpp tab_vlad_repeat.cpp tab_codebook_transfer.cpp tab_split_codebook_protocol.cpp tab_seed_stability.cpp
  tab_seed_permutation.cpp tab_protocol_cascade.cpp fig_robustness_curves.cpp fig_native_fair.cpp fig_dimensionality.cpp fig_protocol_audit.cpp
  tab_information_compression.cpp tab_ph_diagnostic.cpp
  correspondence_common.cpp tab_pyfm_correspondence.cpp tab_pyfm_bandwidth.cpp tab_synchronized_seed_dgm.cpp tab_spectral_compressibility.cpp tab_csas_extended.cpp tab_symmetry_side.cpp tab_foundation_probe.cpp tab_followup_design_probes.cpp tab_mechanism_probes.cpp tab_negative_insights.cpp tab_positioning.cpp tab_conventions.cpp)
target_include_directories(pr_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(pr_experiments PRIVATE ${PR_WARNINGS})
target_link_libraries(pr_experiments PUBLIC pr_repro PRIVATE pr_figures pr_diagnostics pr_matching)
