# Sources and link dependencies of the built-in synthetic benchmark (src/data/synthetic/), added to
# pr_data by src/data/CMakeLists.txt. The CGAL code lives in synthetic/mesher.cpp only.
set(PR_SYNTHETIC_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/synthetic/skeletons.cpp
  ${CMAKE_CURRENT_LIST_DIR}/synthetic/skinning.cpp
  ${CMAKE_CURRENT_LIST_DIR}/synthetic/views.cpp
  ${CMAKE_CURRENT_LIST_DIR}/synthetic/mesher.cpp)
set(PR_SYNTHETIC_DEPS CGAL::CGAL CGAL::Eigen3_support)
