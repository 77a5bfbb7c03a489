pr_add_module(core
  SOURCES rng.cpp sha256.cpp progress.cpp parallel.cpp fs.cpp library_log.cpp
  PUBLIC_DEPS Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS TBB::tbb OpenSSL::Crypto glog::glog)
