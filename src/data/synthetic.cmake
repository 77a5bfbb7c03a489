# Sources and link dependencies of the built-in synthetic benchmark, added to pr_data by
# src/data/CMakeLists.txt. The CGAL code lives in synthetic_mesher.cpp only.
set(PR_SYNTHETIC_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/synthetic.cpp
  ${CMAKE_CURRENT_LIST_DIR}/synthetic_mesher.cpp)
set(PR_SYNTHETIC_DEPS CGAL::CGAL CGAL::Eigen3_support)
