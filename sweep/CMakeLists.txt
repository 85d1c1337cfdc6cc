polyfab_module(NAME sweep
  PUBLIC_DEPS polyfab_vdbcore Eigen3::Eigen
  PRIVATE_DEPS OpenVDB::openvdb TBB::tbb)
