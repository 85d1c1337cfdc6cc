#pragma once
/// @file baseline.h
/// @brief A literal, dense implementation of the paper's section 4, the yardstick of the
///        benchmarks: the snapped polycube gridded into a dense array of lattice cells (one byte
///        per cell of the bounding box), a per-voxel sweep over every lattice edge for the concave
///        ones, paper-mode cuts (both planes of every concave edge cut the whole polycube), BFS
///        labelling over all voxels, and an octree over the polycube's triangles for point
///        location. Single-threaded, as the paper describes it. Not part of the library.

#include <polyfab/vdbcore/snap.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace polyfab::baseline {

/// @brief The polycube interior as a dense array of lattice cells over its bounding box, with
///        one empty cell of padding on every side (so neighbour lookups need no bounds checks).
struct DenseLattice {
  Eigen::Vector3i min = Eigen::Vector3i::Zero();   ///< lattice corner of cell (0,0,0)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< cells of the bounding box per axis
  /// (dims + 2)^3 bytes, x fastest; 1 = inside, 0 = outside (2 = visited by labelling).
  std::vector<std::uint8_t> cells;
  std::uint64_t insideCount = 0;

  Eigen::Vector3i padded() const { return dims + Eigen::Vector3i::Constant(2); }
  /// Index of lattice cell (i,j,k) relative to min, i.e. padded coordinates minus one.
  std::size_t index(int i, int j, int k) const {
    const Eigen::Vector3i n = padded();
    return (std::size_t(k + 1) * std::size_t(n[1]) + std::size_t(j + 1)) * std::size_t(n[0]) +
           std::size_t(i + 1);
  }
  bool inside(int i, int j, int k) const { return cells[index(i, j, k)] != 0; }
  std::size_t bytes() const { return cells.size(); }
};

/// @brief Bytes of the dense array for @a polycube (computed without allocating it).
std::uint64_t denseBytes(const vdbcore::SnappedPolycube& polycube);

/// @brief Fill the dense array: per (x,y) voxel column, z-ray parity against the polycube's
///        +-z triangles, tested at the column centre (top-left rule on shared edges).
DenseLattice voxelize(const vdbcore::SnappedPolycube& polycube);

/// @brief Result of the per-voxel edge sweep.
struct EdgeSweep {
  std::uint64_t concaveEdges = 0;      ///< unit lattice edges with 3 of 4 cells inside
  std::uint64_t nonManifoldEdges = 0;  ///< unit lattice edges with 2 diagonal cells inside
  /// Per axis, per lattice coordinate - min (0..dims): 1 where a cut plane lies (paper mode).
  std::array<std::vector<std::uint8_t>, 3> cut;
  /// Number of distinct cut planes over the three axes.
  std::size_t planeCount() const;
};

/// @brief Visit every unit lattice edge of the bounding box (all three axes, one pass over the
///        voxels) and mark both planes of every concave or non-manifold edge as cut.
EdgeSweep findConcaveEdges(const DenseLattice& lattice);

/// @brief One piece: the bounding box of a connected component.
struct Piece {
  Eigen::Vector3i min = Eigen::Vector3i::Zero();  ///< inclusive lattice corner
  Eigen::Vector3i max = Eigen::Vector3i::Zero();  ///< exclusive lattice corner
  bool internal = true;                           ///< no voxel face on the polycube boundary
  std::uint64_t cells = 0;
  bool isBox() const;
};

/// @brief Pieces and what labelling cost.
struct Labelling {
  std::vector<Piece> pieces;       ///< in the order of their first voxel (z, y, x)
  std::size_t peakQueueBytes = 0;  ///< largest BFS queue
};

/// @brief BFS over all inside voxels, never crossing a cut plane. Marks visited cells in
///        @a lattice (value 2), so it runs once per voxelization.
Labelling labelPieces(DenseLattice& lattice, const EdgeSweep& edges);

/// @brief The whole dense pipeline from a snapped polycube to pieces.
Labelling decompose(const vdbcore::SnappedPolycube& polycube);

/// @brief The closest point of a triangle set to a query point.
struct Location {
  int triangle = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  ///< weights of the triangle's corners
  double distance = 0;
};

/// @brief Closest point on triangle (a, b, c) to p, as barycentric weights (Ericson's regions).
Eigen::Vector3d closestBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// @brief An octree over triangles for closest-point queries (the paper's point location).
class Octree {
 public:
  /// @param maxLeafTriangles a node with more triangles is split (up to @a maxDepth levels)
  Octree(std::vector<Eigen::Vector3d> points, std::vector<std::array<int, 3>> triangles,
         int maxLeafTriangles = 12, int maxDepth = 12);

  /// Closest triangle to @a p and the barycentrics of the closest point on it.
  Location locate(const Eigen::Vector3d& p) const;
  /// The same by testing every triangle (the brute-force twin for tests).
  Location locateBruteForce(const Eigen::Vector3d& p) const;

  std::size_t nodeCount() const { return mNodes.size(); }
  std::size_t memoryBytes() const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int firstChild = -1;     ///< 8 consecutive children, or -1 for a leaf
    int begin = 0, end = 0;  ///< range in mLeafTriangles (leaves)
  };
  void build(int node, std::vector<int> triangles, int depth);
  double triangleDistance2(int t, const Eigen::Vector3d& p, Eigen::Vector3d* bary) const;

  std::vector<Eigen::Vector3d> mPoints;
  std::vector<std::array<int, 3>> mTriangles;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> mTriangleBoxes;
  std::vector<Node> mNodes;
  std::vector<int> mLeafTriangles;
  int mMaxLeaf, mMaxDepth;
};

}  // namespace polyfab::baseline
