#pragma once
/// @file pieces.h
/// @brief Carry every piece (a set of adjacent cuboids) back onto the model as a closed mesh.

#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice.h>
#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace polyfab::mapping {

/// @brief How vertices inside the polycube (on interfaces between pieces) are placed.
enum class InterfaceMode {
  Smooth,  ///< volume map (volume pairs) or harmonic extension over the interface graph (surface)
  Planar   ///< then projected onto a plane fitted to each interface patch (flat cuts for milling)
};

/// @brief What a piece's skin is (issue 9).
enum class SkinMode {
  /// Exact, unless its pieces do not all close (checked): then the lattice resampling, and
  /// Pieces::skinFallback says why (mapSkin(); the default).
  Auto,
  Exact,   ///< the model's own triangles cut by the cut planes (mapExact(), exact.h)
  Lattice  ///< the lattice resampled: boundary quads located on the model (mapPieces())
};

/// @brief "auto", "exact" or "lattice".
const char* toString(SkinMode mode);
/// @throw InputError for anything but "auto", "exact", "lattice" (case-insensitive).
SkinMode skinModeFromString(const std::string& name);

/// @brief Options of mapPieces() and mapSkin().
struct MappingOptions {
  /// Read by mapSkin() (exact.h); mapPieces() always resamples the lattice.
  SkinMode skin = SkinMode::Auto;
  /// Lattice skin: boundary quads of at most this many lattice cells per side. Exact skin,
  /// surface pairs: interface triangles this many times the cut curve's median segment near
  /// the skin, growing with the distance from it (ExactOptions::quadSize).
  int quadSize = 1;
  InterfaceMode interfaces = InterfaceMode::Smooth;
  /// Exact skin (mapSkin()): cut pieces that do not close where the input polycube is folded are
  /// merged with the pieces they meet there and mapped again (Pieces::skinMerge says which);
  /// false keeps them as cut (SkinMode::Exact) or resamples (SkinMode::Auto).
  bool mergeOpenPieces = true;
  polyfab::Progress progress;
};

enum class FaceTag : std::uint8_t { Skin, Interface };

/// @brief One piece in model space.
struct PieceMesh {
  int id = 0;
  std::vector<int> cuboids;               ///< cuboid ids in this piece
  std::vector<std::array<int, 4>> quads;  ///< indices into Pieces::points, outward in the polycube
  std::vector<FaceTag> tags;              ///< per quad
  std::vector<int> neighbours;            ///< per quad: the piece across it (-1 on the skin)
  /// Exact mode (mapExact()): triangles, indices into Pieces::points, outward in the polycube;
  /// lattice mode leaves them empty. A piece may hold both quads and triangles.
  std::vector<std::array<int, 3>> triangles;
  std::vector<FaceTag> triangleTags;    ///< per triangle
  std::vector<int> triangleNeighbours;  ///< per triangle: the piece across it (-1 on the skin)
  std::vector<int> triangleSources;     ///< per triangle: the pair's boundary triangle it is cut
                                        ///< from (skin), or -1 (interface)
  Eigen::Vector3i latticeMin = Eigen::Vector3i::Zero();  ///< lattice box of the piece's cells
  Eigen::Vector3i latticeMax = Eigen::Vector3i::Zero();  ///< (exclusive corner)
  Eigen::Vector3d bboxMin = Eigen::Vector3d::Zero(), bboxMax = Eigen::Vector3d::Zero();
  /// Enclosed model volume (quads split along their 0-2 diagonal, plus the triangles),
  /// sign-corrected for Pieces::mirrored: positive for a closed outward piece.
  double volume = 0;
  std::size_t skinFaces = 0, interfaceFaces = 0;  ///< quads + triangles of each kind
  bool internal = false;
  std::size_t faceCount() const { return quads.size() + triangles.size(); }
};

/// @brief What the exact mapping met on the way (all zero on clean input).
struct ExactStats {
  std::size_t cutTriangles = 0;       ///< polycube boundary triangles split by a cut plane
  std::size_t unsplitPolygons = 0;    ///< kept whole within rounding of a plane (still conforming)
  std::size_t singularCrossings = 0;  ///< crossings of degenerate simplices (placed at centroids)
  std::size_t invertedTets = 0;       ///< sectioned polycube tets of non-positive volume
  /// Skin fragments with no inside cell at their place (given the piece of the fragments
  /// around them), and those of them no piece could take (dropped).
  std::size_t unlabelled = 0, dropped = 0;
  std::size_t steinerPoints = 0;  ///< interior points of surface-pair interfaces
  /// Surface pairs: plane triangulations where the cut curve crossed itself or a cut line (a
  /// fold of the snapped surface near the plane): the crossing segments (crossingSegments) are
  /// left out and the rest triangulated, so only the pieces there stay open.
  std::size_t failedPlanes = 0, crossingSegments = 0;
  /// Polycube charted triangles and tets turned over (or flat) by snapping, before and after
  /// the exact mapping moved vertices within their planes to turn them back (untangle.h).
  std::size_t turnedElements = 0, turnedAfterUntangling = 0;
  std::size_t untangledVertices = 0;  ///< polycube vertices it moved
  /// Open loops left between two pieces where the snapped polycube is degenerate (its cut curve
  /// has no area in lattice space), closed by a shared patch each (stitch.h).
  std::size_t stitchedLoops = 0;
  /// mapSkin(): cut pieces that did not close, pieces merged away to close them, and how many
  /// times the merged pieces were mapped (MappingOptions::mergeOpenPieces).
  std::size_t openCutPieces = 0, mergedPieces = 0, mergeRounds = 0;
};

/// @brief All pieces over one shared vertex array: a lattice vertex used by several pieces has one
///        position, so neighbours match exactly.
struct Pieces {
  std::vector<Eigen::Vector3d> points;         ///< model space
  std::vector<Eigen::Vector3i> latticePoints;  ///< lattice coordinates of each point (lattice mode)
  /// Exact mode: lattice coordinates of each point (not integers in general).
  std::vector<Eigen::Vector3d> exactLatticePoints;
  std::vector<std::uint8_t> onSkin;  ///< point lies on the polycube surface
  std::vector<PieceMesh> pieces;
  std::size_t skinVertices = 0;
  std::size_t interfaceVertices = 0;
  std::size_t fallbacks = 0;  ///< vertices placed by the nearest-element fallback
  bool mirrored = false;      ///< model orientation is the polycube's mirror: writers flip faces
  ExactStats exact;           ///< exact mode only
  SkinMode skin = SkinMode::Lattice;  ///< what the skin is: Exact (mapExact) or Lattice
  /// Set by mapSkin() in SkinMode::Auto when the exact pieces could not stand and the lattice
  /// resampling was used instead: why (e.g. "3 of 15 exact pieces are not closed balls ...").
  std::string skinFallback;
  /// Set by mapSkin() when cut pieces did not close and were merged with their neighbours: which,
  /// and what they became (e.g. "5 of 15 cut pieces did not close (first: piece 6: ...); merged
  /// with the pieces they meet there: 11 closed pieces"), or that merging closed not all of them
  /// (then none are merged).
  std::string skinMerge;
};

/// @brief The Embree version the mapping module was built with, e.g. "3.13.5".
const char* embreeVersion();

/// @brief Map pieces onto the model.
///
/// Each piece's boundary (faces between its cells and other cells) is quadded on the sample
/// coordinates: per axis the union of the lattice planes and the multiples of
/// MappingOptions::quadSize, so neighbouring pieces' quads conform. Quads are outward in lattice
/// space, vertex 0 to 2 being the split diagonal. Vertex and face order do not depend on the
/// thread count. Skin vertices are located on the snapped polycube's triangles; interface
/// vertices through the tets (volume pairs) or a harmonic extension (surface pairs).
/// @param pieceCuboids cuboid ids per piece; empty = one piece per cuboid
/// @throw GeometryError when a vertex cannot be located at all; Cancelled on request.
Pieces mapPieces(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                 const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
                 const std::vector<std::vector<int>>& pieceCuboids = {},
                 const MappingOptions& options = {});

}  // namespace polyfab::mapping
