#pragma once
/// @file layout.h
/// @brief The output folder's file names: the one place that knows them (writers and the
///        renderer's reader both use these).

#include <cstdio>
#include <string>

namespace polyfab::output::layout {

constexpr const char* kPieces = "pieces.obj";      ///< every piece, one group per piece
constexpr const char* kExploded = "exploded.obj";  ///< pieces moved apart
constexpr const char* kCuboids = "cuboids.obj";    ///< the cut polycube, one group per cuboid
constexpr const char* kReport = "report.json";     ///< counts, pieces, checks, timings
constexpr const char* kPreview = "preview.png";    ///< optional picture
/// The print plan's pieces in print pose, every plate side by side along x (an overview: a
/// slicer wants one plate a file, see plateFileName()).
constexpr const char* kPlan3mf = "pieces.3mf";
constexpr const char* kPlanFolder = "print";  ///< the print plan's pieces as files

/// @brief print/plate_NN.3mf: plate @a plate (0-based) of the print plan, its pieces at their
///        places on the bed, one slicer job (NN 1-based, zero-padded to 2 digits or more).
inline std::string plateFileName(int plate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "plate_%02d.3mf", plate + 1);
  return std::string(kPlanFolder) + "/" + buffer;
}

}  // namespace polyfab::output::layout
