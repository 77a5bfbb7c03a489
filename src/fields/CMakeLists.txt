# CGAL's Heat_method_3 lives in its own library: CGAL adds -frounding-math to every file of a target
# that links it, and the other field code should not be compiled differently because of it.
pr_add_module(heat_method
  SOURCES heat_method.cpp
  PUBLIC_DEPS pr_core pr_mesh
  PRIVATE_DEPS CGAL::CGAL CGAL::Eigen3_support)

pr_add_module(fields
  SOURCES seeds.cpp heat_response.cpp geodesic_fields.cpp
  PUBLIC_DEPS pr_core pr_mesh pr_operators pr_heat_method)
