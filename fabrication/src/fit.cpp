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

// Akl-Toussaint in 2D: the polygon of the extreme points along x, y, x + y and x - y, and the
// test whether a point is strictly inside it (it cannot be a hull vertex), so that only few
// points are sorted.
class OctagonFilter {
 public:
  // @a corners: the extreme points in counter-clockwise order (min y, max x - y, max x,
  // max x + y, max y, min x - y, min x, min x + y); @a lo, @a hi: the points' box.
  OctagonFilter(const std::array<Eigen::Vector2d, 8>& corners, const Eigen::Vector2d& lo,
                const Eigen::Vector2d& hi) {
    for (const auto& c : corners)
      if (mCount == 0 || mCorners[mCount - 1] != c) mCorners[mCount++] = c;
    while (mCount > 1 && mCorners[0] == mCorners[mCount - 1]) --mCount;
    if (mCount < 3) {
      mCount = 0;  // no area: nothing is inside
      return;
    }
    for (std::size_t i = 0; i < mCount; ++i) {
      const Eigen::Vector2d& b = mCorners[i + 1 < mCount ? i + 1 : 0];
      mEdges[i] = {mCorners[i], b - mCorners[i]};
    }
    // A box inside every edge by a margin far above the rounding of the edge tests (points
    // within @c scale of the origin): the edge tests pass for all its points.
    double scale = 0;
    for (std::size_t i = 0; i < mCount; ++i)
      scale = std::max({scale, std::abs(mCorners[i].x()), std::abs(mCorners[i].y())});
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < mCount; ++i) centre += mCorners[i];
    centre /= double(mCount);
    const Eigen::Vector2d half = (hi - lo) / 2;
    double t = INFINITY;
    for (std::size_t i = 0; i < mCount; ++i) {
      const Edge& g = mEdges[i];
      const double level = g.d.x() * (centre.y() - g.a.y()) - g.d.y() * (centre.x() - g.a.x());
      const double margin = 1e-11 * (std::abs(g.d.x()) + std::abs(g.d.y())) * scale;
      t = std::min(
          t, (level - margin) / (std::abs(g.d.x()) * half.y() + std::abs(g.d.y()) * half.x()));
    }
    if (t > 0 && std::isfinite(t)) {
      mLo = centre - t * (1 - 1e-6) * half;
      mHi = centre + t * (1 - 1e-6) * half;
    }
  }

  bool inside(const Eigen::Vector2d& q) const {
    if (mCount == 0) return false;
    if (q.x() > mLo.x() && q.x() < mHi.x() && q.y() > mLo.y() && q.y() < mHi.y()) return true;
    for (std::size_t i = 0; i < mCount; ++i) {
      const Edge& g = mEdges[i];
      if (g.d.x() * (q.y() - g.a.y()) - g.d.y() * (q.x() - g.a.x()) <= 0) return false;
    }
    return true;
  }

 private:
  struct Edge {
    Eigen::Vector2d a, d;  // from a to a + d
  };
  std::array<Eigen::Vector2d, 8> mCorners;
  std::array<Edge, 8> mEdges;
  std::size_t mCount = 0;
  Eigen::Vector2d mLo = Eigen::Vector2d::Constant(INFINITY), mHi = -mLo;  // the inner box
};

// Andrew's monotone chain over the points (sorted here).
std::vector<Eigen::Vector2d> monotoneChain(std::vector<Eigen::Vector2d> p) {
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

}  // namespace

std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> p) {
  if (p.size() >= 16) {
    // Min and max of x, y, x + y, x - y (at 2k, 2k + 1), first on ties.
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
    const OctagonFilter filter(
        {p[e[2]], p[e[7]], p[e[1]], p[e[5]], p[e[3]], p[e[6]], p[e[0]], p[e[4]]},
        {best[0], best[2]}, {best[1], best[3]});
    p.erase(std::remove_if(p.begin(), p.end(),
                           [&](const Eigen::Vector2d& q) { return filter.inside(q); }),
            p.end());
  }
  return monotoneChain(std::move(p));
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

// Whether no rectangle with sides at most @a a and @a b, turned by any angle, holds points
// whose extents along the directions at 0, 45, 90 and 135 degrees are @a extents. A rectangle
// with sides w along theta and h across contains the points only if it is as wide as they are
// along every direction phi: w |cos(phi - theta)| + h |sin(phi - theta)| >= extent(phi), so
// a |cos| + b |sin| must be too. Over psi = phi - theta in [0, pi / 2] that is r cos(psi - alpha)
// (r = hypot(a, b), alpha = atan2(b, a)), at least the extent on an interval about alpha, and
// mirrored about pi / 2 on the other half turn: each direction allows a union of two intervals
// of theta (mod pi), and a turn fits only where all four allow it, so at an end of one of them.
// The intervals are widened far above the rounding of these angles; the caller's sides carry
// the fit test's slack.
bool noTurnFits(double a, double b, const std::array<double, 4>& extents) {
  const double r = std::hypot(a, b), alpha = std::atan2(b, a), least = std::min(a, b);
  constexpr double kWiden = 1e-9, kTest = 2e-9;
  std::array<double, 4> low{}, high{};  // the interval of psi in [0, pi / 2] per direction
  std::array<bool, 4> any{};            // false: every turn is wide enough along it
  for (int j = 0; j < 4; ++j) {
    if (extents[std::size_t(j)] <= least) continue;
    if (extents[std::size_t(j)] > r) return true;
    const double delta = std::acos(extents[std::size_t(j)] / r) + kWiden;
    low[std::size_t(j)] = std::max(alpha - delta, 0.0);
    high[std::size_t(j)] = std::min(alpha + delta, M_PI / 2);
    any[std::size_t(j)] = true;
  }
  if (std::none_of(any.begin(), any.end(), [](bool b) { return b; })) return false;
  // psi = (phi - theta) mod pi in [low, high] or pi - psi in it.
  const auto allows = [&](int j, double theta) {
    double psi = std::fmod(M_PI / 4 * j - theta, M_PI);
    if (psi < 0) psi += M_PI;
    const auto in = [&](double x) {
      return x >= low[std::size_t(j)] - kTest && x <= high[std::size_t(j)] + kTest;
    };
    return in(psi) || in(M_PI - psi);
  };
  for (int j = 0; j < 4; ++j) {
    if (!any[std::size_t(j)]) continue;
    const double phi = M_PI / 4 * j;
    // The ends of its intervals of theta: phi - psi and phi - (pi - psi) at psi = low, high.
    for (const double psi : {low[std::size_t(j)], high[std::size_t(j)]})
      for (const double theta : {phi - psi, phi - M_PI + psi}) {
        bool all = true;
        for (int i = 0; i < 4 && all; ++i) all = !any[std::size_t(i)] || allows(i, theta);
        if (all) return false;
      }
  }
  return true;
}

// Whether no box with one side @a height along the rotation axis can fit @a usable, whatever its
// turn: that side must fit one usable side, and the rectangle across it, turned, must hold the
// points' extents along u, v, u + v and u - v (@a extents, the last two sqrt(2) too long) with
// the other two usable sides (noTurnFits()). The sides carry twice the fit test's slack.
bool cannotFitAbout(double height, const Eigen::Array4d& extents, const Eigen::Vector3d& usable) {
  const double slack = 2e-9 * usable.maxCoeff();
  const std::array<double, 4> widths{extents[0], extents[2] / std::sqrt(2.0), extents[1],
                                     extents[3] / std::sqrt(2.0)};  // at 0, 45, 90, 135 degrees
  for (int h = 0; h < 3; ++h)
    if (height <= usable[h] + slack &&
        !noTurnFits(usable[(h + 1) % 3] + slack, usable[(h + 2) % 3] + slack, widths))
      return false;
  return true;
}

// Rectangles about axis k of the points' frame: hull edge directions and even samples.
void searchAbout(const detail::FramedPoints& f, int k, int samples, Search& search) {
  if (f.q.empty()) return;
  const int a = (k + 1) % 3, b = (k + 2) % 3;         // u, v: the rectangle's plane
  const int sum = 3 + 2 * k, difference = 4 + 2 * k;  // keys u + v, u - v (frameKeys())
  const detail::FrameExtents& e = f.extents;
  const auto extent = [&](int j) { return e.hi[j] - e.lo[j]; };
  if (search.firstFit &&
      cannotFitAbout(extent(k),
                     Eigen::Array4d(extent(a), extent(b), extent(sum), extent(difference)),
                     search.usable))
    return;
  // The 2D hull in (u, v), of the points outside the octagon of their extremes along u, v,
  // u + v and u - v (known from the keys).
  const auto flat = [&](std::size_t i) { return Eigen::Vector2d(f.q[i][a], f.q[i][b]); };
  const OctagonFilter filter(
      {flat(f.low[b]), flat(f.high[difference]), flat(f.high[a]), flat(f.high[sum]),
       flat(f.high[b]), flat(f.low[difference]), flat(f.low[a]), flat(f.low[sum])},
      {e.lo[a], e.lo[b]}, {e.hi[a], e.hi[b]});
  std::vector<Eigen::Vector2d> outside;
  outside.reserve(64);
  for (const auto& q : f.q) {
    const Eigen::Vector2d p(q[a], q[b]);
    if (!filter.inside(p)) outside.push_back(p);
  }
  const std::vector<Eigen::Vector2d> hull = monotoneChain(std::move(outside));
  std::vector<double> angles;
  for (std::size_t i = 0; i < hull.size() && hull.size() >= 3; ++i) {
    const Eigen::Vector2d d = hull[(i + 1) % hull.size()] - hull[i];
    angles.push_back(std::atan2(d.y(), d.x()));
  }
  for (int s = 0; s < samples; ++s) angles.push_back(M_PI / 2 * s / samples);
  const Eigen::Vector3d w = f.frame.col(k), u = f.frame.col(a), v = f.frame.col(b);
  for (double angle : angles) {
    if (search.done()) return;
    const double c = std::cos(angle), s = std::sin(angle);
    OrientedBox box;
    box.axes.col(0) = c * u + s * v;
    box.axes.col(1) = -s * u + c * v;
    box.axes.col(2) = w;
    box.lo = Eigen::Vector3d(INFINITY, INFINITY, e.lo[k]);
    box.hi = Eigen::Vector3d(-INFINITY, -INFINITY, e.hi[k]);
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

FramedPoints inFrame(const std::vector<const std::vector<Eigen::Vector3d>*>& parts,
                     const Eigen::Matrix3d& frame) {
  FramedPoints f;
  f.frame = frame;
  std::size_t size = 0;
  for (const auto* part : parts) size += part->size();
  f.q.reserve(size);
  for (const auto* part : parts)
    for (const auto& p : *part) {
      const std::size_t i = f.q.size();
      const FrameKeys keys = frameKeys(f.q.emplace_back(frame.transpose() * p));
      for (int j = 0; j < 9; ++j) {  // first on ties
        if (!(keys[j] >= f.extents.lo[j])) {
          f.extents.lo[j] = keys[j];
          f.low[std::size_t(j)] = i;
        }
        if (!(keys[j] <= f.extents.hi[j])) {
          f.extents.hi[j] = keys[j];
          f.high[std::size_t(j)] = i;
        }
      }
    }
  return f;
}

FramedPoints inFrame(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& frame) {
  return inFrame(std::vector<const std::vector<Eigen::Vector3d>*>{&points}, frame);
}

bool noRotationFits(const FrameExtents& x, const Eigen::Vector3d& usable) {
  const FrameKeys e = x.hi - x.lo;
  for (int k = 0; k < 3; ++k) {  // about axis k: u = axis k + 1, v = axis k + 2 (searchAbout())
    const Eigen::Array4d flat(e[(k + 1) % 3], e[(k + 2) % 3], e[3 + 2 * k], e[4 + 2 * k]);
    if (!cannotFitAbout(e[k], flat, usable)) return false;
  }
  return true;
}

BoxSearch firstFitAboutFrame(const FramedPoints& candidates, const Eigen::Vector3d& usable,
                             int angleSamples, const OrientedBox& box) {
  Search search{usable, true, {}, false};
  search.offer(box);
  for (int k = 0; k < 3 && !search.done(); ++k)
    searchAbout(candidates, k, std::max(angleSamples, 1), search);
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
  const detail::FramedPoints framed = detail::inFrame(points, frame);
  const OrientedBox box = detail::frameBox(framed.extents, frame);
  if (options.firstFit && !options.aboutPrincipalAxes) {  // a fit test about the frame alone
    // A bound on the points may settle it before any hull (the candidates have the same extents).
    if (detail::noRotationFits(framed.extents, usable)) {
      search.offer(box);
      return finish();
    }
    return detail::firstFitAboutFrame(framed, usable, options.angleSamples, box);
  }
  const int samples = std::max(options.angleSamples, 1);
  search.offer(box);
  for (int k = 0; k < 3 && !search.done(); ++k) searchAbout(framed, k, samples, search);
  if (options.aboutPrincipalAxes && !search.done()) {
    const detail::FramedPoints principal = detail::inFrame(points, principalAxes(points));
    search.offer(detail::frameBox(principal.extents, principal.frame));
    for (int k = 0; k < 3 && !search.done(); ++k) searchAbout(principal, k, samples, search);
  }
  return finish();
}

}  // namespace polyfab::fabrication
