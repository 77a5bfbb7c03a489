# Sources of dataset preparation (src/data/prepare/: the raw readers, the pipeline, one recipe per
# dataset), used by pr_data (src/data/CMakeLists.txt) and by the data fuzz harnesses (tests/fuzz/).
set(PR_PREPARE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/prepare/raw_readers.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/pipeline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/faust_reg.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/tosca.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/kids.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/shrec20b.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/scape.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/remeshed.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/import.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prepare/status.cpp)
