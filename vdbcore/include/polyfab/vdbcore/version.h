#pragma once
/// @file version.h
/// @brief Versions of polyfab and of the libraries it was built with, for reports.

#include <string>
#include <utility>
#include <vector>

namespace polyfab::vdbcore {

/// @brief polyfab's own version, e.g. "0.1.0".
const char* version();

/// @brief (library, version) of OpenVDB, TBB and Eigen as compiled into vdbcore.
std::vector<std::pair<std::string, std::string>> dependencyVersions();

}  // namespace polyfab::vdbcore
