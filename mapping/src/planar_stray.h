#pragma once
// Stray parts of bare-model pieces (private to mapping; see cutPlanarPieces() in planar_pieces.h).

#include <polyfab/mapping/planar_pieces.h>

namespace polyfab::mapping::detail {

/// What joinStrayParts() did.
struct StrayReport {
  std::size_t joined = 0;    ///< parts given to a neighbouring piece
  std::size_t isolated = 0;  ///< parts left in their piece: they touch no other piece
};

/// Make every piece one connected surface where the rule allows: a region of the space partition
/// can hold several disconnected parts of the model (two ears passing through the same cells
/// beyond the polycube). The part of largest volume stays; every other part joins the piece it
/// shares the most interface area with, and the interface triangles between the two go from both
/// (they coincide, reversed), so both stay closed. Repeats until no piece has a part that can
/// move. A part touching no other piece stays where it is (counted). Every triangle keeps its
/// model source; the moved triangles keep their region in PlanarPiece::region. Skin triangles
/// stay before interface triangles in each piece. Deterministic.
StrayReport joinStrayParts(PlanarPieces& pieces);

}  // namespace polyfab::mapping::detail
