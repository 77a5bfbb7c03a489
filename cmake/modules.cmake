# pr_add_module(<name> SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
#   A static library pr_<name> built from src/<name>/, with the project's warnings.
function(pr_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pr_${name} STATIC ${ARG_SOURCES})
  target_include_directories(pr_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(pr_${name} PRIVATE ${PR_WARNINGS})
  target_link_libraries(pr_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# pr_add_test(<module> LIBS ...): tests/<module>_test.cpp (which must exist) as its own doctest executable.
function(pr_add_test module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(src ${PROJECT_SOURCE_DIR}/tests/${module}_test.cpp)
  # A registered test whose file is missing would be skipped silently and pass having tested nothing.
  if(NOT EXISTS ${src})
    message(FATAL_ERROR "pr_add_test(${module}): ${src} does not exist")
  endif()
  # doctest_discover_tests splits names at ';': such a case would pass in ctest without running.
  file(STRINGS ${src} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;[^\"]*\"\\)")
  if(semicolon_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would split it and never run it): ${semicolon_names}")
  endif()
  add_executable(${module}_test ${src})
  target_compile_options(${module}_test PRIVATE ${PR_WARNINGS})
  target_include_directories(${module}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${module}_test PRIVATE
    PR_CGAL_DATA_DIR="${PR_CGAL_DATA_DIR}"
    PR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PR_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${module}_test PRIVATE pr_test_main ${ARG_LIBS})
  doctest_discover_tests(${module}_test TEST_PREFIX "${module}:")
endfunction()
