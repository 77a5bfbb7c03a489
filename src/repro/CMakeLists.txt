# Experiment infrastructure: table writer, content-addressed cache, literate YAML configs, run records.
# On top: descriptor methods from YAML, the workspace (datasets, cached descriptors), shared
# protocols and the experiment registry/runner.
pr_add_module(repro
  SOURCES table.cpp cache.cpp config.cpp record.cpp methods.cpp descriptor_families.cpp workspace.cpp shard_policy.cpp dataset_store.cpp geometry_cache.cpp descriptor_store.cpp perturbed_store.cpp extraction_timing.cpp dgm_details.cpp record_view.cpp protocols.cpp registry.cpp verify.cpp explain.cpp paper.cpp
  PUBLIC_DEPS pr_core pr_data pr_descriptors pr_aggregate pr_retrieval pr_perturb pr_lift nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp fmt::fmt)

# Build facts (version, configure-time commit, compiler, flags) for .tex headers and run records.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _pr_build_type_upper)
set(PR_BUILD_TYPE_FLAGS "${CMAKE_CXX_FLAGS_${_pr_build_type_upper}}")
configure_file(build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/repro/build_info.h @ONLY)
target_include_directories(pr_repro PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)

# record.cpp only reads version macros (CGAL, OpenMesh, CHOLMOD, Ceres, TBB headers under /usr/include)
# and links none of them, so the heavy libraries stay out of pr_repro's link line.
