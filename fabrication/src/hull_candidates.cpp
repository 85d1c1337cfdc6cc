#include <polyfab/detail/rows.h>
#include <polyfab/fabrication/fit.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "hull_points.h"

namespace polyfab::fabrication::detail {

namespace {

struct Plane {
  Eigen::Vector3d normal;  // unit, outward
  double offset = 0;       // normal . p <= offset inside
};

// Supporting planes through every non-degenerate triple of @a corners (every face of their hull
// has three corners, so the planes' half-spaces meet exactly in the hull).
std::vector<Plane> supportingPlanes(const std::vector<Eigen::Vector3d>& corners, double eps,
                                    double extent) {
  std::vector<Plane> planes;
  const std::size_t m = corners.size();
  // Whether some corner is above the plane n . p = d by more than @a margin, and some below.
  const auto sides = [&](const Eigen::Vector3d& n, double d, double margin) {
    bool above = false, below = false;
    for (std::size_t c = 0; c < m && !(above && below); ++c) {
      const double s = n.dot(corners[c]) - d;
      above = above || s > margin;
      below = below || s < -margin;
    }
    return std::pair<bool, bool>(above, below);
  };
  const std::pair<bool, bool> kBoth(true, true);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (std::size_t k = j + 1; k < m; ++k) {
        Eigen::Vector3d n = (corners[j] - corners[i]).cross(corners[k] - corners[i]);
        const double squared = n.squaredNorm();
        if (!(squared > 1e-24 * extent * extent * extent * extent)) continue;
        // Most triples have corners clearly on both sides: seen on the unit-less normal, with a
        // margin far above the rounding of that test, before the exact test below.
        if (sides(n, n.dot(corners[i]), 2 * eps * std::sqrt(squared)) == kBoth) continue;
        const double length = n.norm();
        if (!(length > 1e-12 * extent * extent)) continue;
        n /= length;
        const double d = n.dot(corners[i]);
        const auto [above, below] = sides(n, d, eps);
        if (above && below) continue;
        const Plane plane = above ? Plane{-n, -d} : Plane{n, d};
        // Coplanar corners give one plane many times: keep it once.
        const bool known = std::any_of(planes.begin(), planes.end(), [&](const Plane& q) {
          return (q.normal - plane.normal).lpNorm<Eigen::Infinity>() < 1e-9 &&
                 std::abs(q.offset - plane.offset) < eps;
        });
        if (!known) planes.push_back(plane);
      }
  return planes;
}

}  // namespace

namespace {

const std::array<Eigen::Vector3d, 7> kDirections = {
    Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),  Eigen::Vector3d(0, 0, 1),
    Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, -1), Eigen::Vector3d(1, -1, 1),
    Eigen::Vector3d(-1, 1, 1)};

// The parts' extremes merged as one pass over their concatenation would find them (first on
// ties: a later part replaces an extreme only when strictly beyond it), and the corners, the
// extreme points in concatenation order.
struct Merged {
  HullExtremes extremes;
  std::vector<Eigen::Vector3d> corners;
};

Merged mergeExtremes(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                     const std::vector<const HullExtremes*>& extremes) {
  Merged m;
  HullExtremes& e = m.extremes;
  std::array<const Eigen::Vector3d*, 14> at{};  // the point of each extreme
  std::size_t offset = 0;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const HullExtremes& x = *extremes[k];
    const std::vector<Eigen::Vector3d>& points = *parts[k];
    for (int j = 0; j < 7 && x.size > 0; ++j) {
      if (e.size == 0 || x.lowest[j] < e.lowest[j]) {
        e.lowest[j] = x.lowest[j];
        e.low[j] = offset + x.low[j];
        at[j] = &points[x.low[j]];
      }
      if (e.size == 0 || x.highest[j] > e.highest[j]) {
        e.highest[j] = x.highest[j];
        e.high[j] = offset + x.high[j];
        at[7 + j] = &points[x.high[j]];
      }
    }
    e.size += x.size;
    offset += points.size();
  }
  std::vector<std::pair<std::size_t, const Eigen::Vector3d*>> extreme;
  for (int j = 0; j < 7 && e.size > 0; ++j) {
    extreme.emplace_back(e.low[j], at[j]);
    extreme.emplace_back(e.high[j], at[7 + j]);
  }
  std::sort(extreme.begin(), extreme.end());
  extreme.erase(std::unique(extreme.begin(), extreme.end()), extreme.end());
  for (const auto& [index, point] : extreme) m.corners.push_back(*point);
  return m;
}

// The plane tests "normal . p < offset - eps" that a box of points passes whatever its points:
// those whose bound over the box is below the offset by a margin far above the rounding of a dot
// product of points within @a scale of the origin.
class PlaneBounds {
 public:
  PlaneBounds(const std::vector<Plane>& planes, double eps, double scale) {
    for (const Plane& h : planes) {
      mPlanes.push_back({h.normal, h.offset - eps - 1e-12 * scale});
      mSpread.push_back(h.normal.cwiseAbs());
    }
  }
  // The planes of @a among that the box [lo, hi] may cross, in order. The normal's greatest
  // value over the box, n . centre + |n| . half-size, without a branch per axis; its rounding
  // differs from the corner's dot product far below the margin.
  void crossing(const std::vector<int>& among, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                std::vector<int>& out) const {
    out.clear();
    const Eigen::Vector3d centre = (lo + hi) / 2, half = (hi - lo) / 2;
    for (int i : among) {
      const Plane& h = mPlanes[std::size_t(i)];
      const double bound = h.normal.dot(centre) + mSpread[std::size_t(i)].dot(half);
      if (!(bound < h.offset)) out.push_back(i);
    }
  }

 private:
  std::vector<Plane> mPlanes;
  std::vector<Eigen::Vector3d> mSpread;  // |normal|, per axis
};

}  // namespace

std::vector<Eigen::Vector3d> surfaceHullPoints(const std::vector<Eigen::Vector3d>& points,
                                               const std::vector<std::array<int, 3>>& triangles) {
  std::vector<Eigen::Vector3d> normal(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& f = triangles[t];
    normal[t] = (points[f[1]] - points[f[0]]).cross(points[f[2]] - points[f[0]]);
  }
  polyfab::detail::Rows<int> around;
  around.build(points.size(), [&](auto&& put) {
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (int v : triangles[t]) put(std::size_t(v), int(t));
  });
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  std::vector<int> next, previous;  // per triangle of the fan: the vertex after v, before v
  for (std::size_t v = 0; v < points.size(); ++v) {
    const auto fan = around[v];
    bool inside = fan.size() >= 3;
    const Eigen::Vector3d& first = inside ? normal[std::size_t(*fan.begin())] : points[v];
    const double firstNorm = first.norm();
    next.clear();
    previous.clear();
    for (int t : fan) {
      if (!inside) break;
      const Eigen::Vector3d& n = normal[std::size_t(t)];
      const double norm = n.norm();
      inside = norm > 0 && firstNorm > 0 && n.dot(first) > 0 &&
               n.cross(first).norm() <= 1e-9 * norm * firstNorm;
      const auto& f = triangles[std::size_t(t)];
      const int k = f[0] == int(v) ? 0 : f[1] == int(v) ? 1 : 2;
      next.push_back(f[(k + 1) % 3]);
      previous.push_back(f[(k + 2) % 3]);
    }
    // Closed: every neighbour is once the next and once the previous vertex of a triangle.
    if (inside) {
      std::sort(next.begin(), next.end());
      std::sort(previous.begin(), previous.end());
      inside = next == previous && std::adjacent_find(next.begin(), next.end()) == next.end();
    }
    if (!inside) out.push_back(points[v]);
  }
  return out;
}

HullExtremes hullExtremes(const std::vector<Eigen::Vector3d>& points) {
  HullExtremes e;
  e.size = points.size();
  if (points.empty()) return e;
  for (int j = 0; j < 7; ++j) e.lowest[j] = e.highest[j] = points[0].dot(kDirections[j]);
  for (std::size_t i = 1; i < points.size(); ++i)
    for (int j = 0; j < 7; ++j) {
      const double key = points[i].dot(kDirections[j]);
      if (key < e.lowest[j]) {
        e.lowest[j] = key;
        e.low[j] = i;
      }
      if (key > e.highest[j]) {
        e.highest[j] = key;
        e.high[j] = i;
      }
    }
  for (std::size_t i = 0; i < points.size(); i += HullExtremes::kChunk) {
    Eigen::Vector3d lo = points[i], hi = points[i];
    for (std::size_t k = i + 1; k < std::min(points.size(), i + HullExtremes::kChunk); ++k) {
      lo = lo.cwiseMin(points[k]);
      hi = hi.cwiseMax(points[k]);
    }
    e.chunkLo.push_back(lo);
    e.chunkHi.push_back(hi);
  }
  return e;
}

std::vector<Eigen::Vector3d> hullCandidates(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 32) return points;
  const HullExtremes e = hullExtremes(points);
  return hullCandidates({&points}, {&e});
}

std::vector<Eigen::Vector3d> hullCandidates(
    const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
    const std::vector<const HullExtremes*>& extremes, bool shortcuts) {
  const auto concatenation = [&] {
    std::vector<Eigen::Vector3d> all;
    for (const auto* p : parts) all.insert(all.end(), p->begin(), p->end());
    return all;
  };
  const Merged merged = mergeExtremes(parts, extremes);
  const HullExtremes& e = merged.extremes;
  if (e.size < 32) return concatenation();
  const double extent = std::max(
      {e.highest[0] - e.lowest[0], e.highest[1] - e.lowest[1], e.highest[2] - e.lowest[2]});
  const double eps = 1e-9 * extent;
  const std::vector<Eigen::Vector3d>& corners = merged.corners;
  const std::vector<Plane> planes = supportingPlanes(corners, eps, extent);
  if (planes.size() < 4) return concatenation();
  // A ball inside every plane by the margin: the points in it go without the plane tests.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : corners) centre += c;
  centre /= double(corners.size());
  double radius = INFINITY;
  for (const auto& h : planes) radius = std::min(radius, h.offset - eps - h.normal.dot(centre));
  const double inner = radius > 0 ? radius * radius * (1 - 1e-9) : -1;
  // The planes that a part's box, then a run's box, may cross: the others every point passes.
  double scale = 0;
  for (int a = 0; a < 3; ++a)
    scale = std::max({scale, std::abs(e.lowest[a]), std::abs(e.highest[a])});
  const PlaneBounds bounds(planes, eps, scale);
  std::vector<int> all(planes.size()), inPart, inRun;
  std::iota(all.begin(), all.end(), 0);
  std::vector<Plane> tests;  // of a run: normals, and offsets less eps
  std::vector<Eigen::Vector3d> out;
  out.reserve(e.size);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const HullExtremes& x = *extremes[k];
    const std::vector<Eigen::Vector3d>& points = *parts[k];
    if (points.empty()) continue;
    if (shortcuts)
      bounds.crossing(all, Eigen::Vector3d(x.lowest[0], x.lowest[1], x.lowest[2]),
                      Eigen::Vector3d(x.highest[0], x.highest[1], x.highest[2]), inPart);
    const std::vector<int>& partPlanes = shortcuts ? inPart : all;
    for (std::size_t c = 0; c < x.chunkLo.size() && !partPlanes.empty(); ++c) {
      if (shortcuts) bounds.crossing(partPlanes, x.chunkLo[c], x.chunkHi[c], inRun);
      const std::vector<int>& runPlanes = shortcuts ? inRun : partPlanes;
      if (runPlanes.empty()) continue;  // every point of the run is inside every plane
      tests.clear();
      for (int i : runPlanes)
        tests.push_back({planes[std::size_t(i)].normal, planes[std::size_t(i)].offset - eps});
      const std::size_t end = std::min(points.size(), (c + 1) * HullExtremes::kChunk);
      for (std::size_t i = c * HullExtremes::kChunk; i < end; ++i) {
        const Eigen::Vector3d& p = points[i];
        if ((p - centre).squaredNorm() < inner) continue;
        std::size_t h = 0;
        while (h < tests.size() && tests[h].normal.dot(p) < tests[h].offset) ++h;
        if (h < tests.size()) out.push_back(p);  // outside a plane
      }
    }
  }
  return out;
}

FrameExtents frameExtents(const std::vector<Eigen::Vector3d>& points,
                          const Eigen::Matrix3d& frame) {
  FrameExtents e;
  for (const auto& p : points) {
    const FrameKeys keys = frameKeys(frame.transpose() * p);
    e.lo = e.lo.min(keys);
    e.hi = e.hi.max(keys);
  }
  return e;
}

namespace {

// The parts of a union in a frame: the keys of their extreme points (a subset of the points:
// inner extents), the keys' directions and a margin far above the keys' rounding.
struct PartsInFrame {
  FrameExtents seeds;
  Eigen::Matrix<double, 3, 9> directions;  // key j of p is (up to rounding) directions.col(j) . p
  double margin = 0;

  // Seeded by every part's extreme points, or with @a unionOnly by the union's own (the points
  // of the parts' extremes that are extreme over all parts: no point turned per part).
  PartsInFrame(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
               const std::vector<const HullExtremes*>& extremes, const Eigen::Matrix3d& f,
               bool unionOnly) {
    double scale = 0;
    const auto seed = [&](const Eigen::Vector3d& p) {
      const FrameKeys keys = frameKeys(f.transpose() * p);
      seeds.lo = seeds.lo.min(keys);
      seeds.hi = seeds.hi.max(keys);
    };
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const HullExtremes& x = *extremes[k];
      if (x.size == 0) continue;
      for (int j = 0; j < 7 && !unionOnly; ++j)
        for (std::size_t i : {x.low[j], x.high[j]}) seed((*parts[k])[i]);
      for (int a = 0; a < 3; ++a)
        scale = std::max({scale, std::abs(x.lowest[a]), std::abs(x.highest[a])});
    }
    if (unionOnly)
      for (const Eigen::Vector3d& p : mergeExtremes(parts, extremes).corners) seed(p);
    directions << f.col(0), f.col(1), f.col(2), f.col(1) + f.col(2), f.col(1) - f.col(2),
        f.col(2) + f.col(0), f.col(2) - f.col(0), f.col(0) + f.col(1), f.col(0) - f.col(1);
    margin = 1e-11 * scale;
  }

  // Bounds of key j over the box [lo, hi], widened by the margin.
  std::pair<double, double> bounds(int j, const Eigen::Vector3d& lo,
                                   const Eigen::Vector3d& hi) const {
    double low = 0, high = 0;
    for (int a = 0; a < 3; ++a) {
      const double u = directions(a, j) * lo[a], v = directions(a, j) * hi[a];
      low += std::min(u, v);
      high += std::max(u, v);
    }
    return {low - margin, high + margin};
  }
};

}  // namespace

FrameExtents frameExtents(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                          const std::vector<const HullExtremes*>& extremes,
                          const Eigen::Matrix3d& frame, int keys) {
  // The box alone is exact whatever the seeds: the union's extreme points seed it.
  const PartsInFrame in(parts, extremes, frame, keys >= 1 && keys <= 3);
  FrameExtents e = in.seeds;  // seeded, so that most runs fall inside
  // A box (of a part, or of a run of its points) that maps strictly inside every extent cannot
  // move them.
  const auto inside = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    for (int j = 0; j < keys; ++j) {
      const auto [low, high] = in.bounds(j, lo, hi);
      if (!(low > e.lo[j] && high < e.hi[j])) return false;
    }
    return true;
  };
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const HullExtremes& x = *extremes[k];
    const std::vector<Eigen::Vector3d>& points = *parts[k];
    if (x.size == 0 || inside(Eigen::Vector3d(x.lowest[0], x.lowest[1], x.lowest[2]),
                              Eigen::Vector3d(x.highest[0], x.highest[1], x.highest[2])))
      continue;  // most members of a large union
    for (std::size_t c = 0; c < x.chunkLo.size(); ++c) {
      if (inside(x.chunkLo[c], x.chunkHi[c])) continue;
      const std::size_t end = std::min(points.size(), (c + 1) * HullExtremes::kChunk);
      for (std::size_t i = c * HullExtremes::kChunk; i < end; ++i) {
        const Eigen::Vector3d q = frame.transpose() * points[i];
        if (keys <= 3) {  // the box alone
          e.lo.head<3>() = e.lo.head<3>().min(q.array());
          e.hi.head<3>() = e.hi.head<3>().max(q.array());
          continue;
        }
        const FrameKeys k = frameKeys(q);
        e.lo = e.lo.min(k);
        e.hi = e.hi.max(k);
      }
    }
  }
  if (keys == 0) return in.seeds;
  if (keys < 9) {  // only the first keys are the points': the others are the seeds'
    e.lo.tail(9 - keys) = in.seeds.lo.tail(9 - keys);
    e.hi.tail(9 - keys) = in.seeds.hi.tail(9 - keys);
  }
  return e;
}

FrameExtents seedExtents(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                         const std::vector<const HullExtremes*>& extremes,
                         const Eigen::Matrix3d& frame) {
  return PartsInFrame(parts, extremes, frame, true).seeds;
}

OrientedBox frameBox(const FrameExtents& e, const Eigen::Matrix3d& frame) {
  OrientedBox box;
  box.axes = frame;
  if (e.empty()) return box;
  box.lo = e.lo.head<3>().matrix();
  box.hi = e.hi.head<3>().matrix();
  return box;
}

}  // namespace polyfab::fabrication::detail
