pr_add_module(operators
  SOURCES laplacian.cpp factorization.cpp spectrum.cpp
  PUBLIC_DEPS pr_core pr_mesh Eigen3::Eigen
  PRIVATE_DEPS Spectra::Spectra pr_cholmod pr_mumps ${UMFPACK_LIBRARY} ${AMD_LIBRARY})
target_include_directories(pr_operators PRIVATE ${UMFPACK_INCLUDE_DIR})
