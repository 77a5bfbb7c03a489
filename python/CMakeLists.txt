# The Python module `paper_repro` (pybind11) for Debian's /usr/bin/python3 (with python3-numpy and
# python3-scipy): part of the default build when pybind11 is found, written to build/python/.
# Use it with PYTHONPATH=build/python (docs/python.md).
option(PR_PYTHON "Build the Python module (needs pybind11-dev)" ON)
if(NOT PR_PYTHON)
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's Python: the one python3-numpy / python3-scipy belong to (a pyenv python3 may come first on PATH).
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found: the Python module is not built (scripts/setup-debian.sh installs pybind11-dev)")
  return()
endif()

# NO_EXTRAS: no link-time optimisation or stripping, so the module runs the library's code as compiled.
pybind11_add_module(pr_python MODULE NO_EXTRAS module.cpp)
set_target_properties(pr_python PROPERTIES OUTPUT_NAME paper_repro LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(pr_python PRIVATE ${PR_WARNINGS})
target_link_libraries(pr_python PRIVATE pr_experiments pr_matching pr_repro pr_data pr_mesh)

# tests/test_paper_repro.py through pytest, on the CGAL test meshes and the built CLI.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy, scipy"
                RESULT_VARIABLE _pr_python_test_deps OUTPUT_QUIET ERROR_QUIET)
if(NOT _pr_python_test_deps EQUAL 0)
  message(WARNING "${Python_EXECUTABLE} lacks pytest, numpy or scipy: python:pytest is not registered "
                  "(scripts/setup-debian.sh installs python3-pytest python3-numpy python3-scipy)")
  return()
endif()
add_test(NAME python:pytest
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python:pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PR_CLI=$<TARGET_FILE:paper_repro>;PR_CGAL_DATA_DIR=${PR_CGAL_DATA_DIR};PR_SCRATCH=${CMAKE_BINARY_DIR}/test-scratch/python"
  TIMEOUT 600)
