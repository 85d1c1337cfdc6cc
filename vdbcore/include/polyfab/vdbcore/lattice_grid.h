#pragma once
/// @file lattice_grid.h
/// @brief OpenVDB access to a Lattice's sparse grid. Including this pulls in OpenVDB.

#include <openvdb/openvdb.h>
#include <polyfab/vdbcore/lattice.h>

namespace polyfab::vdbcore {

namespace detail {
struct LatticeGrid {
  openvdb::MaskGrid::Ptr grid;
};
}  // namespace detail

/// @brief The interior mask grid: active voxel (i,j,k) = lattice cell [i,i+1]x[j,j+1]x[k,k+1]
///        inside the polycube; the index-to-world transform maps lattice to polycube coordinates.
inline openvdb::MaskGrid::ConstPtr maskGrid(const Lattice& lattice) { return lattice.grid().grid; }

/// @brief Initialise OpenVDB once (thread-safe; idempotent).
void initializeOpenVdb();

}  // namespace polyfab::vdbcore
