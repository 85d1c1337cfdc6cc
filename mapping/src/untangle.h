#pragma once
/// @file untangle.h
/// @brief Turn polycube elements that snapping turned over back (private to the mapping module).
///
/// Snapping puts every boundary vertex on its charts' planes and leaves its other coordinates
/// where they were; near polycube edges and corners of real data that turns small triangles
/// over inside their plane (and tets with them), so the snapped surface folds onto itself and
/// no longer bounds its cells once. The exact mapping only needs a polycube with the pair's
/// connectivity and every vertex on its planes (the skin is mapped by each triangle's own
/// barycentrics, so it stays the model surface wherever the vertices go), so the folded
/// vertices may move:
///
///   Untangled u = untangle(pair, polycube);   // u.points: polycube.points, some vertices moved
///
/// A vertex moves only along its free coordinates: a boundary vertex within its charts' planes
/// (so the planes and the chain of every chart, hence the lattice's cells, stay as they were), a
/// vertex of unaligned triangles only (on no plane, counted in no cell) and an interior vertex
/// of a volume pair anywhere. Two variants, the one leaving fewer turned elements wins:
///  - moves of the vertices of turned elements, each to its neighbours' centroid when that turns
///    more of its elements back than over, else to the position that maximises the smallest
///    distance margin of its turned elements while its good ones keep half their measure (a
///    linear program, CGAL's exact solver; at most 4096 of them), in vertex order, until a pass
///    turns nothing back;
///  - the same after a Jacobi relaxation of the turned elements' vertices and their neighbours
///    (the folds along polycube edges of real data are many vertices wide).
/// Deterministic: the vertex moves are serial; only the measures, and the re-embedding beside
/// the incidence rows, run in parallel.

#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace polyfab::mapping::detail {

struct Untangled {
  std::vector<Eigen::Vector3d> points;  ///< lattice coordinates
  std::size_t turnedBefore = 0;         ///< charted triangles and tets turned over (or flat)
  std::size_t turnedAfter = 0;
  std::size_t movedVertices = 0;
};

/// @brief The snapped polycube's points with turned elements untangled where a vertex move can.
Untangled untangle(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube);

}  // namespace polyfab::mapping::detail
