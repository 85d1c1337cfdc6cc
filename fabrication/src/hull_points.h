#pragma once
// A cheap superset of the vertices of a point set's convex hull, for cheaper oriented-box
// searches: a box (or a footprint) contains the points exactly when it contains these. And the
// same filter and boxes of unions of point sets (the plan's clusters of pieces) from summaries
// of each set, without concatenating them.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace polyfab::fabrication {
struct OrientedBox;
struct BoxSearch;
}  // namespace polyfab::fabrication

namespace polyfab::fabrication::detail {

/// @brief The points that are not strictly inside the hull of the extreme points along the 14
///        directions of the axes and the cube diagonals (Akl-Toussaint in 3D), in input order.
///
/// Every vertex of the convex hull is kept, and the dropped points lie inside the hull of those
/// kept, so the hull is the same. A point is dropped only when it is inside every face plane of
/// that polytope by 1e-9 of the points' extent, far above the rounding of the planes. All points
/// come back when there are fewer than 32 or the extreme points span no volume.
std::vector<Eigen::Vector3d> hullCandidates(const std::vector<Eigen::Vector3d>& points);

/// @brief The vertices of a triangle surface that its own triangles do not show to be inside
///        the others' hull: a vertex whose fan is closed and flat (every triangle of it facing
///        the first one's way to 1e-9 rad) lies in the polygon of its neighbours, so within 1e-9
///        of the fan's size of their hull, and is left out (flat faces and cut planes are most
///        of a piece's points). Input order; every vertex of open or bent fans is kept.
std::vector<Eigen::Vector3d> surfaceHullPoints(const std::vector<Eigen::Vector3d>& points,
                                               const std::vector<std::array<int, 3>>& triangles);

/// @brief The lowest and highest point of a set along each of the 7 directions of
///        hullCandidates() (x, y, z and the 4 cube diagonals), first on ties: what the filter
///        needs of a part to filter a union of parts without reading every point.
struct HullExtremes {
  std::size_t size = 0;              ///< points in the set
  std::array<double, 7> lowest{};    ///< least point . direction (x, y, z exactly)
  std::array<double, 7> highest{};   ///< greatest point . direction
  std::array<std::size_t, 7> low{};  ///< index of the first point at @c lowest
  std::array<std::size_t, 7> high{};
  static constexpr std::size_t kChunk = 16;  ///< points per run
  /// Box of each run of kChunk consecutive points (the last one shorter).
  std::vector<Eigen::Vector3d> chunkLo, chunkHi;
};

/// @brief The extremes of @a points (one pass).
HullExtremes hullExtremes(const std::vector<Eigen::Vector3d>& points);

/// @brief hullCandidates() of the concatenation of @a parts, point for point the same vector,
///        without concatenating: the extremes come from each part's @a extremes (hullExtremes()),
///        and with @a shortcuts a point is tested only against the planes that the boxes of its
///        part and of its run of points may cross: a box inside a plane by a margin far above the
///        rounding of the test passes it with all its points (a run inside every plane goes).
/// @param shortcuts false: test every point as hullCandidates() does (the twin of the shortcuts)
std::vector<Eigen::Vector3d> hullCandidates(
    const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
    const std::vector<const HullExtremes*>& extremes, bool shortcuts = true);

/// @brief The keys of a point in a frame (q = frame^T p): its coordinates and the sums and
///        differences of each pair (y + z, y - z, z + x, z - x, x + y, x - y), whose extents bound
///        the boxes of every rotation about the frame's axes.
using FrameKeys = Eigen::Array<double, 9, 1>;
inline FrameKeys frameKeys(const Eigen::Vector3d& q) {
  FrameKeys keys;
  keys << q.x(), q.y(), q.z(), q.y() + q.z(), q.y() - q.z(), q.z() + q.x(), q.z() - q.x(),
      q.x() + q.y(), q.x() - q.y();
  return keys;
}

/// @brief The least and greatest frameKeys() of a point set; the first three are its box.
struct FrameExtents {
  FrameKeys lo = FrameKeys::Constant(INFINITY), hi = FrameKeys::Constant(-INFINITY);
  bool empty() const { return !(lo[0] <= hi[0]); }
};

/// @brief The frame extents of @a points (one pass).
FrameExtents frameExtents(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& frame);

/// @brief frameExtents() of the concatenation of @a parts, the same to the bit on the first
///        @a keys keys (3: the box), without reading every point: a run of points whose box maps
///        inside the extents found so far (seeded by the parts' extreme points; for keys 1 to 3
///        by the union's extreme points only) by a margin above rounding is skipped. The other
///        keys are only the extents of those seeds (inside the true ones), as all of them are
///        with @a keys 0, from the summaries alone.
FrameExtents frameExtents(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                          const std::vector<const HullExtremes*>& extremes,
                          const Eigen::Matrix3d& frame, int keys = 9);

/// @brief The frame extents of the union's extreme points (the parts' along the 14 directions
///        that are extreme over all parts): inside those of all the points, from the summaries.
FrameExtents seedExtents(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                         const std::vector<const HullExtremes*>& extremes,
                         const Eigen::Matrix3d& frame);

/// @brief The box in @a frame of the points with extents @a e (fabrication::boxInFrame()).
OrientedBox frameBox(const FrameExtents& e, const Eigen::Matrix3d& frame);

/// @brief Points in a frame (q = frame^T p) with their frameKeys() extents and the first point
///        at each: one pass, shared by the rotation searches about the frame's three axes.
struct FramedPoints {
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> q;            ///< the points in the frame, in input order
  FrameExtents extents;                      ///< the same as frameExtents(points, frame)
  std::array<std::size_t, 9> low{}, high{};  ///< the first point at extents.lo[j], .hi[j]
};

/// @brief @a points in @a frame (one pass).
FramedPoints inFrame(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& frame);

/// @brief inFrame() of the concatenation of @a parts, without concatenating them.
FramedPoints inFrame(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                     const Eigen::Matrix3d& frame);

/// @brief Whether no rotation about an axis of @a frame can fit @a usable, from the extents:
///        the bound by which searchBoxes() settles a fit test before any hull. Monotone: true
///        for some extents means true for any larger ones.
bool noRotationFits(const FrameExtents& e, const Eigen::Vector3d& usable);

/// @brief The rest of searchBoxes()'s fit test about the frame's axes (firstFit, not about the
///        principal axes) once noRotationFits() is false: @a candidates are the points (or any
///        subset with the same hull, such as hullCandidates()) in the frame, and @a box their
///        frameBox().
BoxSearch firstFitAboutFrame(const FramedPoints& candidates, const Eigen::Vector3d& usable,
                             int angleSamples, const OrientedBox& box);

}  // namespace polyfab::fabrication::detail
