#pragma once
// Interfaces of exact pieces for surface pairs (private to the mapping module): the planar
// patches between pieces, triangulated inside the skin's cut curve.

#include <polyfab/mapping/exact.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

namespace polyfab::mapping::detail {

/// Piece of the lattice cell containing lattice point p (-1 outside). p should not lie on a
/// lattice plane along the axes that matter.
using PieceAt = std::function<int(const Eigen::Vector3d& p)>;

/// Add the interface triangles of every pair of pieces on every cut plane.
///
/// Boundary: the skin's edges on the plane that are boundary edges of their piece's skin, plus
/// the lines where two cut planes cross inside the polycube (vertices at the cut curve, at the
/// third axis' cut planes and graded in between), shared by the two planes' patches. Spacing:
/// h = quadSize x the median length of the plane's skin segments near the skin (so the
/// interfaces follow the model's resolution whatever the lattice's), max(h, distance to the
/// cut curve) farther in (cdt.h's graded Steiner points; planes triangulated in parallel and
/// merged in plane order). A triangle goes to the pieces of the cells on either side (dropped
/// when they are one piece or outside).
/// New vertices are placed by the harmonic extension over all interface edges with the skin
/// vertices fixed (InterfaceMode::Planar: then flattened onto fitted planes).
/// @param pieces exact skins with points, exactLatticePoints; interfaces are appended
void addSurfaceInterfaces(const std::array<std::vector<double>, 3>& planes, const PieceAt& pieceAt,
                          const ExactOptions& options, Pieces& pieces);

}  // namespace polyfab::mapping::detail
