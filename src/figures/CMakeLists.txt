pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-png)
pr_add_module(figures
  SOURCES render.cpp figure.cpp
  PUBLIC_DEPS pr_core pr_mesh
  PRIVATE_DEPS Open3D::Open3D PkgConfig::CAIRO fmt::fmt)
