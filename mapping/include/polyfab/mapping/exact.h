#pragma once
/// @file exact.h
/// @brief Exact pieces: the model's own surface cut by the cut planes (issue 9), the default
///        skin; mapPieces() is the lattice resampling (`--skin lattice`).

#include <polyfab/mapping/checks.h>
#include <polyfab/mapping/pieces.h>

#include <vector>

namespace polyfab::mapping {

/// @brief Options of mapExact().
struct ExactOptions {
  InterfaceMode interfaces = InterfaceMode::Smooth;
  /// Surface pairs: interface spacing near the skin, in units of the plane's median cut-curve
  /// segment (so it follows the model, not the lattice); farther in, the spacing is the distance
  /// to the cut curve (at least this), so interfaces grow with the curve's length, not the area.
  int quadSize = 1;
  polyfab::Progress progress;
};

/// @brief Map pieces onto the model exactly.
///
/// Skin: every snapped polycube boundary triangle is clipped by the decomposition's cut planes
/// (Decomposition::cutPlanes, applied globally); each fragment goes to the piece of the lattice
/// cell just inside the surface there, and its vertices are mapped to the model by the
/// triangle's own barycentrics, so the union of the skins is the model surface. Triangles no
/// plane crosses are kept unchanged. Interfaces of volume pairs: each polycube tet cut by each
/// plane (a triangle or quad), clipped by the other planes, between the pieces of the cells on
/// either side, mapped by the tet's affine map; crossings are computed once per (simplex,
/// planes), so skins and interfaces share them and every piece closes without stitching.
/// Interfaces of surface pairs: a constrained Delaunay triangulation of each planar patch,
/// boundary on the skin's cut curve, graded Steiner points (ExactOptions::quadSize), interior
/// by the harmonic extension (or the fitted plane in InterfaceMode::Planar). Planes and skin
/// fragments are processed in parallel, merged in a fixed order: the same output for any
/// thread count.
/// @param pieceCuboids cuboid ids per piece; empty = one piece per cuboid
/// @throw InputError for a bad piece list or a decomposition of another lattice; Cancelled.
Pieces mapExact(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
                const std::vector<std::vector<int>>& pieceCuboids = {},
                const ExactOptions& options = {});

/// @brief mapExact() or mapPieces() as MappingOptions::skin says (quadSize, interfaces and
///        progress passed on). Exact and auto skins: the exact pieces are checked
///        (checkPieces()); with MappingOptions::mergeOpenPieces, cut pieces that do not close
///        (where the input polycube folds) are merged with the pieces they meet there and mapped
///        again (Pieces::skinMerge, ExactStats::mergedPieces). SkinMode::Auto then, when a piece
///        is still not a closed ball or a skin fragment found no inside cell, maps the caller's
///        pieces by the lattice instead and says why in Pieces::skinFallback.
/// @param checks when not null: checkPieces() of the returned pieces where mapSkin() made them
///        (exact pieces, unless SkinMode::Exact without merging), so a caller need not check
///        large models twice; else cleared
Pieces mapSkin(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
               const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
               const std::vector<std::vector<int>>& pieceCuboids, const MappingOptions& options,
               std::vector<PieceCheck>* checks = nullptr);

}  // namespace polyfab::mapping
