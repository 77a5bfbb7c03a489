# Functional maps, ZoomOut and correspondence evaluation (paper "Descriptor–Solver Compatibility").
# Ceres only for the LBFGS solver; geodesics come through pr_heat_method (CGAL stays confined there).
pr_add_module(matching
  SOURCES functional_map.cpp zoomout.cpp evaluation.cpp
  PUBLIC_DEPS pr_core pr_mesh pr_operators pr_heat_method pr_retrieval
  PRIVATE_DEPS pr_ceres)
