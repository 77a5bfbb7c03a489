pr_add_module(retrieval
  SOURCES metrics.cpp nearest.cpp
  PUBLIC_DEPS pr_core Eigen3::Eigen)
