#pragma once
/// @file orphans.h
/// @brief Pieces for skin fragments that have no inside cell at their place (private to the
///        mapping module).
///
/// A skin fragment goes to the piece of the lattice cell just inside the surface there. Where
/// snapping collapsed a sliver onto a polycube edge, turned a triangle over or flattened a step,
/// that cell is outside the polycube and the fragment is an orphan. Orphans joined by edges on
/// no cut plane form a group (no interface can start between them); each group takes the piece
/// most of its labelled neighbours across such edges have, in rounds, so groups behind groups
/// are reached (ties go to the smaller piece). A group bounded by cut-plane edges only (a sliver
/// on a cut line, a region the cut curve closes) asks @a fallback per fragment: the exact
/// mapping gives the piece of the inside cell nearest to it. Fragments still without a piece
/// (no inside cell near) take the piece of most labelled neighbours across any edge, in rounds,
/// so the skin keeps no hole where a neighbour can take it (rockerArm at R = 96); only those with
/// no labelled fragment reachable are dropped. Only the orphans' own neighbourhoods are visited.
/// Deterministic.

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "clip.h"

namespace polyfab::mapping::detail {

struct OrphanCounts {
  std::size_t orphans = 0;  ///< fragments that came in with piece -1
  std::size_t dropped = 0;  ///< of them, still -1 at the end
};

/// @brief Give the fragments with @a piece -1 a piece (see file comment); @a planes are the cut
///        planes per axis (sorted).
OrphanCounts labelOrphans(const std::vector<ClipFragment>& frags,
                          const std::vector<ClipVertex>& vertices,
                          const std::array<std::vector<double>, 3>& planes,
                          const std::function<int(const ClipFragment&)>& fallback,
                          std::vector<int>& piece);

}  // namespace polyfab::mapping::detail
