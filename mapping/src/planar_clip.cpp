// Clipping by lattice planes with shared cut points (planar_clip.h).
#include "planar_clip.h"

#include <polyfab/io/error.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>

namespace polyfab::mapping::detail {

namespace {

constexpr std::size_t kBlock = 4096;  // triangles per parallel block (fixed: determinism)

std::uint64_t edgeKey(int a, int b) {
  const auto lo = std::uint64_t(std::min(a, b)), hi = std::uint64_t(std::max(a, b));
  return lo << 32 | hi;
}

// Point on the segment from a to b where coordinate axis equals c; the axis coordinate is c.
Eigen::Vector3d crossing(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int axis, double c) {
  const double den = b[axis] - a[axis];
  double t = den != 0 ? (c - a[axis]) / den : 0.5;
  t = std::clamp(t, 0.0, 1.0);
  Eigen::Vector3d p = a + t * (b - a);
  p[axis] = c;
  return p;
}

// Planes of one axis strictly between lo and hi: index range [first, last).
std::pair<int, int> planesBetween(const std::vector<int>& planes, double lo, double hi) {
  const int first = int(
      std::upper_bound(planes.begin(), planes.end(), lo, [](double x, int p) { return x < p; }) -
      planes.begin());
  const int last = int(
      std::lower_bound(planes.begin(), planes.end(), hi, [](int p, double x) { return p < x; }) -
      planes.begin());
  return {first, std::max(first, last)};
}

// The input's undirected edges with every plane crossing on them.
struct EdgeTable {
  std::vector<std::uint64_t> keys;  // sorted
  std::vector<std::size_t> start;   // crossings of edge e: [start[e], start[e+1])
  std::vector<std::int8_t> axis;
  std::vector<int> plane;
  int firstPoint = 0;  // crossing i is point firstPoint + i

  int find(std::uint64_t key) const {
    return int(std::lower_bound(keys.begin(), keys.end(), key) - keys.begin());
  }
  int point(int edge, int a, int p) const {
    for (std::size_t i = start[edge]; i < start[edge + 1]; ++i)
      if (axis[i] == a && plane[i] == p) return firstPoint + int(i);
    return -1;
  }
};

EdgeTable buildEdges(std::vector<Eigen::Vector3d>& points,
                     const std::vector<std::array<int, 3>>& triangles,
                     const std::array<std::vector<int>, 3>& planes) {
  EdgeTable table;
  table.keys.reserve(3 * triangles.size());
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) table.keys.push_back(edgeKey(t[k], t[(k + 1) % 3]));
  std::sort(table.keys.begin(), table.keys.end());
  table.keys.erase(std::unique(table.keys.begin(), table.keys.end()), table.keys.end());
  const std::size_t n = table.keys.size();
  std::vector<std::size_t> count(n + 1, 0);
  auto ends = [&](std::size_t e) {
    return std::pair<int, int>(int(table.keys[e] >> 32), int(table.keys[e] & 0xffffffffu));
  };
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t e) {
    const auto [a, b] = ends(e);
    for (int ax = 0; ax < 3; ++ax) {
      const auto [first, last] = planesBetween(planes[ax], std::min(points[a][ax], points[b][ax]),
                                               std::max(points[a][ax], points[b][ax]));
      count[e + 1] += std::size_t(last - first);
    }
  });
  table.start.assign(n + 1, 0);
  for (std::size_t e = 0; e < n; ++e) table.start[e + 1] = table.start[e] + count[e + 1];
  const std::size_t total = table.start[n];
  table.axis.resize(total);
  table.plane.resize(total);
  table.firstPoint = int(points.size());
  points.resize(points.size() + total);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t e) {
    const auto [a, b] = ends(e);
    std::size_t i = table.start[e];
    for (int ax = 0; ax < 3; ++ax) {
      const auto [first, last] = planesBetween(planes[ax], std::min(points[a][ax], points[b][ax]),
                                               std::max(points[a][ax], points[b][ax]));
      for (int p = first; p < last; ++p, ++i) {
        table.axis[i] = std::int8_t(ax);
        table.plane[i] = p;
        points[table.firstPoint + i] = crossing(points[a], points[b], ax, planes[ax][p]);
      }
    }
  });
  return table;
}

// An edge of a polygon being clipped: the segment it is part of (an input edge, or a cut line),
// and the cut plane it lies on.
struct Edge {
  int supA = 0, supB = 0;  // support end points (point refs), supA < supB for cut lines
  int inputEdge = -1;      // index in the edge table, or -1 for a cut line
  std::int8_t axis = -1;   // cut plane axis (-1: part of an input edge)
  int plane = -1;
};

struct Polygon {
  std::vector<int> v;
  std::vector<Edge> e;
};

// Clipping of one block of triangles; new points are local refs -(1 + i).
class BlockClipper {
 public:
  BlockClipper(const std::vector<Eigen::Vector3d>& points, const EdgeTable& edges,
               const std::array<std::vector<int>, 3>& planes)
      : mPoints(points), mEdges(edges), mPlanes(planes) {}

  std::vector<Eigen::Vector3d> local;
  // Fragments, flattened as in ClipResult (vertices as point refs).
  std::vector<std::size_t> fragmentStart{0};
  std::vector<int> fragmentVertices;
  std::vector<std::int8_t> fragmentAxis;
  std::vector<int> fragmentPlane;
  std::vector<int> fragmentTriangle;
  std::size_t clipped = 0;

  void clipTriangle(const std::array<int, 3>& t, int index);

 private:
  const Eigen::Vector3d& at(int ref) const { return ref >= 0 ? mPoints[ref] : local[-ref - 1]; }
  int crossingPoint(const Edge& e, int axis, int plane);
  void split(const Polygon& poly, int axis, int plane, Polygon& below, Polygon& above);

  const std::vector<Eigen::Vector3d>& mPoints;
  const EdgeTable& mEdges;
  const std::array<std::vector<int>, 3>& mPlanes;
  struct Cached {
    int a, b, axis, plane, ref;
  };
  std::vector<Cached> mCache;  // cut-line crossings of the current triangle
};

int BlockClipper::crossingPoint(const Edge& e, int axis, int plane) {
  if (e.inputEdge >= 0) {
    const int ref = mEdges.point(e.inputEdge, axis, plane);
    if (ref < 0) throw GeometryError("internal: an input edge crosses a plane it does not span");
    return ref;
  }
  for (const Cached& c : mCache)
    if (c.a == e.supA && c.b == e.supB && c.axis == axis && c.plane == plane) return c.ref;
  local.push_back(crossing(at(e.supA), at(e.supB), axis, mPlanes[axis][plane]));
  const int ref = -int(local.size());
  mCache.push_back({e.supA, e.supB, axis, plane, ref});
  return ref;
}

// Sutherland-Hodgman on both sides at once, with exact signs; a vertex on the plane goes to
// both sides. The new edge along the plane is a cut line of both halves.
void BlockClipper::split(const Polygon& poly, int axis, int plane, Polygon& below, Polygon& above) {
  const double c = mPlanes[axis][plane];
  const std::size_t n = poly.v.size();
  std::vector<int> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = at(poly.v[i])[axis] - c;
    s[i] = (d > 0) - (d < 0);
  }
  below = {};
  above = {};
  const Edge cut{0, 0, -1, std::int8_t(axis), plane};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    for (int side : {-1, 1}) {
      Polygon& out = side < 0 ? below : above;
      if (s[i] == side) {
        out.v.push_back(poly.v[i]);
        out.e.push_back(poly.e[i]);
      } else if (s[i] == 0) {
        out.v.push_back(poly.v[i]);
        out.e.push_back(s[j] == side || s[j] == 0 ? poly.e[i] : cut);
      }
      if (s[i] * s[j] < 0) {
        out.v.push_back(crossingPoint(poly.e[i], axis, plane));
        out.e.push_back(s[i] == side ? cut : poly.e[i]);
      }
    }
  }
  for (Polygon* p : {&below, &above})
    for (std::size_t k = 0; k < p->v.size(); ++k)
      if (p->e[k].axis == axis && p->e[k].plane == plane && p->e[k].inputEdge < 0 &&
          p->e[k].supA == 0 && p->e[k].supB == 0) {
        const int a = p->v[k], b = p->v[(k + 1) % p->v.size()];
        p->e[k].supA = std::min(a, b);
        p->e[k].supB = std::max(a, b);
      }
}

void BlockClipper::clipTriangle(const std::array<int, 3>& t, int index) {
  // Most triangles of a fine mesh cross no plane: one fragment, the triangle itself.
  bool uncut = true;
  for (int axis = 0; axis < 3 && uncut; ++axis) {
    const double a = mPoints[t[0]][axis], b = mPoints[t[1]][axis], c = mPoints[t[2]][axis];
    const auto [first, last] =
        planesBetween(mPlanes[axis], std::min({a, b, c}), std::max({a, b, c}));
    uncut = first == last;
  }
  if (uncut) {
    for (int v : t) {
      fragmentVertices.push_back(v);
      fragmentAxis.push_back(-1);
      fragmentPlane.push_back(-1);
    }
    fragmentStart.push_back(fragmentVertices.size());
    fragmentTriangle.push_back(index);
    return;
  }
  mCache.clear();
  Polygon tri;
  for (int k = 0; k < 3; ++k) {
    tri.v.push_back(t[k]);
    const int a = t[k], b = t[(k + 1) % 3];
    tri.e.push_back({std::min(a, b), std::max(a, b), mEdges.find(edgeKey(a, b)), -1, -1});
  }
  std::vector<Polygon> current{tri}, next;
  bool crossed = false;
  for (int axis = 0; axis < 3; ++axis) {
    next.clear();
    for (Polygon& poly : current) {
      double lo = at(poly.v[0])[axis], hi = lo;
      for (int v : poly.v) lo = std::min(lo, at(v)[axis]), hi = std::max(hi, at(v)[axis]);
      const auto [first, last] = planesBetween(mPlanes[axis], lo, hi);
      Polygon rest = std::move(poly), below, above;
      for (int p = first; p < last; ++p) {
        split(rest, axis, p, below, above);
        if (below.v.size() >= 3 && above.v.size() >= 3) crossed = true;
        if (below.v.size() >= 3) next.push_back(std::move(below));
        rest = std::move(above);
        if (rest.v.size() < 3) break;
      }
      if (rest.v.size() >= 3) next.push_back(std::move(rest));
    }
    std::swap(current, next);
  }
  clipped += crossed;
  for (const Polygon& p : current) {
    for (std::size_t k = 0; k < p.v.size(); ++k) {
      fragmentVertices.push_back(p.v[k]);
      fragmentAxis.push_back(p.e[k].axis);
      fragmentPlane.push_back(p.e[k].plane);
    }
    fragmentStart.push_back(fragmentVertices.size());
    fragmentTriangle.push_back(index);
  }
}

}  // namespace

ClipResult clipByPlanes(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<std::array<int, 3>>& triangles,
                        const std::array<std::vector<int>, 3>& planes) {
  ClipResult result;
  result.points = points;
  const EdgeTable edges = buildEdges(result.points, triangles, planes);
  result.edgePoints = result.points.size() - points.size();

  const std::size_t blocks = (triangles.size() + kBlock - 1) / kBlock;
  std::vector<std::unique_ptr<BlockClipper>> clippers(blocks);
  tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
    clippers[b] = std::make_unique<BlockClipper>(result.points, edges, planes);
    const std::size_t end = std::min(triangles.size(), (b + 1) * kBlock);
    for (std::size_t t = b * kBlock; t < end; ++t) clippers[b]->clipTriangle(triangles[t], int(t));
  });

  // Concatenate in block order: local points get global ids after all earlier blocks' points.
  result.start.push_back(0);
  for (auto& clipper : clippers) {
    const int base = int(result.points.size());
    result.points.insert(result.points.end(), clipper->local.begin(), clipper->local.end());
    auto global = [base](int ref) { return ref >= 0 ? ref : base + (-ref - 1); };
    const std::size_t offset = result.vertices.size();
    for (int ref : clipper->fragmentVertices) result.vertices.push_back(global(ref));
    result.cutAxis.insert(result.cutAxis.end(), clipper->fragmentAxis.begin(),
                          clipper->fragmentAxis.end());
    result.cutPlane.insert(result.cutPlane.end(), clipper->fragmentPlane.begin(),
                           clipper->fragmentPlane.end());
    for (std::size_t f = 1; f < clipper->fragmentStart.size(); ++f)
      result.start.push_back(offset + clipper->fragmentStart[f]);
    result.triangle.insert(result.triangle.end(), clipper->fragmentTriangle.begin(),
                           clipper->fragmentTriangle.end());
    result.clippedTriangles += clipper->clipped;
    clipper.reset();
  }
  return result;
}

}  // namespace polyfab::mapping::detail
