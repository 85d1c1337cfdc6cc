# The print plan: fit, merge, orientation, supports, plates and the 3MF of a decomposition.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
polyfab_module(NAME fabrication
  PUBLIC_DEPS polyfab_mapping polyfab_sweep Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS embree TBB::tbb PkgConfig::LIB3MF)
