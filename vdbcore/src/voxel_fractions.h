#pragma once
// Inside fractions of the unit cells of a voxel polycube (private to vdbcore; see
// buildVoxelPolycube() in voxel_polycube.h).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace polyfab::vdbcore::detail {

/// Sample columns per cell edge: 8 x 8 columns along z per unit cell.
constexpr int kColumnsPerCell = 8;

/// @brief Inside fraction of every unit cell (index (k * dims.y + j) * dims.x + i) of a closed,
///        outward surface given in lattice coordinates, by columns along z.
///
/// Each cell is sampled by kColumnsPerCell^2 columns, at x = i + (a + 0.5) / kColumnsPerCell
/// (the same for y); the fraction is the mean over its columns of the inside length of the
/// column in [k, k+1]. A column's inside is where the surface's winding number is positive; the
/// winding number changes at each triangle the column crosses. Which triangles a column crosses is
/// decided exactly: the points are put on a fixed-point grid of 2^-20 lattice units and the 2D
/// orientation tests are done in 128-bit integers, with a column on a triangle's edge or vertex
/// moved by a symbolic perturbation (x + e, y + e^2). So a column crosses exactly one of the
/// triangles on either side of an edge, never both or neither, and the winding numbers are exact
/// integers; only the heights of the crossings are rounded. Cells beyond @a dims are ignored.
/// Deterministic for any thread count.
std::vector<float> columnFractions(const std::vector<Eigen::Vector3d>& lattice,
                                   const std::vector<std::array<int, 3>>& triangles,
                                   const Eigen::Vector3i& dims);

/// @brief The same fractions from an OpenVDB level set of the surface (meshToLevelSet with a
///        one-voxel band, 8^3 voxels per cell, the share of voxels with a negative distance): the
///        slower twin of columnFractions(), kept for the tests.
std::vector<float> levelSetFractions(const std::vector<Eigen::Vector3d>& lattice,
                                     const std::vector<std::array<int, 3>>& triangles,
                                     const Eigen::Vector3i& dims);

}  // namespace polyfab::vdbcore::detail
