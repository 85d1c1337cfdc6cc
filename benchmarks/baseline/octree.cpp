// Octree point location over triangles: the paper's way of finding, for a hexmesh surface vertex,
// the polycube triangle it lies in and its barycentric coordinates.
#include <algorithm>
#include <limits>
#include <queue>

#include <polyfab/mapping/locate.h>

#include "baseline.h"

namespace polyfab::baseline {

using Vec3 = Eigen::Vector3d;

Octree::Octree(std::vector<Vec3> points, std::vector<std::array<int, 3>> triangles,
               int maxLeafTriangles, int maxDepth)
    : mPoints(std::move(points)),
      mTriangles(std::move(triangles)),
      mMaxLeaf(maxLeafTriangles),
      mMaxDepth(maxDepth) {
  Node root;
  root.lo = Vec3::Constant(std::numeric_limits<double>::max());
  root.hi = -root.lo;
  mTriangleBoxes.reserve(mTriangles.size());
  for (const auto& t : mTriangles) {
    Vec3 lo = mPoints[t[0]].cwiseMin(mPoints[t[1]]).cwiseMin(mPoints[t[2]]);
    Vec3 hi = mPoints[t[0]].cwiseMax(mPoints[t[1]]).cwiseMax(mPoints[t[2]]);
    mTriangleBoxes.push_back({lo, hi});
    root.lo = root.lo.cwiseMin(lo);
    root.hi = root.hi.cwiseMax(hi);
  }
  // A cube around the bounding box, so that children stay cubes.
  const Vec3 centre = 0.5 * (root.lo + root.hi);
  const double half = 0.5 * (root.hi - root.lo).maxCoeff() * (1 + 1e-9) + 1e-12;
  root.lo = centre - Vec3::Constant(half);
  root.hi = centre + Vec3::Constant(half);
  mNodes.push_back(root);
  std::vector<int> all(mTriangles.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = int(t);
  if (!mTriangles.empty()) build(0, std::move(all), 0);
}

void Octree::build(int node, std::vector<int> triangles, int depth) {
  if (int(triangles.size()) <= mMaxLeaf || depth >= mMaxDepth) {
    mNodes[node].begin = int(mLeafTriangles.size());
    mLeafTriangles.insert(mLeafTriangles.end(), triangles.begin(), triangles.end());
    mNodes[node].end = int(mLeafTriangles.size());
    return;
  }
  const Vec3 lo = mNodes[node].lo, hi = mNodes[node].hi, mid = 0.5 * (lo + hi);
  const int first = int(mNodes.size());
  mNodes[node].firstChild = first;
  std::array<std::vector<int>, 8> parts;
  for (int c = 0; c < 8; ++c) {
    Node child;
    for (int a = 0; a < 3; ++a) {
      const bool high = c >> a & 1;
      child.lo[a] = high ? mid[a] : lo[a];
      child.hi[a] = high ? hi[a] : mid[a];
    }
    mNodes.push_back(child);
  }
  // A triangle goes into every child its bounding box overlaps.
  for (int t : triangles) {
    const auto& [tlo, thi] = mTriangleBoxes[std::size_t(t)];
    for (int c = 0; c < 8; ++c) {
      const Node& child = mNodes[std::size_t(first + c)];
      if ((tlo.array() <= child.hi.array()).all() && (thi.array() >= child.lo.array()).all())
        parts[std::size_t(c)].push_back(t);
    }
  }
  triangles.clear();
  triangles.shrink_to_fit();
  for (int c = 0; c < 8; ++c) build(first + c, std::move(parts[std::size_t(c)]), depth + 1);
}

double Octree::triangleDistance2(int t, const Vec3& p, Vec3* bary) const {
  const auto& tri = mTriangles[std::size_t(t)];
  const Vec3 &a = mPoints[tri[0]], &b = mPoints[tri[1]], &c = mPoints[tri[2]];
  // The closest point on a triangle is the engine's own routine: the baseline differs in the
  // search structure (an octree), not in the geometry.
  *bary = mapping::closestPointBarycentric(p, a, b, c);
  return (p - ((*bary)[0] * a + (*bary)[1] * b + (*bary)[2] * c)).squaredNorm();
}

Location Octree::locate(const Vec3& p) const {
  Location best;
  double best2 = std::numeric_limits<double>::infinity();
  if (mTriangles.empty()) return best;
  auto boxDistance2 = [&](const Node& n) {
    return (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0).squaredNorm();
  };
  // Best-first: nodes by their distance to p; stop when the nearest node is farther than the
  // best triangle found.
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  open.push({boxDistance2(mNodes[0]), 0});
  while (!open.empty()) {
    const auto [d2, index] = open.top();
    open.pop();
    if (d2 > best2) break;
    const Node& n = mNodes[std::size_t(index)];
    if (n.firstChild < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const int t = mLeafTriangles[std::size_t(i)];
        Vec3 bary;
        const double t2 = triangleDistance2(t, p, &bary);
        if (t2 < best2 || (t2 == best2 && t < best.triangle)) {
          best2 = t2;
          best.triangle = t;
          best.barycentric = bary;
        }
      }
      continue;
    }
    for (int c = 0; c < 8; ++c) {
      const Node& child = mNodes[std::size_t(n.firstChild + c)];
      const double c2 = boxDistance2(child);
      if (c2 <= best2) open.push({c2, n.firstChild + c});
    }
  }
  best.distance = std::sqrt(best2);
  return best;
}

Location Octree::locateBruteForce(const Vec3& p) const {
  Location best;
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mTriangles.size(); ++t) {
    Vec3 bary;
    const double t2 = triangleDistance2(int(t), p, &bary);
    if (t2 < best2) {
      best2 = t2;
      best.triangle = int(t);
      best.barycentric = bary;
    }
  }
  best.distance = std::sqrt(best2);
  return best;
}

std::size_t Octree::memoryBytes() const {
  return mNodes.capacity() * sizeof(Node) + mLeafTriangles.capacity() * sizeof(int) +
         mTriangleBoxes.capacity() * sizeof(mTriangleBoxes[0]) + mPoints.capacity() * sizeof(Vec3) +
         mTriangles.capacity() * sizeof(mTriangles[0]);
}

}  // namespace polyfab::baseline
