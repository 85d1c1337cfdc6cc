#include <openvdb/version.h>
#include <polyfab/vdbcore/version.h>

#include <Eigen/Core>
#include <oneapi/tbb/version.h>

namespace polyfab::vdbcore {

const char* version() { return POLYFAB_VERSION; }

std::vector<std::pair<std::string, std::string>> dependencyVersions() {
  return {{"openvdb", OPENVDB_LIBRARY_VERSION_STRING},
          {"tbb", TBB_VERSION_STRING},
          {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                        "." + std::to_string(EIGEN_MINOR_VERSION)}};
}

}  // namespace polyfab::vdbcore
