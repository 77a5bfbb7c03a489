pr_add_module(mesh
  SOURCES io.cpp validate.cpp geometry.cpp openmesh.cpp
  PUBLIC_DEPS pr_core Eigen3::Eigen
  PRIVATE_DEPS OpenMeshCore)
