pr_add_module(descriptors
  SOURCES moments.cpp normalization.cpp dgm.cpp spectral.cpp gmsd.cpp heat_approximation.cpp tensor.cpp
  PUBLIC_DEPS pr_core pr_mesh pr_operators pr_fields)
