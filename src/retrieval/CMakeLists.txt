pr_add_module(retrieval
  SOURCES metrics.cpp
  PUBLIC_DEPS pr_core Eigen3::Eigen)
