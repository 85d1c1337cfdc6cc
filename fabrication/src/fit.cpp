#include <polyfab/fabrication/fit.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "hull_points.h"

namespace polyfab::fabrication {

OrientedBox boxInFrame(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes) {
  OrientedBox box;
  box.axes = axes;
  if (points.empty()) return box;
  box.lo = Eigen::Vector3d::Constant(INFINITY);
  box.hi = -box.lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q = axes.transpose() * p;
    box.lo = box.lo.cwiseMin(q);
    box.hi = box.hi.cwiseMax(q);
  }
  return box;
}

namespace {

// Akl-Toussaint: drop the points strictly inside the polygon of the extreme points along x, y,
// x + y and x - y (they cannot be hull vertices), so that only few points are sorted.
void dropInterior(std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 16) return;
  // Min and max per key, first on ties.
  const auto keys = [](const Eigen::Vector2d& q) {
    return std::array<double, 4>{q.x(), q.y(), q.x() + q.y(), q.x() - q.y()};
  };
  std::array<std::size_t, 8> e{};
  std::array<double, 8> best{};
  for (int k = 0; k < 4; ++k) best[2 * k] = best[2 * k + 1] = keys(p[0])[k];
  for (std::size_t i = 1; i < p.size(); ++i) {
    const std::array<double, 4> key = keys(p[i]);
    for (int k = 0; k < 4; ++k) {
      if (key[k] < best[2 * k]) {
        best[2 * k] = key[k];
        e[2 * k] = i;
      }
      if (key[k] > best[2 * k + 1]) {
        best[2 * k + 1] = key[k];
        e[2 * k + 1] = i;
      }
    }
  }
  // Counter-clockwise order: min y, max x-y, max x, max x+y, max y, min x-y, min x, min x+y.
  const std::size_t order[8] = {e[2], e[7], e[1], e[5], e[3], e[6], e[0], e[4]};
  std::vector<Eigen::Vector2d> poly;
  for (std::size_t i : order)
    if (poly.empty() || poly.back() != p[i]) poly.push_back(p[i]);
  while (poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
  if (poly.size() < 3) return;
  // Each edge from a to b: a, and b - a.
  struct Edge {
    Eigen::Vector2d a, d;
  };
  std::array<Edge, 8> edges;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& b = poly[i + 1 < n ? i + 1 : 0];
    edges[i] = {poly[i], Eigen::Vector2d(b.x() - poly[i].x(), b.y() - poly[i].y())};
  }
  // A box inside every edge by a margin far above the rounding of the edge tests (points within
  // @c scale of the origin): the edge tests pass for all its points.
  double scale = 0;
  for (const auto& v : poly) scale = std::max({scale, std::abs(v.x()), std::abs(v.y())});
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& v : poly) centre += v;
  centre /= double(n);
  const Eigen::Vector2d half((best[1] - best[0]) / 2, (best[3] - best[2]) / 2);
  double t = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const Edge& g = edges[i];
    const double level = g.d.x() * (centre.y() - g.a.y()) - g.d.y() * (centre.x() - g.a.x());
    const double margin = 1e-11 * (std::abs(g.d.x()) + std::abs(g.d.y())) * scale;
    t = std::min(t,
                 (level - margin) / (std::abs(g.d.x()) * half.y() + std::abs(g.d.y()) * half.x()));
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  if (t > 0 && std::isfinite(t)) {
    lo = centre - t * (1 - 1e-6) * half;
    hi = centre + t * (1 - 1e-6) * half;
  }
  const auto inside = [&](const Eigen::Vector2d& q) {
    if (q.x() > lo.x() && q.x() < hi.x() && q.y() > lo.y() && q.y() < hi.y()) return true;
    for (std::size_t i = 0; i < n; ++i) {
      const Edge& g = edges[i];
      if (g.d.x() * (q.y() - g.a.y()) - g.d.y() * (q.x() - g.a.x()) <= 0) return false;
    }
    return true;
  };
  p.erase(std::remove_if(p.begin(), p.end(), inside), p.end());
}

}  // namespace

std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> p) {
  dropInterior(p);
  const auto less = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  std::sort(p.begin(), p.end(), less);
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

bool fitsIn(const Eigen::Vector3d& size, const Eigen::Vector3d& usable,
            std::array<int, 3>* permutation) {
  std::array<int, 3> perm{0, 1, 2};
  const double slack = 1e-9 * usable.maxCoeff();
  do {
    bool ok = true;
    for (int i = 0; i < 3 && ok; ++i) ok = size[perm[i]] <= usable[i] + slack;
    if (ok) {
      if (permutation) *permutation = perm;
      return true;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return false;
}

namespace {

// Principal axes of the points, right-handed.
Eigen::Matrix3d principalAxes(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= double(std::max<std::size_t>(points.size(), 1));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  return axes;
}

struct Search {
  const Eigen::Vector3d& usable;
  bool firstFit = false;
  BoxSearch result;
  bool any = false;
  bool done() const { return firstFit && result.fits; }
  void offer(const OrientedBox& box) {
    if (!any || box.volume() < result.smallest.volume()) result.smallest = box;
    std::array<int, 3> perm;
    if (fitsIn(box.size(), usable, &perm) &&
        (!result.fits || box.volume() < result.fitting.volume())) {
      result.fits = true;
      result.fitting = box;
      result.permutation = perm;
    }
    any = true;
  }
};

// Whether no box with one side @a height along the rotation axis can fit @a usable, whatever its
// turn: that side must fit the largest usable side, and the rectangle, whose diagonal is at least
// the points' extent along any direction (@a extents: along u, v, u + v and u - v, the last two
// sqrt(2) too long), must fit two usable sides, so its diagonal at most the two largest ones'.
bool cannotFitAbout(double height, const Eigen::Array4d& extents, const Eigen::Vector3d& usable) {
  Eigen::Vector3d sorted = usable;
  std::sort(sorted.data(), sorted.data() + 3);
  const double slack = 1 + 1e-9;
  const double diagonal =
      std::max({extents[0], extents[1], extents[2] / std::sqrt(2.0), extents[3] / std::sqrt(2.0)});
  return height > sorted[2] * slack || diagonal > std::hypot(sorted[1], sorted[2]) * slack;
}

// Rectangles about axis k of @a frame: hull edge directions and even samples.
void searchAbout(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& frame, int k,
                 int samples, Search& search) {
  const Eigen::Vector3d w = frame.col(k), u = frame.col((k + 1) % 3), v = frame.col((k + 2) % 3);
  double wLo = INFINITY, wHi = -INFINITY;
  Eigen::Array4d lo = Eigen::Array4d::Constant(INFINITY), hi = -lo;  // along u, v, u + v, u - v
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(points.size());
  for (const auto& p : points) {
    const double x = p.dot(u), y = p.dot(v);
    flat.emplace_back(x, y);
    wLo = std::min(wLo, p.dot(w));
    wHi = std::max(wHi, p.dot(w));
    const Eigen::Array4d keys(x, y, x + y, x - y);
    lo = lo.min(keys);
    hi = hi.max(keys);
  }
  if (search.firstFit && cannotFitAbout(wHi - wLo, hi - lo, search.usable)) return;
  const std::vector<Eigen::Vector2d> hull = convexHull2d(std::move(flat));
  std::vector<double> angles;
  for (std::size_t i = 0; i < hull.size() && hull.size() >= 3; ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    angles.push_back(std::atan2(e.y(), e.x()));
  }
  for (int s = 0; s < samples; ++s) angles.push_back(M_PI / 2 * s / samples);
  for (double a : angles) {
    if (search.done()) return;
    const double c = std::cos(a), s = std::sin(a);
    OrientedBox box;
    box.axes.col(0) = c * u + s * v;
    box.axes.col(1) = -s * u + c * v;
    box.axes.col(2) = w;
    box.lo = Eigen::Vector3d(INFINITY, INFINITY, wLo);
    box.hi = Eigen::Vector3d(-INFINITY, -INFINITY, wHi);
    for (const auto& h : hull) {
      const double x = c * h.x() + s * h.y(), y = -s * h.x() + c * h.y();
      box.lo.head<2>() = box.lo.head<2>().cwiseMin(Eigen::Vector2d(x, y));
      box.hi.head<2>() = box.hi.head<2>().cwiseMax(Eigen::Vector2d(x, y));
    }
    search.offer(box);
  }
}

}  // namespace

namespace detail {

bool noRotationFits(const FrameExtents& x, const Eigen::Vector3d& usable) {
  const FrameKeys e = x.hi - x.lo;
  for (int k = 0; k < 3; ++k) {  // about axis k: u = axis k + 1, v = axis k + 2 (searchAbout())
    const Eigen::Array4d flat(e[(k + 1) % 3], e[(k + 2) % 3], e[3 + 2 * k], e[4 + 2 * k]);
    if (!cannotFitAbout(e[k], flat, usable)) return false;
  }
  return true;
}

BoxSearch firstFitAboutFrame(const std::vector<Eigen::Vector3d>& candidates,
                             const Eigen::Matrix3d& frame, const Eigen::Vector3d& usable,
                             int angleSamples, const OrientedBox& box) {
  Search search{usable, true, {}, false};
  search.offer(box);
  for (int k = 0; k < 3 && !search.done(); ++k)
    searchAbout(candidates, frame, k, std::max(angleSamples, 1), search);
  if (!search.result.fits) search.result.fitting = search.result.smallest;
  return search.result;
}

}  // namespace detail

BoxSearch searchBoxes(const std::vector<Eigen::Vector3d>& all, const Eigen::Matrix3d& frame,
                      const Eigen::Vector3d& usable, const BoxSearchOptions& options) {
  Search search{usable, options.firstFit, {}, false};
  if (all.empty()) return search.result;
  const auto finish = [&] {
    if (!search.result.fits) search.result.fitting = search.result.smallest;
    return search.result;
  };
  // Every candidate depends only on the hull's vertices: drop the points surely inside it (many,
  // for a union of pieces: their shared faces).
  const std::vector<Eigen::Vector3d> points = all.size() > 64 ? detail::hullCandidates(all) : all;
  if (options.firstFit && !options.aboutPrincipalAxes) {  // a fit test about the frame alone
    // A bound on the points may settle it before any hull (the candidates have the same extents).
    const detail::FrameExtents extents = detail::frameExtents(points, frame);
    const OrientedBox box = detail::frameBox(extents, frame);
    if (detail::noRotationFits(extents, usable)) {
      search.offer(box);
      return finish();
    }
    return detail::firstFitAboutFrame(points, frame, usable, options.angleSamples, box);
  }
  const int samples = std::max(options.angleSamples, 1);
  search.offer(boxInFrame(points, frame));
  for (int k = 0; k < 3 && !search.done(); ++k) searchAbout(points, frame, k, samples, search);
  if (options.aboutPrincipalAxes && !search.done()) {
    const Eigen::Matrix3d pca = principalAxes(points);
    search.offer(boxInFrame(points, pca));
    for (int k = 0; k < 3 && !search.done(); ++k) searchAbout(points, pca, k, samples, search);
  }
  return finish();
}

}  // namespace polyfab::fabrication
