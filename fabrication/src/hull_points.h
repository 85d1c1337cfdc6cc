#pragma once
// A cheap superset of the vertices of a point set's convex hull, for cheaper oriented-box
// searches: a box (or a footprint) contains the points exactly when it contains these.

#include <Eigen/Core>
#include <vector>

namespace polyfab::fabrication::detail {

/// @brief The points that are not strictly inside the hull of the extreme points along the 14
///        directions of the axes and the cube diagonals (Akl-Toussaint in 3D), in input order.
///
/// Every vertex of the convex hull is kept, and the dropped points lie inside the hull of those
/// kept, so the hull is the same. A point is dropped only when it is inside every face plane of
/// that polytope by 1e-9 of the points' extent, far above the rounding of the planes. All points
/// come back when there are fewer than 32 or the extreme points span no volume.
std::vector<Eigen::Vector3d> hullCandidates(const std::vector<Eigen::Vector3d>& points);

}  // namespace polyfab::fabrication::detail
