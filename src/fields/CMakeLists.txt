pr_add_module(fields
  SOURCES seeds.cpp heat_response.cpp
  PUBLIC_DEPS pr_core pr_mesh pr_operators)
