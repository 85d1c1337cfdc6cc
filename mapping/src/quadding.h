#pragma once
// Boundary quads of pieces on the compressed cell grid (private to the mapping module).

#include <polyfab/mapping/pieces.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace polyfab::mapping::detail {

/// The compressed cell grid as the quadding sees it, x fastest: cell (i,j,k) is
/// i + dims[0] * (j + dims[1] * k).
struct CellGrid {
  std::array<std::vector<int>, 3> planes;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::vector<int> piece;            ///< piece id per cell, -1 when in none
  std::vector<std::uint8_t> inside;  ///< inside the polycube
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * k);
  }
};

/// Sample coordinates along one axis: the planes and the multiples of quadSize between the first
/// and the last plane, sorted and distinct.
std::vector<int> sampleCoordinates(const std::vector<int>& planes, int quadSize);

/// Fill pieces.points-free topology: latticePoints, and per piece quads / tags / neighbours.
/// @a pieces.pieces must already hold pieceCount entries (ids set).
void buildBoundaryQuads(const CellGrid& grid, int quadSize, Pieces& pieces);

}  // namespace polyfab::mapping::detail
