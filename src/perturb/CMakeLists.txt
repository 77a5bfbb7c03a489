# PCL, OpenMesh and CGAL stay PRIVATE: their include dirs, Qt/Boost defines and CGAL's
# -frounding-math must not leak into modules that link pr_perturb.
pr_add_module(perturb
  SOURCES perturb.cpp partial.cpp decimation.cpp remeshing.cpp noise.cpp
  PUBLIC_DEPS pr_core pr_mesh Eigen3::Eigen
  PRIVATE_DEPS pcl_common pcl_filters pcl_search pcl_kdtree OpenMeshCore OpenMeshTools CGAL::CGAL)
