#include "clip.h"

#include <gmpxx.h>
#include <polyfab/detail/memory.h>
#include <polyfab/io/error.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace polyfab::mapping::detail {

namespace {

int signOf(double v) { return (v > 0) - (v < 0); }
int planeCode(int axis, int plane) { return axis << 28 | plane; }
int codeAxis(int code) { return code >> 28; }
int codeIndex(int code) { return code & ((1 << 28) - 1); }

// Edge parameters this close are compared in rational arithmetic (exactEdgeParameter()).
constexpr double kNearParameter = 1e-9;
// Stored coordinates this close to a plane (relative) are classified in rational arithmetic.
constexpr double kNearPlane = 1e-7;

}  // namespace

std::size_t PlaneClipper::KeyHash::operator()(const std::array<int, 7>& k) const {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int x : k) h = (h ^ std::uint64_t(std::uint32_t(x))) * 0x100000001b3ull;
  return std::size_t(h ^ (h >> 29));
}

PlaneClipper::PlaneClipper(const std::vector<Eigen::Vector3d>& points,
                           const std::array<std::vector<double>, 3>& planes)
    : mPoints(points), mPlanes(planes) {
  // Room for the new vertices too (a quarter more, untouched until used), so the first of
  // them does not copy the whole pool.
  mVertices.reserve(points.size() + points.size() / 4 + 64);
  mVertices.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    mVertices[i].point = points[i];
    mVertices[i].source[0] = int(i);
    mVertices[i].weight[0] = 1;
  }
}

// A vertex on an input edge (a, b) is classified by its edge parameter against the plane's
// (computed as the plane's own crossing would be), so the order of points along an edge is one
// order for every user of the edge; other vertices by their stored coordinate.
int PlaneClipper::sign(int v, int axis, int plane) const {
  const ClipVertex& x = mVertices[v];
  const int code = planeCode(axis, plane);
  for (int p : x.planes)
    if (p == code) return 0;
  const double c = mPlanes[axis][plane];
  if (x.source[1] >= 0 && x.source[2] < 0) {
    const int sa = signOf(mPoints[x.source[0]][axis] - c),
              sb = signOf(mPoints[x.source[1]][axis] - c);
    if (sa == sb) return sa;
    if (sa == 0 || sb == 0) return sa + sb;
    const double t = edgeParameter(x.source[0], x.source[1], axis, plane);
    if (std::abs(x.weight[1] - t) <= kNearParameter) {
      // Two planes crossing the edge this close: their order along it, exactly.
      const mpq_class tv = exactEdgeParameter(x.source[0], x.source[1], x.planes[0]),
                      tp = exactEdgeParameter(x.source[0], x.source[1], code);
      return tv < tp ? sa : tv > tp ? sb : 0;
    }
    return x.weight[1] < t ? sa : x.weight[1] > t ? sb : 0;
  }
  const double d = x.point[axis] - c;
  // Within rounding of the plane, a face or tet vertex is classified exactly: its stored
  // coordinate may round onto (or across) a plane it does not lie on.
  if (x.source[2] >= 0 && std::abs(d) <= kNearPlane * (1 + std::abs(c))) {
    const int exact = exactSign(x, axis, c);
    if (exact != 2) return exact;
  }
  return signOf(d);
}

// Exact parameter along edge a -> b where it crosses the plane named by @a code.
mpq_class PlaneClipper::exactEdgeParameter(int a, int b, int code) const {
  const int axis = codeAxis(code);
  const mpq_class pa(mPoints[a][axis]);
  return (mpq_class(mPlanes[axis][codeIndex(code)]) - pa) / (mpq_class(mPoints[b][axis]) - pa);
}

// Parameter along edge a -> b (a < b) where it crosses the plane, clamped to [0, 1]; the same
// arithmetic as solve() for that edge and plane.
double PlaneClipper::edgeParameter(int a, int b, int axis, int plane) const {
  const double d = mPoints[b][axis] - mPoints[a][axis];
  return std::clamp((mPlanes[axis][plane] - mPoints[a][axis]) / d, 0.0, 1.0);
}

// The exact coordinate along @a axis of the point of simplex ids[0..n) on the n - 1 planes
// @a codes (rational arithmetic, Cramer's rule); false when they do not fix a point.
bool PlaneClipper::exactCoordinate(const int* ids, int n, const int* codes, int axis,
                                   mpq_class& out) const {
  const int m = n - 1;
  if (m < 1 || m > 3) return false;
  const Eigen::Vector3d& p0 = mPoints[ids[0]];
  std::array<std::array<mpq_class, 3>, 3> a;
  std::array<mpq_class, 3> b;
  for (int r = 0; r < m; ++r) {
    const int ax = codeAxis(codes[r]);
    for (int k = 1; k < n; ++k) a[r][k - 1] = mpq_class(mPoints[ids[k]][ax]) - mpq_class(p0[ax]);
    b[r] = mpq_class(mPlanes[ax][codeIndex(codes[r])]) - mpq_class(p0[ax]);
  }
  auto det = [&](const std::array<std::array<mpq_class, 3>, 3>& x) -> mpq_class {
    if (m == 1) return x[0][0];
    if (m == 2) return x[0][0] * x[1][1] - x[0][1] * x[1][0];
    return x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
           x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
           x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
  };
  const mpq_class d = det(a);
  if (d == 0) return false;
  out = mpq_class(p0[axis]);
  for (int k = 0; k < m; ++k) {
    auto ak = a;
    for (int r = 0; r < m; ++r) ak[r][k] = b[r];
    out += det(ak) / d * (mpq_class(mPoints[ids[k + 1]][axis]) - mpq_class(p0[axis]));
  }
  return true;
}

// Exact test: the point of simplex s on s's planes (as many as its dimensions) lies on plane
// x[axis] = value. Rational arithmetic (only asked for planes within rounding of the point).
bool PlaneClipper::onPlaneExactly(const Support& s, const std::array<int, 3>& planes, int axis,
                                  double value) const {
  mpq_class x;
  return s.n >= 2 && s.n <= 3 && exactCoordinate(s.ids.data(), s.n, planes.data(), axis, x) &&
         x == mpq_class(value);
}

// The exact sign of (x[axis] - c) of a face or tet vertex, from its simplex and planes; 2 when
// its planes do not fix it (a singular crossing).
int PlaneClipper::exactSign(const ClipVertex& x, int axis, double c) const {
  int n = 0, m = 0;
  while (n < 4 && x.source[n] >= 0) ++n;
  while (m < 3 && x.planes[m] >= 0) ++m;
  // The first n - 1 of its planes that fix a point (it lies on all of them).
  static const int kPairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& pair : kPairs) {
    std::array<int, 3> codes = x.planes;
    if (n == 3 && m == 3) codes = {x.planes[pair[0]], x.planes[pair[1]], -1};
    mpq_class value;
    if (m >= n - 1 && exactCoordinate(x.source.data(), n, codes.data(), axis, value)) {
      const mpq_class diff = value - mpq_class(c);
      return (diff > 0) - (diff < 0);
    }
    if (!(n == 3 && m == 3)) break;
  }
  return 2;
}

// Barycentrics (lambda_1..n-1) of the point of simplex s on the given planes, from the
// simplex's input vertices in sorted order; false when the system is singular.
bool PlaneClipper::solve(const Support& s, const std::array<int, 3>& planes,
                         Eigen::Vector3d& lambda) const {
  const int n = s.n, m = n - 1;
  const Eigen::Vector3d& p0 = mPoints[s.ids[0]];
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int r = 0; r < m; ++r) {
    const int ax = codeAxis(planes[r]);
    for (int k = 1; k < n; ++k) a(r, k - 1) = mPoints[s.ids[k]][ax] - p0[ax];
    b[r] = mPlanes[ax][codeIndex(planes[r])] - p0[ax];
  }
  lambda.setZero();
  const double det = m == 1   ? a(0, 0)
                     : m == 2 ? a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)
                              : a.determinant();
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
  if (m == 1) {
    lambda[0] = std::clamp(b[0] / det, 0.0, 1.0);
  } else if (m == 2) {
    lambda[0] = (b[0] * a(1, 1) - a(0, 1) * b[1]) / det;
    lambda[1] = (a(0, 0) * b[1] - b[0] * a(1, 0)) / det;
  } else {
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix3d ak = a;
      ak.col(k) = b;
      lambda[k] = ak.determinant() / det;
    }
  }
  return true;
}

Eigen::Vector3d PlaneClipper::pointOf(const Support& s, const Eigen::Vector3d& lambda) const {
  const Eigen::Vector3d& p0 = mPoints[s.ids[0]];
  Eigen::Vector3d p = p0;
  for (int k = 1; k < s.n; ++k) p += lambda[k - 1] * (mPoints[s.ids[k]] - p0);
  return p;
}

// The vertex where the segment with support s crosses plane j of axis. Named by its simplex
// and all the planes it lies on exactly (a crossing of an edge with x = c may lie on z = e
// too), computed once per name from the simplex's own input vertices, so every caller gets the
// same vertex whatever order it asks in.
int PlaneClipper::crossing(const Support& s, int axis, int plane) {
  if (s.m > 2 || s.n < 2 || s.n > 4 || s.m != s.n - 2)
    throw GeometryError("plane clipper: inconsistent segment support");
  std::array<int, 3> planes{{-1, -1, -1}};
  for (int k = 0; k < s.m; ++k) planes[k] = s.planes[k];
  planes[s.m] = planeCode(axis, plane);
  int m = s.m + 1;
  auto sortCodes = [](std::array<int, 3>& c, int count) {
    for (int i = 1; i < count; ++i)
      for (int k = i; k > 0 && c[k - 1] > c[k]; --k) std::swap(c[k - 1], c[k]);
  };
  sortCodes(planes, m);
  auto keyOf = [&](const std::array<int, 3>& codes) {
    return std::array<int, 7>{s.ids[0], s.ids[1], s.ids[2], s.ids[3], codes[0], codes[1], codes[2]};
  };
  const std::array<int, 7> asked = keyOf(planes);
  if (auto it = mNamed.find(asked); it != mNamed.end()) return it->second;

  // Other planes the point lies on exactly.
  Eigen::Vector3d lambda;
  const bool regular = solve(s, planes, lambda);
  std::array<int, 3> all = planes;
  if (regular) {
    const Eigen::Vector3d p = pointOf(s, lambda);
    for (int ax = 0; ax < 3 && m < 3; ++ax) {
      bool used = false;
      for (int k = 0; k < m; ++k) used |= codeAxis(all[k]) == ax;
      if (used) continue;
      const std::vector<double>& ps = mPlanes[ax];
      const int j = int(std::lower_bound(ps.begin(), ps.end(), p[ax]) - ps.begin());
      for (int c : {j - 1, j}) {
        if (c < 0 || c >= int(ps.size()) || std::abs(ps[c] - p[ax]) > 1e-9 * (1 + std::abs(p[ax])))
          continue;
        // An edge: the same point when the plane crosses it at exactly the same parameter; a
        // face: exactly on the plane (both in rational arithmetic).
        const double da = mPoints[s.ids[0]][ax] - ps[c], db = mPoints[s.ids[1]][ax] - ps[c];
        const bool same =
            s.n == 2 ? (da < 0) != (db < 0) && da != 0 && db != 0 &&
                           std::abs(edgeParameter(s.ids[0], s.ids[1], ax, c) - lambda[0]) <=
                               kNearParameter &&
                           exactEdgeParameter(s.ids[0], s.ids[1], planes[0]) ==
                               exactEdgeParameter(s.ids[0], s.ids[1], planeCode(ax, c))
                     : onPlaneExactly(s, planes, ax, ps[c]);
        if (same) {
          all[m++] = planeCode(ax, c);
          break;
        }
      }
    }
    sortCodes(all, m);
  }
  // The name: the first combination (in code order) of s.n - 1 of those planes that fixes a
  // point (a simplex lying in a plane is on it everywhere, so that plane cannot name it).
  std::array<int, 3> name = planes;
  if (m > s.n - 1) {
    const int k = s.n - 1;
    std::vector<std::array<int, 3>> combos;
    for (int i = 0; i < m; ++i)
      if (k == 1) {
        combos.push_back({all[i], -1, -1});
      } else {
        for (int j = i + 1; j < m; ++j) combos.push_back({all[i], all[j], -1});
      }
    Eigen::Vector3d trial;
    for (const auto& c : combos)
      if (solve(s, c, trial)) {
        name = c;
        break;
      }
  }
  const std::array<int, 7> canonical = keyOf(name);
  auto [it, inserted] = mNamed.try_emplace(canonical, 0);
  if (inserted) {
    ClipVertex v;
    if (!(name == planes ? regular : solve(s, name, lambda))) {
      ++mStats.singular;
      lambda.setConstant(1.0 / s.n);
    }
    v.point = pointOf(s, lambda);
    double rest = 1;
    for (int k = 1; k < s.n; ++k) {
      v.source[k] = s.ids[k];
      v.weight[k] = lambda[k - 1];
      rest -= lambda[k - 1];
    }
    v.source[0] = s.ids[0];
    v.weight[0] = rest;
    for (int r = 0; r < m; ++r) {
      v.planes[r] = all[r];
      v.point[codeAxis(all[r])] = mPlanes[codeAxis(all[r])][codeIndex(all[r])];
    }
    it->second = int(mVertices.size());
    mVertices.push_back(v);
  }
  const int id = it->second;
  mNamed.emplace(asked, id);
  return id;
}

// Split by plane j of axis into the low and high parts. Returns false (leaving @a poly with its
// crossings inserted) when the signs do not form one low and one high run.
bool PlaneClipper::split(Polygon& poly, const Support& inside, int axis, int j, Polygon& low,
                         Polygon& high) {
  Polygon seq;
  std::vector<int> sg;
  const std::size_t n = poly.v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int p = poly.v[i], q = poly.v[(i + 1) % n];
    const int sp = sign(p, axis, j), sq = sign(q, axis, j);
    seq.v.push_back(p);
    seq.edge.push_back(poly.edge[i]);
    sg.push_back(sp);
    if (sp * sq < 0) {
      seq.v.push_back(crossing(poly.edge[i], axis, j));
      seq.edge.push_back(poly.edge[i]);
      sg.push_back(0);
    }
  }
  const std::size_t m = seq.v.size();
  int lowStart = -1, highStart = -1, lowRuns = 0, highRuns = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const int prev = sg[(i + m - 1) % m];
    if (sg[i] <= 0 && prev > 0) ++lowRuns, lowStart = int(i);
    if (sg[i] >= 0 && prev < 0) ++highRuns, highStart = int(i);
  }
  if (lowRuns != 1 || highRuns != 1) {
    poly = std::move(seq);
    ++mStats.unsplit;
    return false;
  }
  Support closing = inside;
  closing.planes[closing.m++] = planeCode(axis, j);
  auto take = [&](int start, int side, Polygon& out) {
    for (std::size_t i = 0; i < m && sg[(start + i) % m] * side >= 0; ++i) {
      out.v.push_back(seq.v[(start + i) % m]);
      out.edge.push_back(seq.edge[(start + i) % m]);
    }
    out.edge.back() = closing;
  };
  take(lowStart, -1, low);
  take(highStart, 1, high);
  return true;
}

void PlaneClipper::clipPolygon(Polygon poly, const Support& inside, ClipFragment proto,
                               int firstAxis, std::vector<ClipFragment>& out) {
  std::vector<Polygon> current{std::move(poly)}, next;
  for (int axis = firstAxis; axis < 3; ++axis) {
    const std::vector<double>& planes = mPlanes[axis];
    next.clear();
    for (Polygon& f : current) {
      double lo = mVertices[f.v[0]].point[axis], hi = lo;
      for (int v : f.v)
        lo = std::min(lo, mVertices[v].point[axis]), hi = std::max(hi, mVertices[v].point[axis]);
      // Planes within rounding of the ends too: the exact signs say whether they cross.
      const double slack = kNearPlane * (1 + std::max(std::abs(lo), std::abs(hi)));
      int j = int(std::upper_bound(planes.begin(), planes.end(), lo - slack) - planes.begin());
      for (; j < int(planes.size()) && planes[j] < hi + slack; ++j) {
        bool below = false, above = false;
        for (int v : f.v) {
          const int sg = sign(v, axis, j);
          below |= sg < 0;
          above |= sg > 0;
        }
        if (!above) break;     // wholly below this plane and every later one
        if (!below) continue;  // wholly above: a later plane may cross it
        Polygon low, high;
        if (!split(f, inside, axis, j, low, high)) break;
        low.slab = high.slab = f.slab;
        low.slab[axis] = j;
        next.push_back(std::move(low));
        f = std::move(high);
      }
      f.slab[axis] = j;
      next.push_back(std::move(f));
    }
    std::swap(current, next);
  }
  if (current.size() > 1) ++mStats.cutElements;
  for (Polygon& f : current) {
    ClipFragment frag = proto;
    frag.slab = f.slab;
    frag.polygon = std::move(f.v);
    out.push_back(std::move(frag));
  }
}

bool PlaneClipper::reachedByPlane(const std::array<int, 3>& t, std::array<int, 3>& slab) const {
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double>& planes = mPlanes[axis];
    double lo = mPoints[t[0]][axis], hi = lo;
    for (int v : t) lo = std::min(lo, mPoints[v][axis]), hi = std::max(hi, mPoints[v][axis]);
    const double slack = kNearPlane * (1 + std::max(std::abs(lo), std::abs(hi)));
    const int j = int(std::upper_bound(planes.begin(), planes.end(), lo - slack) - planes.begin());
    slab[axis] = j;
    if (j < int(planes.size()) && planes[j] < hi + slack) return true;
  }
  return false;
}

void PlaneClipper::clipTriangle(int element, const std::array<int, 3>& t,
                                std::vector<ClipFragment>& out) {
  // Most triangles have no plane within reach on any axis (the test clipPolygon() starts
  // with): they are their own fragment, in the slab clipPolygon() would give them.
  ClipFragment whole;
  whole.element = element;
  if (!reachedByPlane(t, whole.slab)) {
    whole.polygon = {t[0], t[1], t[2]};
    out.push_back(std::move(whole));
    return;
  }
  Polygon poly;
  poly.v = std::vector<int>{t[0], t[1], t[2]};
  for (int k = 0; k < 3; ++k) {
    Support e;
    e.ids[0] = std::min(t[k], t[(k + 1) % 3]);
    e.ids[1] = std::max(t[k], t[(k + 1) % 3]);
    e.n = 2;
    poly.edge.push_back(e);
  }
  Support face;
  face.ids = {t[0], t[1], t[2], -1};
  std::sort(face.ids.begin(), face.ids.begin() + 3);
  face.n = 3;
  ClipFragment proto;
  proto.element = element;
  clipPolygon(std::move(poly), face, proto, 0, out);
}

void PlaneClipper::clipSurface(const std::vector<std::array<int, 3>>& triangles,
                               std::vector<ClipFragment>& out) {
  // Which triangles a plane reaches, in parallel; those are clipped in order (the only ones
  // that make vertices), the others placed as their own fragment in parallel.
  const std::size_t n = triangles.size();
  std::vector<std::array<int, 3>> slabs(n);
  std::vector<std::uint8_t> reached(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t)
      reached[t] = reachedByPlane(triangles[t], slabs[t]);
  });
  std::vector<ClipFragment> cut;
  std::vector<std::size_t> first(n + 1, 0);  // of each triangle's fragments
  const std::size_t base = out.size();
  // The output is sized for one fragment per triangle (with room for the cuts' extra ones,
  // untouched until used) beside the clipping, then to its true size.
  tbb::parallel_invoke(
      [&] {
        out.reserve(base + n + n / 16 + 1024);
        out.resize(base + n);
      },
      [&] {
        for (std::size_t t = 0; t < n; ++t) {
          const std::size_t before = cut.size();
          if (reached[t]) clipTriangle(int(t), triangles[t], cut);
          first[t + 1] = first[t] + (reached[t] ? cut.size() - before : 1);
        }
      });
  out.resize(base + first[n]);
  std::size_t next = 0;
  for (std::size_t t = 0; t < n; ++t)
    for (std::size_t f = first[t]; reached[t] && f < first[t + 1]; ++f)
      out[base + f] = std::move(cut[next++]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      if (reached[t]) continue;
      ClipFragment& whole = out[base + first[t]];
      whole.element = int(t);
      whole.slab = slabs[t];
      whole.polygon = {triangles[t][0], triangles[t][1], triangles[t][2]};
    }
  });
}

void PlaneClipper::sectionTet(int element, const std::array<int, 4>& t,
                              std::vector<ClipFragment>& out) {
  const Eigen::Vector3d& p0 = mPoints[t[0]];
  if ((mPoints[t[1]] - p0).dot((mPoints[t[2]] - p0).cross(mPoints[t[3]] - p0)) <= 0)
    ++mStats.invertedTets;
  Support tet;
  tet.ids = t;
  std::sort(tet.ids.begin(), tet.ids.end());
  tet.n = 4;
  for (int axis = 0; axis < 3; ++axis) {
    double lo = mPoints[t[0]][axis], hi = lo;
    for (int v : t) lo = std::min(lo, mPoints[v][axis]), hi = std::max(hi, mPoints[v][axis]);
    const std::vector<double>& planes = mPlanes[axis];
    for (int j = int(std::upper_bound(planes.begin(), planes.end(), lo) - planes.begin());
         j < int(planes.size()) && planes[j] <= hi; ++j) {
      // Vertices sorted by sign (stable), with the parity of that permutation.
      std::array<int, 4> q{0, 1, 2, 3}, s;
      for (int k = 0; k < 4; ++k) s[k] = signOf(mPoints[t[k]][axis] - planes[j]);
      bool odd = false;
      for (int i = 1; i < 4; ++i)
        for (int k = i; k > 0 && s[q[k - 1]] > s[q[k]]; --k) std::swap(q[k - 1], q[k]), odd = !odd;
      std::array<int, 4> ss{s[q[0]], s[q[1]], s[q[2]], s[q[3]]};
      auto X = [&](int i, int k) {
        Support e;
        e.ids[0] = std::min(t[q[i]], t[q[k]]);
        e.ids[1] = std::max(t[q[i]], t[q[k]]);
        e.n = 2;
        return crossing(e, axis, j);
      };
      auto V = [&](int i) { return t[q[i]]; };
      Polygon poly;
      ClipFragment proto;
      proto.element = element;
      proto.sectionAxis = axis;
      proto.sectionPlane = j;
      Support inside = tet;
      inside.planes[inside.m++] = planeCode(axis, j);
      using P = std::array<int, 4>;
      if (ss == P{-1, 1, 1, 1})
        poly.v = std::vector<int>{X(0, 1), X(0, 2), X(0, 3)};
      else if (ss == P{-1, -1, -1, 1})
        poly.v = std::vector<int>{X(0, 3), X(1, 3), X(2, 3)};
      else if (ss == P{-1, -1, 1, 1})
        poly.v = std::vector<int>{X(0, 2), X(0, 3), X(1, 3), X(1, 2)};
      else if (ss == P{-1, 0, 1, 1})
        poly.v = std::vector<int>{V(1), X(0, 2), X(0, 3)};
      else if (ss == P{-1, -1, 0, 1})
        poly.v = std::vector<int>{X(0, 3), X(1, 3), V(2)};
      else if (ss == P{-1, 0, 0, 1})
        poly.v = std::vector<int>{V(1), V(2), X(0, 3)};
      else if (ss == P{-1, 0, 0, 0}) {
        poly.v = std::vector<int>{V(1), V(2), V(3)};
        proto.faceInPlane = true;
        proto.face = {V(1), V(2), V(3)};
        std::sort(proto.face.begin(), proto.face.end());
        inside.ids = {proto.face[0], proto.face[1], proto.face[2], -1};
        inside.n = 3;
        inside.m = 0;
        inside.planes = {-1, -1, -1};
      } else {
        continue;
      }
      if (odd) std::reverse(poly.v.begin(), poly.v.end());
      // Each edge lies in the simplex spanned by its ends' supports: an input edge (lying on
      // the plane) or a face of the tet (crossing it).
      for (std::size_t i = 0; i < poly.v.size(); ++i) {
        const ClipVertex &a = mVertices[poly.v[i]], &b = mVertices[poly.v[(i + 1) % poly.v.size()]];
        Support e;
        for (const auto* x : {&a, &b})
          for (int id : x->source)
            if (id >= 0 && std::find(e.ids.begin(), e.ids.begin() + e.n, id) == e.ids.begin() + e.n)
              e.ids[e.n++] = id;
        std::sort(e.ids.begin(), e.ids.begin() + e.n);
        if (e.n == 3 && !proto.faceInPlane) e.planes[e.m++] = planeCode(axis, j);
        poly.edge.push_back(e);
      }
      clipPolygon(std::move(poly), inside, proto, 0, out);
    }
  }
}

ClipResult clipTriangles(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<std::array<int, 3>>& triangles,
                         const std::array<std::vector<double>, 3>& planes) {
  PlaneClipper clipper(points, planes);
  ClipResult result;
  clipper.clipSurface(triangles, result.fragments);
  static_cast<ClipStats&>(result) = clipper.stats();
  result.vertices = clipper.takeVertices();
  return result;
}

Eigen::Vector3d mapVertex(const ClipVertex& vertex, const std::vector<Eigen::Vector3d>& space) {
  if (vertex.source[1] < 0) return space[vertex.source[0]];
  Eigen::Vector3d p = vertex.weight[0] * space[vertex.source[0]];
  for (int k = 1; k < 4; ++k)
    if (vertex.source[k] >= 0) p += vertex.weight[k] * space[vertex.source[k]];
  return p;
}

void fanFragment(const std::vector<int>& polygon, const std::vector<ClipVertex>& vertices,
                 std::vector<std::array<int, 3>>& out) {
  const std::size_t n = polygon.size();
  if (n < 3) return;
  auto flat = [&](int a, int b, int c) {
    const Eigen::Vector3d& p = vertices[a].point;
    return (vertices[b].point - p).cross(vertices[c].point - p).squaredNorm() == 0;
  };
  std::size_t apex = 0;
  if (n > 3)
    for (std::size_t k = 0; k < n; ++k) {
      bool ok = true;
      for (std::size_t i = 1; ok && i + 1 < n; ++i)
        ok = !flat(polygon[k], polygon[(k + i) % n], polygon[(k + i + 1) % n]);
      if (ok) {
        apex = k;
        break;
      }
    }
  for (std::size_t i = 1; i + 1 < n; ++i)
    out.push_back({polygon[apex], polygon[(apex + i) % n], polygon[(apex + i + 1) % n]});
}

}  // namespace polyfab::mapping::detail
