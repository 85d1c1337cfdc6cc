#pragma once
/// @file locate.h
/// @brief Point location on the polycube: closest triangle of a surface, containing tetrahedron of
///        a volume. Both are backed by an Embree BVH (private to the module) and answer batches of
///        queries in parallel; results are written by index, so they do not depend on the thread
///        count.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace polyfab::mapping {

/// @brief Closest point of a triangle surface.
struct SurfaceHit {
  int triangle = -1;                                      ///< -1 when nothing was found
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  ///< weights of the triangle's vertices
  double distance = 0;                                    ///< from the query point
};

/// @brief Closest point on a triangle, in double precision (Ericson's region test).
/// @return barycentric weights of @a a, @a b, @a c of the closest point.
Eigen::Vector3d closestPointBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// @brief Closest-point queries on a triangle surface (an Embree scene of its triangles queried
///        with rtcPointQuery and a closest-point callback; distances in double precision).
class SurfaceLocator {
 public:
  /// @param points vertex positions; @param triangles vertex ids. Both are copied.
  /// @throw GeometryError when Embree fails.
  SurfaceLocator(const std::vector<Eigen::Vector3d>& points,
                 const std::vector<std::array<int, 3>>& triangles);
  ~SurfaceLocator();
  SurfaceLocator(const SurfaceLocator&) = delete;
  SurfaceLocator& operator=(const SurfaceLocator&) = delete;

  /// @brief Closest triangle of one point. The search starts at @a radius and grows until a
  ///        triangle is found; ties go to the smaller triangle id.
  SurfaceHit locate(const Eigen::Vector3d& point, double radius = 1e-2) const;
  /// @brief Closest triangles of many points, in parallel.
  std::vector<SurfaceHit> locate(const std::vector<Eigen::Vector3d>& points,
                                 double radius = 1e-2) const;

  struct Impl;  ///< opaque (Embree scene and a copy of the mesh)

 private:
  std::unique_ptr<Impl> mImpl;
};

/// @brief A point located in a tetrahedral mesh.
struct TetHit {
  int tet = -1;                                           ///< -1 when nothing was found
  Eigen::Vector4d barycentric = Eigen::Vector4d::Zero();  ///< weights of the tet's 4 vertices
  bool contained = false;  ///< false: no tet contains the point, @c tet is the nearest one and
                           ///< the weights are those of its closest point (all in [0,1])
  double distance = 0;     ///< 0 when contained
};

/// @brief Barycentric weights of @a p in the tetrahedron (a,b,c,d), any orientation.
/// @return false when the tetrahedron is degenerate (relative volume below 1e-14).
bool tetBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c, const Eigen::Vector3d& d, Eigen::Vector4d& weights);

/// @brief Point location in a tetrahedral mesh (Embree user geometry, one primitive per tet).
///        Inverted and degenerate tets are allowed: a point no tet contains gets the nearest tet.
class VolumeLocator {
 public:
  /// @throw GeometryError when Embree fails.
  VolumeLocator(const std::vector<Eigen::Vector3d>& points,
                const std::vector<std::array<int, 4>>& tets);
  ~VolumeLocator();
  VolumeLocator(const VolumeLocator&) = delete;
  VolumeLocator& operator=(const VolumeLocator&) = delete;

  /// @brief Containing tet of one point (barycentric tolerance @a tolerance), else the nearest.
  TetHit locate(const Eigen::Vector3d& point, double tolerance = 1e-9) const;
  /// @brief Many points in parallel.
  std::vector<TetHit> locate(const std::vector<Eigen::Vector3d>& points,
                             double tolerance = 1e-9) const;

  struct Impl;  ///< opaque (Embree scene and a copy of the mesh)

 private:
  std::unique_ptr<Impl> mImpl;
};

}  // namespace polyfab::mapping
