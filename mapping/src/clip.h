#pragma once
/// @file clip.h
/// @brief Clip triangle surfaces and tetrahedra sections by axis-aligned planes into conforming
///        convex fragments over one shared vertex pool.
///
/// API (private to the mapping module; also used for bare meshes, issue 13):
///
///   ClipResult r = clipTriangles(points, triangles, planes);   // a surface, in one call
///   // r.vertices[i], i < points.size(): the input vertices, unchanged
///   // r.vertices[i], i >= points.size(): new vertices, each a convex combination (source ids,
///   //   weights) of the input vertices of one edge, triangle or tet
///   // r.fragments: per input triangle in input order, convex polygons (input orientation),
///   //   each lying in one slab per axis (ClipFragment::slab)
///   // map a vertex to another space: mapVertex(vertex, otherPoints)
///   // triangulate a fragment: fanFragment()
///
///   PlaneClipper c(points, planes);          // surface and volume sharing their crossings:
///   c.clipTriangle(t, tri, out);             // the skin
///   c.sectionTet(t, tet, out);               // tet ∩ each plane (triangle or quad), clipped
///
/// Rules. A new vertex is named by its support, (simplex, planes): the input edge, triangle or
/// tet (sorted vertex ids) it lies in and the planes it lies on (as many as the simplex has
/// dimensions). It is computed once per name, from the simplex's own input vertices, and its
/// coordinates on its planes are set to exactly the planes' values; so both triangles of an
/// edge, a tet's face and the boundary triangle it is, and every section through them share it
/// bit for bit, and there is no T-junction. A vertex is classified against a plane exactly: 0
/// when it lies on that plane by name; a vertex of an edge by its parameter along the edge
/// against the plane's (in rational arithmetic when they are close, so two planes crossing an
/// edge a rounding apart are two vertices in their true order, and one only when they cross it
/// at exactly one point); a face or tet vertex by the sign of its stored coordinate, or, within
/// rounding of the plane, of its exact coordinate (rational arithmetic from its simplex and
/// planes). A vertex on a plane is on it and never duplicated. Planes are applied per axis (x,
/// y, z), in increasing order, and a fragment's slab per axis follows from those signs too.
/// A polygon whose vertex signs are not those of a convex polygon keeps its crossings, so it
/// still conforms, but is not split (ClipResult::unsplit). Vertices are made serially, so the
/// numbering does not depend on threads (clipSurface() only tests and places the triangles no
/// plane reaches in parallel).

#include <gmpxx.h>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace polyfab::mapping::detail {

/// A vertex of the clipped surface.
struct ClipVertex {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< in input coordinates
  std::array<int, 4> source{{-1, -1, -1, -1}};      ///< input vertex ids, sorted (-1 = unused)
  std::array<double, 4> weight{{0, 0, 0, 0}};       ///< barycentric weights (sum 1)
  std::array<int, 3> planes{{-1, -1, -1}};          ///< planes by name: axis << 28 | index
};

/// A convex piece of one input triangle (or tet section) between consecutive planes.
struct ClipFragment {
  int element = -1;  ///< input triangle or tet
  /// Per axis: the fragment lies in [planes[slab-1], planes[slab]] (a fragment flat on plane j
  /// has slab j), decided by the exact signs of its vertices (not their rounded coordinates).
  std::array<int, 3> slab{{0, 0, 0}};
  int sectionAxis = -1, sectionPlane = -1;  ///< tet sections: the plane cut
  bool faceInPlane = false;  ///< a tet face lying on the section plane (emitted by the tet below)
  std::array<int, 3> face{{-1, -1, -1}};  ///< that face (sorted ids)
  std::vector<int> polygon;               ///< ids into the vertices; sections face +axis
};

struct ClipStats {
  std::size_t cutElements = 0;   ///< input elements split into more than one fragment
  std::size_t unsplit = 0;       ///< polygons kept whole (see file comment)
  std::size_t singular = 0;      ///< crossings of degenerate simplices (placed at their centroid)
  std::size_t invertedTets = 0;  ///< sectioned tets of non-positive volume
};

struct ClipResult : ClipStats {
  std::vector<ClipVertex> vertices;
  std::vector<ClipFragment> fragments;
};

/// @brief The shared vertex pool and the clipping of triangles and tet sections.
class PlaneClipper {
 public:
  /// @param planes per axis, sorted ascending, distinct
  PlaneClipper(const std::vector<Eigen::Vector3d>& points,
               const std::array<std::vector<double>, 3>& planes);

  /// Fragments of triangle @a t (input orientation) appended to @a out.
  void clipTriangle(int element, const std::array<int, 3>& t, std::vector<ClipFragment>& out);
  /// clipTriangle() for every triangle t of @a triangles (element t), in order: the same
  /// fragments and vertices; the triangles no plane reaches are found and placed in parallel.
  void clipSurface(const std::vector<std::array<int, 3>>& triangles,
                   std::vector<ClipFragment>& out);
  /// Every section of tet @a t by a plane strictly through it, oriented towards +axis for a
  /// positive tet (combinatorially, so inverted tets give the opposite orientation), clipped by
  /// the planes of the other axes, appended to @a out. A face of the tet lying on a plane is
  /// emitted (faceInPlane) by the tet on its low side only.
  void sectionTet(int element, const std::array<int, 4>& t, std::vector<ClipFragment>& out);

  const std::vector<ClipVertex>& vertices() const { return mVertices; }
  const ClipStats& stats() const { return mStats; }
  /// Move the pool out (the clipper is empty afterwards).
  std::vector<ClipVertex> takeVertices() { return std::move(mVertices); }

 private:
  struct Support {
    std::array<int, 4> ids{{-1, -1, -1, -1}};
    int n = 0;
    std::array<int, 3> planes{{-1, -1, -1}};
    int m = 0;
  };
  struct Polygon {
    std::vector<int> v;
    std::vector<Support> edge;           ///< edge i: v[i] -> v[i+1]
    std::array<int, 3> slab{{0, 0, 0}};  ///< per clipped axis, by the exact signs
  };
  struct KeyHash {
    std::size_t operator()(const std::array<int, 7>& k) const;
  };

  /// Whether a plane is within reach of triangle @a t on some axis (the test clipPolygon()
  /// starts with); if not, the triangle is its own fragment, in @a slab.
  bool reachedByPlane(const std::array<int, 3>& t, std::array<int, 3>& slab) const;
  int sign(int v, int axis, int plane) const;
  double edgeParameter(int a, int b, int axis, int plane) const;
  mpq_class exactEdgeParameter(int a, int b, int code) const;
  bool solve(const Support& s, const std::array<int, 3>& planes, Eigen::Vector3d& lambda) const;
  Eigen::Vector3d pointOf(const Support& s, const Eigen::Vector3d& lambda) const;
  bool exactCoordinate(const int* ids, int n, const int* codes, int axis, mpq_class& out) const;
  int exactSign(const ClipVertex& x, int axis, double c) const;
  bool onPlaneExactly(const Support& s, const std::array<int, 3>& planes, int axis,
                      double value) const;
  int crossing(const Support& s, int axis, int plane);
  void clipPolygon(Polygon poly, const Support& inside, ClipFragment proto, int firstAxis,
                   std::vector<ClipFragment>& out);
  bool split(Polygon& poly, const Support& inside, int axis, int j, Polygon& low, Polygon& high);

  const std::vector<Eigen::Vector3d>& mPoints;
  const std::array<std::vector<double>, 3>& mPlanes;
  std::vector<ClipVertex> mVertices;
  std::unordered_map<std::array<int, 7>, int, KeyHash> mNamed;
  ClipStats mStats;
};

/// @brief Clip every triangle by the planes x[a] = planes[a][j] (sorted ascending, distinct).
ClipResult clipTriangles(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<std::array<int, 3>>& triangles,
                         const std::array<std::vector<double>, 3>& planes);

/// @brief The vertex in another space in which input vertex i sits at @a space[i].
Eigen::Vector3d mapVertex(const ClipVertex& vertex, const std::vector<Eigen::Vector3d>& space);

/// @brief Triangulate a convex fragment into @a out: a fan from the first vertex whose fan has
///        no exactly collinear triangle (else from the first vertex).
void fanFragment(const std::vector<int>& polygon, const std::vector<ClipVertex>& vertices,
                 std::vector<std::array<int, 3>>& out);

}  // namespace polyfab::mapping::detail
