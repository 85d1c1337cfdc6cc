#pragma once
/// @file cdt.h
/// @brief Constrained Delaunay triangulation of a planar region bounded by nested polygons
///        (CGAL's 2D constrained triangulation, included only in cdt.cpp). Plain data in and out.
///
/// API (private to the mapping module; also used for bare meshes, issue 13):
///
///   CdtInput in;  in.points = boundary vertices (2D); in.segments = boundary edges (id pairs)
///   in.steinerSpacing = h;            // optional interior points on an h-grid
///   in.grading = g;                   // optional: spacing max(h, g x distance to the boundary)
///   CdtResult r = triangulateRegion(in);
///   // r.points: in.points (same ids), then the Steiner points
///   // r.triangles: counter-clockwise, covering the points inside an odd number of loops
///   //   (outer boundaries and holes in any orientation, islands in holes included)
///
/// The boundary is never split: every segment is an edge of the result (so the triangulation
/// conforms to whatever mesh the boundary came from). Input points with equal coordinates are
/// one vertex (CdtResult::mergedInto says which id stands for each). Deterministic.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace polyfab::mapping::detail {

struct CdtInput {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::array<int, 2>> segments;  ///< the closed boundary loops, any orientation
  double steinerSpacing = 0;                 ///< grid spacing of interior points (0 = none)
  /// Graded interior points (0 = the uniform h-grid, h = steinerSpacing): the spacing wanted at
  /// a point is max(h, grading x its distance to the nearest sizing segment). The points are
  /// those of the nested grids h 2^k Z^2 whose coarsest grid is no coarser than that spacing,
  /// so the interior grows coarse away from the boundary and the number of points follows the
  /// boundary's length in units of h, not the region's area.
  double grading = 0;
  /// Per segment: whether the size field grows away from it (empty = every segment).
  std::vector<std::uint8_t> sizing;
  /// Return every finite triangle with its nesting level (CdtResult::levels) instead of those
  /// inside an odd number of loops; Steiner points then go into every face of level > 0.
  bool allFaces = false;
  /// Leave out the segments that cross another one (interiors meeting at a point that is an
  /// endpoint of neither: a folded boundary) instead of throwing; CdtResult::crossingSegments
  /// lists them. The other segments are all edges of the result.
  bool skipCrossings = false;
};

struct CdtResult {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> mergedInto;  ///< per input point: the id used for it in triangles
  std::vector<int> levels;      ///< with CdtInput::allFaces: constraints crossed from outside
  std::size_t steinerPoints = 0;
  std::vector<int> crossingSegments;  ///< with CdtInput::skipCrossings: left out (sorted ids)
};

/// @brief Triangulate the region bounded by @a input's segments.
/// @throw GeometryError when two segments cross (the boundary is not a set of simple loops),
///        unless CdtInput::skipCrossings.
CdtResult triangulateRegion(const CdtInput& input);

}  // namespace polyfab::mapping::detail
