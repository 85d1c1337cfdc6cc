#pragma once
// What the lattice mapping (pieces.cpp) and the exact mapping (exact.cpp) share.

#include <polyfab/mapping/pieces.h>

#include <array>
#include <cstdint>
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

/// Which coordinates of each exact piece vertex (Pieces::exactLatticePoints) are cut planes:
/// the seams between pieces are the edges with both ends on one cut plane.
class CutPlaneVertices {
 public:
  /// The vertices of @a lattice (kept by reference; vertices added later have no bits), in
  /// parallel.
  CutPlaneVertices(const std::array<std::vector<double>, 3>& planes,
                   const std::vector<Eigen::Vector3d>& lattice);
  /// Whether edge u - v lies on a cut plane (so v - u too).
  bool edgeOnPlane(int u, int v) const {
    for (int a = 0; a < 3; ++a)
      if ((mBits[std::size_t(u)] >> a & 1) && mLattice[u][a] == mLattice[v][a]) return true;
    return false;
  }
  /// Whether two corners of @a t lie on planes of one axis; if not (most skin triangles), no
  /// edge of @a t is on a cut plane.
  bool mayHaveEdgeOnPlane(const std::array<int, 3>& t) const {
    const int b0 = mBits[std::size_t(t[0])], b1 = mBits[std::size_t(t[1])],
              b2 = mBits[std::size_t(t[2])];
    return ((b0 & b1) | (b1 & b2) | (b2 & b0)) != 0;
  }

 private:
  const std::vector<Eigen::Vector3d>& mLattice;
  std::vector<std::uint8_t> mBits;  ///< per vertex, bit a: coordinate a is a cut plane
};

/// Volume, bounding box, face counts, internal flag and lattice box of every piece.
void pieceStatistics(const sweep::Decomposition& decomposition, Pieces& pieces);

}  // namespace polyfab::mapping::detail
