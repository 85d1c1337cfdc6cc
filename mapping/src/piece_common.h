#pragma once
// What the lattice mapping (pieces.cpp) and the exact mapping (exact.cpp) share.

#include <polyfab/mapping/pieces.h>

#include <array>
#include <vector>

namespace polyfab::mapping::detail {

/// The pieces' cuboid lists: @a pieceCuboids, or one piece per cuboid when it is empty.
std::vector<std::vector<int>> pieceGroups(const std::vector<std::vector<int>>& pieceCuboids,
                                          int cuboidCount);

/// Piece of every cuboid (-1 = none).
/// @throw InputError for an unknown cuboid or a cuboid in two pieces.
std::vector<int> pieceOfCuboid(const std::vector<std::vector<int>>& groups, int cuboidCount);

/// Appends one triangle of an exact piece with its tag, neighbour piece (-1: none) and source
/// element (-1: none), keeping the four per-triangle arrays in step.
inline void addTriangle(PieceMesh& mesh, const std::array<int, 3>& t, FaceTag tag, int neighbour,
                        int source) {
  mesh.triangles.push_back(t);
  mesh.triangleTags.push_back(tag);
  mesh.triangleNeighbours.push_back(neighbour);
  mesh.triangleSources.push_back(source);
}

/// Volume, bounding box, face counts, internal flag and lattice box of every piece.
void pieceStatistics(const sweep::Decomposition& decomposition, Pieces& pieces);

}  // namespace polyfab::mapping::detail
