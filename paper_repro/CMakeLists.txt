add_executable(paper_repro main.cpp commands.cpp bench.cpp explain_command.cpp describe.cpp match.cpp)
target_compile_options(paper_repro PRIVATE ${PR_WARNINGS})
# bench: the bare bounds call CHOLMOD/UMFPACK/MUMPS directly, --subdivide uses OpenMesh's Loop subdivider.
target_link_libraries(paper_repro PRIVATE pr_experiments pr_repro pr_data CLI11::CLI11 fmt::fmt yaml-cpp
  pr_cholmod pr_mumps ${UMFPACK_LIBRARY} OpenMeshCore)
target_include_directories(paper_repro PRIVATE ${UMFPACK_INCLUDE_DIR})
