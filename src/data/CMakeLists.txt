# pr_data: manifests, dataset preparation from raw downloads, and (from synthetic.cmake, written by
# the synthetic-benchmark module) the built-in synthetic benchmark.
set(PR_SYNTHETIC_SOURCES "")
set(PR_SYNTHETIC_DEPS "")
if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/synthetic.cmake)
  include(${CMAKE_CURRENT_LIST_DIR}/synthetic.cmake)
endif()
include(${CMAKE_CURRENT_LIST_DIR}/prepare.cmake)

pr_add_module(data
  SOURCES manifest.cpp ${PR_PREPARE_SOURCES} ${PR_SYNTHETIC_SOURCES}
  PUBLIC_DEPS pr_core pr_mesh
  PRIVATE_DEPS yaml-cpp PkgConfig::MATIO ${PR_SYNTHETIC_DEPS})
# Recorded in every manifest's `generator` field.
target_compile_definitions(pr_data PRIVATE PR_VERSION_STRING="${PROJECT_VERSION}")
