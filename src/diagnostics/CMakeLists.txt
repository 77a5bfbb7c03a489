pr_add_module(diagnostics
  SOURCES ridge.cpp csas.cpp compressibility.cpp side_classifier.cpp persistence.cpp soft_voronoi.cpp mesh_quality.cpp
  PUBLIC_DEPS pr_core pr_operators pr_retrieval Eigen3::Eigen
  PRIVATE_DEPS pr_ceres)
