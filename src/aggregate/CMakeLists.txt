pr_add_module(aggregate
  SOURCES pooling.cpp kmeans.cpp vlad.cpp pca.cpp encoding.cpp
  PUBLIC_DEPS pr_core Eigen3::Eigen)
