# Fuzz harnesses for every reader of outside input: OFF/PLY/OBJ meshes, TOSCA .vert/.tri and .mat,
# .vts ground truth, dataset manifests and the YAML configs. Each harness is built twice:
#  - always, as fuzz_replay_<target>: replays the seed corpus and every kept crash input
#    (tests/fuzz/regressions/<target>/) as a ctest, so a fixed finding stays fixed;
#  - with -DPR_FUZZ=ON and clang, as fuzz_<target>, a libFuzzer binary (scripts/fuzz.sh runs them).
# A replay links the project's libraries; a fuzz build compiles the readers' own sources into each
# harness so it instruments exactly the code under test without building the project sanitized.
set(PR_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(PR_FUZZ_MESH_SOURCES
  ${PROJECT_SOURCE_DIR}/src/core/fs.cpp
  ${PROJECT_SOURCE_DIR}/src/core/sha256.cpp
  ${PROJECT_SOURCE_DIR}/src/core/parallel.cpp
  ${PROJECT_SOURCE_DIR}/src/core/progress.cpp
  ${PROJECT_SOURCE_DIR}/src/mesh/io.cpp
  ${PROJECT_SOURCE_DIR}/src/mesh/validate.cpp
  ${PROJECT_SOURCE_DIR}/src/mesh/geometry.cpp)

# The sanitized readers, compiled once per set and shared by that set's harnesses (fuzz build only).
function(pr_fuzz_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  if(PR_FUZZ)
    add_library(${name} STATIC ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g -O1)
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
    target_link_libraries(${name} PUBLIC ${ARG_LIBS})
  endif()
endfunction()

# pr_fuzz_harness(<target> LIBS ... REPLAY_LIBS ... [DEFINES ...])
function(pr_fuzz_harness target)
  cmake_parse_arguments(ARG "" "" "LIBS;REPLAY_LIBS;DEFINES" ${ARGN})
  set(harness ${PR_FUZZ_DIR}/fuzz_${target}.cpp)
  if(target MATCHES "^mesh_")
    set(harness ${PR_FUZZ_DIR}/fuzz_mesh_reader.cpp)
  endif()
  if(PR_FUZZ)
    set(exe fuzz_${target})
    add_executable(${exe} ${harness})
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    set(exe fuzz_replay_${target})
    add_executable(${exe} ${harness} ${PR_FUZZ_DIR}/replay_main.cpp)
    set(ARG_LIBS ${ARG_REPLAY_LIBS})
    add_test(NAME fuzz:${target}_replay
             COMMAND ${exe} ${PR_FUZZ_DIR}/corpus/${target} ${PR_FUZZ_DIR}/regressions/${target})
    # A kept hang must fail quickly, not after ctest's default 25 minutes.
    set_tests_properties(fuzz:${target}_replay PROPERTIES ENVIRONMENT PR_FUZZ_VERBOSE=1 TIMEOUT 60)
  endif()
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PR_FUZZ_DIR})
  target_compile_definitions(${exe} PRIVATE ${ARG_DEFINES})
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS})
endfunction()

pr_fuzz_library(pr_fuzz_mesh SOURCES ${PR_FUZZ_MESH_SOURCES} LIBS Eigen3::Eigen fmt::fmt OpenMeshCore TBB::tbb)
foreach(format off ply obj)
  pr_fuzz_harness(mesh_${format} LIBS pr_fuzz_mesh REPLAY_LIBS pr_mesh DEFINES PR_FUZZ_MESH_EXTENSION=".${format}")
endforeach()
include(${PROJECT_SOURCE_DIR}/src/data/prepare.cmake)
pr_fuzz_library(pr_fuzz_data
  SOURCES ${PROJECT_SOURCE_DIR}/src/data/manifest.cpp ${PR_PREPARE_SOURCES}
  LIBS pr_fuzz_mesh yaml-cpp PkgConfig::MATIO DEFINES PR_VERSION_STRING="${PROJECT_VERSION}")
foreach(target tosca_ascii tosca_mat vts manifest)
  pr_fuzz_harness(${target} LIBS pr_fuzz_data REPLAY_LIBS pr_data)
endforeach()
pr_fuzz_library(pr_fuzz_config SOURCES ${PROJECT_SOURCE_DIR}/src/repro/config.cpp
                LIBS yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
pr_fuzz_harness(config LIBS pr_fuzz_config REPLAY_LIBS pr_repro)
