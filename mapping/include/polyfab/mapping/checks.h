#pragma once
/// @file checks.h
/// @brief Topological checks of one mapped piece (used by the CLI report and the tests).

#include <polyfab/mapping/pieces.h>

#include <cstddef>
#include <string>
#include <vector>

namespace polyfab::mapping {

/// @brief What checkPiece() found.
struct PieceCheck {
  bool closed = false;    ///< every edge is used by exactly two faces
  bool manifold = false;  ///< closed edges, and the faces around every vertex form one fan
  bool oriented = false;  ///< the two faces of every edge traverse it in opposite directions
  bool outward = false;   ///< positive enclosed model volume (after Pieces::mirrored)
  int euler = 0;          ///< V - E + F (2 for a topological ball)
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t boundaryEdges = 0;        ///< used once
  std::size_t nonManifoldEdges = 0;     ///< used three times or more
  std::size_t misorientedEdges = 0;     ///< used twice in the same direction
  std::size_t nonManifoldVertices = 0;  ///< more than one fan of faces
  double volume = 0;                    ///< as in PieceMesh::volume
  /// Where the piece is not a closed manifold: the vertices (ids into Pieces::points) of its
  /// open, non-manifold and misoriented edges and its non-manifold vertices, sorted, distinct
  /// (empty for a ball).
  std::vector<int> defectVertices;

  /// Closed, manifold, oriented, outward, and Euler characteristic 2.
  bool isBall() const { return closed && manifold && oriented && outward && euler == 2; }
  /// One line for reports, e.g. "ok" or "open: 4 boundary edges; euler 1".
  std::string describe() const;
};

/// @brief Check the topology and orientation of piece @a piece.
/// @throw InputError when @a piece is out of range.
PieceCheck checkPiece(const Pieces& pieces, int piece);

/// @brief checkPiece() of every piece, in parallel; result i is piece i.
std::vector<PieceCheck> checkPieces(const Pieces& pieces);

}  // namespace polyfab::mapping
