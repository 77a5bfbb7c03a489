cmake_minimum_required(VERSION 3.18)
# The version lives in CITATION.cff and only there (with its release date): the CLI, the run records,
# `paper_repro cite` and the source archive all read it from there through PROJECT_VERSION.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/CITATION.cff PR_CFF_VERSION_LINE REGEX "^version:")
string(REGEX REPLACE "^version:[ ]*\"?([0-9]+\\.[0-9]+\\.[0-9]+)\"?[ ]*$" "\\1" PR_VERSION "${PR_CFF_VERSION_LINE}")
if(NOT PR_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "CITATION.cff: no 'version: X.Y.Z' line (found '${PR_CFF_VERSION_LINE}')")
endif()
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/CITATION.cff PR_CFF_DATE_LINE REGEX "^date-released:")
string(REGEX REPLACE "^date-released:[ ]*\"?([0-9-]+)\"?[ ]*$" "\\1" PR_RELEASE_DATE "${PR_CFF_DATE_LINE}")
if(NOT PR_RELEASE_DATE MATCHES "^[0-9][0-9][0-9][0-9]-[0-9][0-9]-[0-9][0-9]$")
  message(FATAL_ERROR "CITATION.cff: no 'date-released: YYYY-MM-DD' line (found '${PR_CFF_DATE_LINE}')")
endif()
project(paper_repro VERSION ${PR_VERSION} LANGUAGES C CXX)  # C is required: VTK (via PCL) needs MPI::MPI_C

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Published numbers: plain -O2, no -ffast-math, no -march=native (Debian's PCL/Open3D are generic x86-64).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
option(PR_WERROR "Treat warnings as errors" OFF)
# Fuzz build (scripts/fuzz.sh): clang, libFuzzer harnesses only (tests/fuzz), nothing else built.
option(PR_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
if(PR_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PR_FUZZ=ON needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()
# The Python module (python/) links the static libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(PR_WARNINGS -Wall -Wextra)
if(PR_WERROR)
  list(APPEND PR_WARNINGS -Werror)
endif()

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Spectra CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(Ceres CONFIG REQUIRED)      # also defines SuiteSparse::* targets
find_package(doctest CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of cache keys and checksums (EVP)
find_package(benchmark CONFIG QUIET)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(Open3D CONFIG REQUIRED)
# PCL for src/perturb only: these components need no VTK (io/surface/features would find VTK 9.1).
find_package(PCL 1.13 REQUIRED COMPONENTS common filters kdtree search)
# CGAL last: it prepends Find*.cmake modules that would shadow later module-mode lookups.
find_package(CGAL CONFIG REQUIRED)
include(CGAL_Eigen3_support)

# CHOLMOD through our own imported target rather than Ceres's SuiteSparse::CHOLMOD: Ceres's
# FindSuiteSparse links ATLAS's libf77blas explicitly, which then wins over the BLAS chosen by
# Debian's alternatives (OpenBLAS when libopenblas0-pthread is installed). libcholmod's own
# dependency on libblas.so.3 keeps that choice with the system.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(pr_cholmod INTERFACE)
target_include_directories(pr_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(pr_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
# Ceres likewise: its exported target links ATLAS (libf77blas, libatlas) directly, and libceres.so
# itself needs libf77blas. Linking the system libblas/liblapack first (as direct dependencies of the
# program) keeps Debian's BLAS choice ahead of ATLAS in the symbol lookup order.
find_library(CERES_LIBRARY ceres REQUIRED)
find_library(SYSTEM_BLAS_LIBRARY blas REQUIRED)
find_library(SYSTEM_LAPACK_LIBRARY lapack REQUIRED)
add_library(pr_ceres INTERFACE)
target_include_directories(pr_ceres INTERFACE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(pr_ceres INTERFACE ${SYSTEM_BLAS_LIBRARY} ${SYSTEM_LAPACK_LIBRARY} ${CERES_LIBRARY} glog::glog Eigen3::Eigen)
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
# MUMPS, sequential build (Debian libmumps-seq-dev: its own fake MPI, no MPI runtime): multifrontal
# symmetric-indefinite LDLᵀ with pivoting (FactorizationKind::mumps_ldlt).
find_path(MUMPS_INCLUDE_DIR dmumps_c.h PATH_SUFFIXES mumps)
find_library(DMUMPS_SEQ_LIBRARY dmumps_seq)
find_library(MUMPS_COMMON_SEQ_LIBRARY mumps_common_seq)
if(NOT MUMPS_INCLUDE_DIR OR NOT DMUMPS_SEQ_LIBRARY OR NOT MUMPS_COMMON_SEQ_LIBRARY)
  message(FATAL_ERROR "MUMPS (sequential) not found: dmumps_c.h='${MUMPS_INCLUDE_DIR}', libdmumps_seq="
                      "'${DMUMPS_SEQ_LIBRARY}', libmumps_common_seq='${MUMPS_COMMON_SEQ_LIBRARY}'. Install "
                      "libmumps-seq-dev (scripts/setup-debian.sh).")
endif()
add_library(pr_mumps INTERFACE)
target_include_directories(pr_mumps INTERFACE ${MUMPS_INCLUDE_DIR})
target_link_libraries(pr_mumps INTERFACE ${DMUMPS_SEQ_LIBRARY} ${MUMPS_COMMON_SEQ_LIBRARY})

# Git commit and dirty flag, recorded in every .tex header and .json run record. The program asks git
# at run time; these configure-time values are what it reports where the source tree is no git
# checkout, e.g. the Docker image, which is built without .git and given them as build arguments
# (-DPR_GIT_COMMIT=<sha> -DPR_GIT_DIRTY=true|false; "unknown" when not given).
if(NOT PR_GIT_COMMIT)
  execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE PR_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(PR_GIT_COMMIT)
    execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE _pr_git_status RESULT_VARIABLE _pr_git_status_rc ERROR_QUIET)
    if(_pr_git_status_rc EQUAL 0)
      if(_pr_git_status)
        set(PR_GIT_DIRTY true)
      else()
        set(PR_GIT_DIRTY false)
      endif()
    endif()
  endif()
endif()
if(NOT PR_GIT_COMMIT)
  set(PR_GIT_COMMIT "unknown")
endif()
if(NOT PR_GIT_DIRTY MATCHES "^(true|false)$")
  set(PR_GIT_DIRTY "unknown")
endif()
# Versions of the Debian packages the environment report names for libraries without a version
# macro, as built against: the runtime image has the shared libraries but not these -dev packages.
execute_process(COMMAND dpkg-query -W [=[-f=${Package}=${Version};]=] libspectra-dev libyaml-cpp-dev libpcl-dev
                        libopen3d-dev OUTPUT_VARIABLE PR_BUILD_PACKAGE_VERSIONS ERROR_QUIET)

# Real scanned meshes for tests, from Debian's libcgal-demo (never committed to this repository).
set(PR_CGAL_DATA_TARBALL /usr/share/doc/libcgal-dev/data.tar.gz)
set(PR_CGAL_DATA_DIR ${CMAKE_BINARY_DIR}/cgal_data)
if(EXISTS ${PR_CGAL_DATA_TARBALL} AND NOT EXISTS ${PR_CGAL_DATA_DIR}/.extracted)
  file(MAKE_DIRECTORY ${PR_CGAL_DATA_DIR})
  execute_process(COMMAND tar -xzf ${PR_CGAL_DATA_TARBALL} -C ${PR_CGAL_DATA_DIR} RESULT_VARIABLE _tar_rc)
  if(_tar_rc EQUAL 0)
    file(TOUCH ${PR_CGAL_DATA_DIR}/.extracted)
  endif()
endif()

include(cmake/modules.cmake)

if(PR_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

enable_testing()
include(doctest)
add_library(pr_test_main OBJECT tests/doctest_main.cpp)
target_link_libraries(pr_test_main PUBLIC doctest::doctest)

# Layers in the order of the paper's protocol cascade (see docs/design.md).
add_subdirectory(src/core)
add_subdirectory(src/mesh)
add_subdirectory(src/operators)
add_subdirectory(src/perturb)
add_subdirectory(src/fields)
add_subdirectory(src/descriptors)
add_subdirectory(src/aggregate)
add_subdirectory(src/retrieval)
add_subdirectory(src/matching)
add_subdirectory(src/diagnostics)
add_subdirectory(src/figures)
add_subdirectory(src/lift)  # lifted view features (tab:foundation-probe)
add_subdirectory(src/data)
add_subdirectory(src/repro)
add_subdirectory(experiments)
add_subdirectory(paper_repro)
add_subdirectory(python)
add_subdirectory(tests)

# The release's source archive: `cmake --build build --target source-archive` writes
# paper_repro-<version>.tar.gz (git archive of HEAD plus a SHA256SUMS of every file in it) and its
# .sha256 beside it. It refuses to build if a mesh file would be in it: meshes are never distributed.
add_custom_target(source-archive
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/source-archive.sh ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${CMAKE_BINARY_DIR}
  COMMENT "source archive paper_repro-${PROJECT_VERSION}.tar.gz"
  VERBATIM)
