#pragma once
/// @file snap.h
/// @brief Plane snapping: the polycube's faces grouped into charts, chart planes clustered per
///        axis and mapped to integers, the polycube moved onto the integer lattice.

#include <polyfab/vdbcore/pair.h>

#include <array>
#include <string>
#include <vector>

namespace polyfab::vdbcore {

/// @brief How the polycube is put on the lattice.
struct SnapOptions {
  /// Cells along the longest side of the polycube's bounding box. 0 = not set.
  int resolution = 0;
  /// Lattice coordinate = polycube coordinate * scale (no offset). 0 = not set. Exclusive with
  /// resolution. When neither is set: for a polycube whose planes all lie on integers, the
  /// smallest whole scale giving at least 64 cells along the longest side; else the smallest
  /// power-of-two resolution >= 64 at which no solid slab collapses.
  double scale = 0;
  /// Chart planes closer than this (relative to the longest bounding-box side) are one plane.
  /// Independent of the resolution. Default 1e-3.
  double snapTolerance = 1e-3;
  /// A face whose vertices lie farther than this (relative to the longest side) from its chart's
  /// plane makes the polycube "not axis-aligned". Default 0.03.
  double alignTolerance = 0.03;
  /// Boundary triangles more than 25 degrees off every axis (slivers along polycube edges) are
  /// ignored while their total area stays below this fraction of the surface; above it the
  /// polycube is refused as not axis-aligned. Default 0.01.
  double unalignedAreaFraction = 0.01;
  /// Largest resolution accepted (absurd values are refused before any allocation).
  int maxResolution = 1 << 20;
};

/// @brief One snapped plane: an axis-aligned plane of the polycube.
struct Plane {
  int axis = 0;
  double coordinate = 0;  ///< cluster centre, polycube units
  int lattice = 0;        ///< integer lattice coordinate
  int charts = 0;         ///< charts merged into this plane
  double spread = 0;      ///< max distance of a member chart's plane from the centre (polycube units)
};

/// @brief The polycube on the integer lattice.
struct SnappedPolycube {
  /// Every vertex in lattice coordinates; boundary vertices lie exactly on their planes.
  std::vector<Eigen::Vector3d> points;
  /// Outward boundary triangles (the pair's boundary, same order).
  std::vector<std::array<int, 3>> triangles;
  /// Plane of each triangle: axis * 2^28 + index into planes[axis] (see facePlaneAxis()).
  std::vector<int> trianglePlane;
  /// Outward side of each triangle along its plane's axis (+1 or -1; 0 for a triangle in no
  /// chart): the sign of the signed area of its sheet, the charts of its plane joined across
  /// edges whichever way they face. A triangle folded over in the input polycube (facing against
  /// the triangles around it on the same plane) so faces its sheet's way, not its own.
  std::vector<int> triangleSide;
  std::size_t foldedTriangles = 0;  ///< triangles whose own facing is against their side
  double foldedArea = 0;            ///< their total area (polycube units)
  /// Sorted, distinct planes per axis.
  std::array<std::vector<Plane>, 3> planes;
  /// lattice = (polycube - offset) * scale
  double scale = 1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  int resolution = 0;          ///< cells along the longest side
  bool autoScale = false;      ///< resolution / scale were chosen automatically
  int charts = 0;
  double maxDeviation = 0;     ///< worst face-vertex distance from its chart plane (polycube units)
  int worstFace = -1;
  double maxDisplacement = 0;  ///< largest vertex move by snapping (lattice units)
  int worstVertex = -1;
  std::array<std::size_t, 3> planesBefore{};  ///< charts per axis before clustering
  std::size_t sliverTriangles = 0;     ///< triangles of charts narrower than the snap tolerance
  std::vector<std::string> warnings;   ///< e.g. steps flattened by merging same-facing planes
  std::size_t unalignedTriangles = 0;  ///< sliver triangles in no chart (see SnapOptions)
  double unalignedArea = 0;            ///< their total area (polycube units)

  Eigen::Vector3d toLattice(const Eigen::Vector3d& p) const { return (p - offset) * scale; }
  Eigen::Vector3d toPolycube(const Eigen::Vector3d& l) const { return l / scale + offset; }
};

inline int facePlaneAxis(int code) { return code >> 28; }
inline int facePlaneIndex(int code) { return code & ((1 << 28) - 1); }

/// @brief Snap the pair's polycube onto the integer lattice.
/// @throw InputError for a face not axis-aligned beyond the tolerance (naming the worst face and
///        its deviation), two planes on one integer (naming them and the smallest resolution that
///        keeps them apart), a bad resolution or scale.
SnappedPolycube snapPolycube(const MeshPair& pair, const SnapOptions& options = {});

}  // namespace polyfab::vdbcore
