#pragma once
/// @file planar_pieces.h
/// @brief Pieces of a bare closed model cut by exact planes: the skin is the model's own
///        triangles clipped by lattice planes, every interface a flat cross-section triangulated
///        with CGAL's constrained Delaunay triangulation, shared triangle for triangle.
///
/// The rule that gives every point of space (so every point of the model) exactly one piece:
/// - The space partition is a rectilinear grid whose planes are the cuboids' planes (every
///   min / max coordinate of a cuboid, per axis) plus one plane beyond the model's box on each
///   side. Each grid cell lies in one cuboid or outside the polycube.
/// - A cell inside a cuboid belongs to that cuboid's piece.
/// - The cells outside the polycube are given out by a breadth-first flood over face-adjacent
///   cells from the polycube's cells, in cell order: each takes the piece of the neighbour that
///   reached it first. So the cells just outside a cuboid's boundary face extend that cuboid
///   across the face (the cut planes extended outwards), corner regions go to one of the
///   cuboids beside them, and every piece's region is face-connected (each cell was reached from
///   a cell of the same piece).
/// - A region's boundary consists of grid faces, so every interface between two pieces is a
///   union of patches each on one axis-aligned lattice plane.
/// - A region can still hold several disconnected parts of the model (two ears passing through
///   the same cells beyond the polycube). The part of largest volume keeps the region's piece;
///   every other part joins the piece it shares the most interface area with (their common
///   interface disappears), until each piece is one connected part or its other parts touch no
///   other piece (counted in PlanarPieces::isolatedParts). Interfaces stay on lattice planes.
/// Every model point belongs to the piece of the grid cell it lies in; the model is nudged off the
/// lattice planes (vdbcore::voxelFrame()), so no vertex lies on a plane.

#include <polyfab/io/mesh.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/voxel_polycube.h>

#include <Eigen/Core>
#include <array>
#include <vector>

namespace polyfab::mapping {

/// @brief The partition of space into piece regions (see the file comment for the rule).
struct SpacePartition {
  /// Grid planes per axis, sorted, lattice units.
  std::array<std::vector<int>, 3> planes;
  /// Piece of grid cell (i,j,k) (cells between consecutive planes), index cellIndex().
  std::vector<int> label;
  int pieceCount = 0;

  Eigen::Vector3i dims() const {
    return Eigen::Vector3i(int(planes[0].size()) - 1, int(planes[1].size()) - 1,
                           int(planes[2].size()) - 1);
  }
  std::size_t cellIndex(int i, int j, int k) const {
    const Eigen::Vector3i d = dims();
    return (std::size_t(k) * std::size_t(d[1]) + std::size_t(j)) * std::size_t(d[0]) +
           std::size_t(i);
  }
  /// Grid cell index along @a axis of lattice coordinate @a x (clamped to the grid).
  int cellAlong(int axis, double x) const;
  /// Piece of the grid cell containing lattice point @a p.
  int pieceAt(const Eigen::Vector3d& p) const;
};

/// @brief Build the partition of space for a decomposition.
/// @param pieceCuboids cuboid ids per piece; empty = one piece per cuboid
/// @param latticeMin,latticeMax the model's bounding box in lattice coordinates
/// @throw InputError when there is no cuboid or a cuboid is in no piece.
SpacePartition partitionSpace(const sweep::Decomposition& decomposition,
                              const std::vector<std::vector<int>>& pieceCuboids,
                              const Eigen::Vector3d& latticeMin, const Eigen::Vector3d& latticeMax);

/// @brief One piece: a closed, outward triangle surface over PlanarPieces::points.
struct PlanarPiece {
  int id = 0;
  std::vector<int> cuboids;
  std::vector<std::array<int, 3>> triangles;
  /// Per triangle: the model triangle it is part of (skin), or -1 (interface).
  std::vector<int> source;
  /// Per triangle: the piece across it (interface), or -1 (skin).
  std::vector<int> neighbour;
  /// Per triangle: the region of the space partition it lies in: the piece's own id, or the
  /// region of a stray part that joined this piece (see the file comment).
  std::vector<int> region;
  std::size_t skinTriangles = 0, interfaceTriangles = 0;
  double volume = 0;  ///< enclosed volume in model units
};

/// @brief All pieces over one vertex array: the model's vertices first (their own coordinates,
///        unchanged), then the points where model edges and interior cut lines cross planes,
///        then the lattice corners used by interfaces.
struct PlanarPieces {
  std::vector<Eigen::Vector3d> points;         ///< model frame
  std::vector<Eigen::Vector3d> latticePoints;  ///< the same points in lattice coordinates
  std::vector<PlanarPiece> pieces;
  SpacePartition partition;
  std::size_t cutPoints = 0;         ///< points made by cutting (not model vertices, not corners)
  std::size_t cornerPoints = 0;      ///< lattice corners inside the model used by interfaces
  std::size_t clippedTriangles = 0;  ///< model triangles crossed by at least one plane
  std::size_t joinedParts = 0;       ///< stray parts given to a neighbouring piece
  std::size_t isolatedParts = 0;     ///< stray parts that touch no other piece (left in place)
};

/// @brief Options of cutPlanarPieces().
struct PlanarOptions {
  std::vector<std::vector<int>> pieceCuboids;  ///< empty = one piece per cuboid
  Progress progress;
};

/// @brief Cut a closed, outward model into pieces by the planes of a decomposition of its voxel
///        polycube.
///
/// Every model triangle is clipped by the partition's planes that cross it (all x planes, then
/// y, then z). A point where a model edge crosses a plane is computed once from that edge's own
/// end points, so both triangles of the edge share it bit for bit; a point on a cut line inside a
/// triangle is computed from that line's end points, and every point on a plane has its plane
/// coordinate set exactly. Each fragment goes to the piece of the grid cell it lies in. Each
/// grid plane's cross-section of the model (the cut segments, closed polygons possibly nested)
/// is triangulated together with the grid lines on that plane by CGAL's 2D constrained Delaunay
/// triangulation; a triangle is inside when an odd number of model segments separate it from
/// infinity, and becomes an interface of the two pieces on either side when they differ: the
/// same triangle, one orientation each.
/// @param model a closed outward surface (vdbcore::checkClosedSurface())
/// @param frame the voxel polycube's frame
/// @throw InputError when a cross-section crosses itself (the model self-intersects; naming the
///        plane), or for a bad pieceCuboids; Cancelled on request.
PlanarPieces cutPlanarPieces(const io::TriMesh& model, const vdbcore::VoxelFrame& frame,
                             const sweep::Decomposition& decomposition,
                             const PlanarOptions& options = {});

/// @brief Enclosed signed volume of one piece's triangles (model frame).
double pieceVolume(const PlanarPieces& pieces, int piece);

/// @brief The pieces in the structure the checks and writers take: PieceMesh::triangles with
///        their tags, neighbours and model triangles (triangleSources) over the shared points,
///        the lattice box of the piece's cuboids, the model-frame bounding box; latticePoints
///        are left empty (not integers here).
Pieces toPieces(const PlanarPieces& planar, const sweep::Decomposition& decomposition);

}  // namespace polyfab::mapping
