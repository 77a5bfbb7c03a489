# One doctest executable per module (tests/<module>_test.cpp; a missing file is a configure error).
pr_add_test(core LIBS pr_core glog::glog)
pr_add_test(mesh LIBS pr_mesh OpenMeshCore CGAL::CGAL)  # the TriMesh <-> OpenMesh and <-> CGAL round trips
pr_add_test(operators LIBS pr_operators pr_mesh)
pr_add_test(fields LIBS pr_fields pr_operators pr_mesh)
pr_add_test(descriptors LIBS pr_descriptors pr_fields pr_operators pr_mesh)
pr_add_test(spectral LIBS pr_descriptors pr_operators pr_mesh)
# The encoding test takes its local descriptors from the workspace (pr_repro).
pr_add_test(aggregate LIBS pr_aggregate pr_repro)
pr_add_test(retrieval LIBS pr_retrieval)
pr_add_test(data LIBS pr_data pr_mesh PkgConfig::MATIO)
pr_add_test(synthetic LIBS pr_data pr_mesh pr_operators)
pr_add_test(repro LIBS pr_repro)
pr_add_test(shard_policy LIBS pr_repro)
pr_add_test(methods LIBS pr_repro)
pr_add_test(record_view LIBS pr_repro)
pr_add_test(dgm_details LIBS pr_repro pr_operators pr_mesh)
pr_add_test(table LIBS pr_repro)
pr_add_test(experiments LIBS pr_experiments)
if(TARGET paper_repro)
  pr_add_test(cli LIBS pr_repro)
  if(TARGET cli_test)
    target_compile_definitions(cli_test PRIVATE PR_CLI_PATH="$<TARGET_FILE:paper_repro>")
    add_dependencies(cli_test paper_repro)
  endif()
  # Fault tests of the program (partial ground truth, failing columns, full disk, ...).
  pr_add_test(faults LIBS pr_repro)
  if(TARGET faults_test)
    target_compile_definitions(faults_test PRIVATE PR_CLI_PATH="$<TARGET_FILE:paper_repro>")
    add_dependencies(faults_test paper_repro)
  endif()
endif()
pr_add_test(geodesic_fields LIBS pr_fields pr_operators pr_mesh)
pr_add_test(figures LIBS pr_figures pr_mesh)
pr_add_test(gmsd LIBS pr_descriptors pr_operators pr_mesh)
pr_add_test(heat_approximation LIBS pr_descriptors pr_operators pr_mesh)
pr_add_test(perturb LIBS pr_perturb pr_mesh pr_core)
pr_add_test(matching LIBS pr_matching pr_descriptors pr_operators pr_mesh)
pr_add_test(diagnostics LIBS pr_diagnostics pr_operators pr_mesh)
# Experiment tests split by group so each file stays about one set of tables.
pr_add_test(experiments_correspondence LIBS pr_experiments pr_matching)
pr_add_test(experiments_contract LIBS pr_experiments pr_diagnostics)
pr_add_test(experiments_probes LIBS pr_experiments pr_diagnostics)
pr_add_test(experiments_foundation LIBS pr_experiments)
pr_add_test(experiments_cache LIBS pr_experiments pr_matching pr_diagnostics)
pr_add_test(lift LIBS pr_lift pr_mesh)
# The release's source archive (scripts/source-archive.sh); needs git and the built CLI.
if(TARGET paper_repro)
  add_test(NAME release:source_archive
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/release_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:paper_repro>
                   ${CMAKE_BINARY_DIR}/test-scratch/release)
  set_tests_properties(release:source_archive PROPERTIES SKIP_RETURN_CODE 77)
endif()
# Every *.md file and #section the sources, configs, tests, scripts and docs cite exists (docs/README.md).
add_test(NAME docs:references COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_references_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME docs:references_self_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_references_test.sh --self-test ${CMAKE_BINARY_DIR}/test-scratch/docs)
# Every C++ file is formatted as .clang-format says (scripts/format.sh rewrites them).
add_test(NAME format:check COMMAND ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
# Fuzz harnesses: corpus/regression replays as ctests (libFuzzer binaries with -DPR_FUZZ=ON).
add_subdirectory(fuzz)
