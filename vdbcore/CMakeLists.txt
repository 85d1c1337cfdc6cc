polyfab_module(NAME vdbcore
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS OpenVDB::openvdb TBB::tbb)
