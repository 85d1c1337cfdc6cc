#pragma once
// A cheap superset of the vertices of a point set's convex hull, for cheaper oriented-box
// searches: a box (or a footprint) contains the points exactly when it contains these. And the
// same filter and boxes of unions of point sets (the plan's clusters of pieces) from summaries
// of each set, without concatenating them.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace polyfab::fabrication {
struct OrientedBox;
}

namespace polyfab::fabrication::detail {

/// @brief The points that are not strictly inside the hull of the extreme points along the 14
///        directions of the axes and the cube diagonals (Akl-Toussaint in 3D), in input order.
///
/// Every vertex of the convex hull is kept, and the dropped points lie inside the hull of those
/// kept, so the hull is the same. A point is dropped only when it is inside every face plane of
/// that polytope by 1e-9 of the points' extent, far above the rounding of the planes. All points
/// come back when there are fewer than 32 or the extreme points span no volume.
std::vector<Eigen::Vector3d> hullCandidates(const std::vector<Eigen::Vector3d>& points);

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

/// @brief fabrication::boxInFrame() of the concatenation of @a parts, the same box to the bit,
///        without reading every point: a run of points whose box maps inside the box found so far
///        (seeded by the parts' extreme points) by a margin above rounding is skipped.
OrientedBox boxInFrame(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                       const std::vector<const HullExtremes*>& extremes,
                       const Eigen::Matrix3d& axes);

}  // namespace polyfab::fabrication::detail
