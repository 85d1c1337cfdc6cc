#pragma once
/// @file fit.h
/// @brief Oriented bounding boxes of point sets and the test whether one fits the printer.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace polyfab::fabrication {

/// @brief A box with orthonormal, right-handed axes: the points p with lo <= axes^T p <= hi.
struct OrientedBox {
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns are the box axes
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d size() const { return hi - lo; }
  double volume() const { return size().prod(); }
};

/// @brief The box of @a points in the frame @a axes (orthonormal columns).
OrientedBox boxInFrame(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes);

/// @brief Convex hull of 2D points, counter-clockwise, without collinear points (Andrew's monotone
///        chain). Fewer than 3 distinct points come back as they are, deduplicated.
std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points);

/// @brief Whether a box of @a size fits @a usable in one of the 6 axis permutations.
/// @param permutation when not null and the box fits: printer axis i receives box axis
///        permutation[i] (the first fitting permutation in lexicographic order)
bool fitsIn(const Eigen::Vector3d& size, const Eigen::Vector3d& usable,
            std::array<int, 3>* permutation = nullptr);

/// @brief Options of searchBoxes().
struct BoxSearchOptions {
  int angleSamples = 90;  ///< extra rotations about each axis, evenly over 90 degrees
  /// A fit test, not the least fitting box: stop at the first fitting candidate, and skip the
  /// rotations about an axis when a bound shows that none of them can fit. @c smallest (and
  /// @c fitting when nothing fits) then cover only the candidates tried.
  bool firstFit = false;
  /// Also the box in the principal axes of the points and the rotations about them (not only
  /// the given frame's).
  bool aboutPrincipalAxes = true;
};

/// @brief What searchBoxes() found.
struct BoxSearch {
  OrientedBox smallest;  ///< least volume over every candidate
  bool fits = false;     ///< some candidate fits the usable volume
  OrientedBox fitting;   ///< least-volume fitting candidate (== smallest when none fits)
  std::array<int, 3> permutation{0, 1, 2};  ///< of @c fitting into the printer (see fitsIn())
};

/// @brief Search oriented boxes of @a points.
///
/// Candidates, in this order: the box in @a frame (its 24 rotations have one box, tried in every
/// permutation by fitsIn()); about each axis of @a frame, the rectangles of the points' 2D hull
/// aligned with every hull edge (rotating calipers: the minimum-area rectangle has a side on the
/// hull) and at @c angleSamples even angles; with @c aboutPrincipalAxes, the box in the
/// principal axes of the points and the same rotations about those axes. Only the points' hull
/// matters: points surely inside it are dropped first (an Akl-Toussaint filter), so a union of
/// pieces costs its hull, not its size.
/// @param usable the printer box less clearance (see usableVolume())
BoxSearch searchBoxes(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& frame,
                      const Eigen::Vector3d& usable, const BoxSearchOptions& options = {});

}  // namespace polyfab::fabrication
