#pragma once
/// @file stitch.h
/// @brief Close the seams the exact interfaces miss where the polycube map is degenerate
///        (private to the mapping module).
///
/// Where snapping collapses a sliver of the polycube onto a polycube edge (a triangle whose three
/// vertices lie on one edge line, a fold along an edge), the skin's cut curve there has no area
/// in lattice space: the plane triangulations cannot see it, and the two pieces on either side
/// are left with matching open loops (real curves on the model). This pass closes each such
/// loop with one shared patch:
///
///   std::size_t loops = stitchSeams(planes, pieces);
///
/// Only edges on a cut plane are looked at (both ends on the plane). An open edge u -> v of
/// piece A whose reverse v -> u is an open edge of exactly one other
/// piece B is a seam between A and B. The seams of each pair (A, B) are split into closed
/// directed loops; each loop gets a fan around one new vertex (the loop's mean, in model and
/// in lattice space), added to A and, reversed, to B as interface triangles. The patch is
/// shared vertex for vertex, so the pieces' volumes still cancel exactly, and the skins are
/// untouched. Loops that do not close (a seam shared with a third piece, unmatched edges) are
/// left as they are, so the checks still see them.
///
/// Then, if a seam edge is left open, the holes whose open edges (on one plane or not) each have
/// their reverse open in exactly one other piece: where a patch of skin
/// maps to a point of lattice space (a cut line through a sliver that snapping collapsed), the
/// pieces meeting there are left with such holes. Between two pieces, each loop gets one shared
/// fan as above. Between three or more pieces meeting along a junction, every piece's hole must
/// be one loop that runs from one junction vertex to the other beside one piece and back beside
/// another, the same two junction vertices for all: each pair of pieces then shares one fan over
/// its part of the hole closed by the chord between the junction vertices, so each piece's fans
/// close its hole and the chord lies inside it. Other holes are left as they are.
/// Deterministic: the pieces' open seam edges are found in parallel and gathered in piece
/// order, the rest is serial.

#include <polyfab/mapping/pieces.h>

#include <array>
#include <cstddef>
#include <vector>

namespace polyfab::mapping::detail {

/// @brief Close matching open loops of exact pieces with shared patches (seams, then the other
///        holes, see the file comment); returns the loops and holes closed.
std::size_t stitchSeams(const std::array<std::vector<double>, 3>& planes, Pieces& pieces);


}  // namespace polyfab::mapping::detail
