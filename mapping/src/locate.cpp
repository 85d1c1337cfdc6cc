#include <polyfab/mapping/locate.h>
#include <polyfab/io/error.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <polyfab/detail/embree_device.h>
#include "point_query.h"

namespace polyfab::mapping {

using detail::offerCandidate;
using detail::radiusAbove;
using detail::runPointQuery;
using detail::surfaceCallback;
using detail::SurfaceQuery;

namespace {

using Eigen::Vector3d;
using Eigen::Vector4d;

constexpr double kInf = std::numeric_limits<double>::infinity();

float floorFloat(double x) {
  float f = static_cast<float>(x);
  return double(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

float ceilFloat(double x) {
  float f = static_cast<float>(x);
  return double(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// Closest point on segment a-b: weight of b.
double segmentParameter(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  Vector3d ab = b - a;
  double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return 0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

double extentOf(const std::vector<Vector3d>& points) {
  auto [lo, hi] =
      std::pair<Vector3d, Vector3d>(Vector3d::Constant(kInf), Vector3d::Constant(-kInf));
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return points.empty() ? 1.0 : std::max(1.0, (hi - lo).maxCoeff());
}

template <typename HitT, typename LocateOne>
std::vector<HitT> locateAll(const std::vector<Vector3d>& points, const LocateOne& one) {
  std::vector<HitT> hits(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) hits[i] = one(points[i]);
                    });
  return hits;
}

}  // namespace

Vector3d closestPointBarycentric(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                 const Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double sum = va + vb + vc;
  if (sum > 0 && std::isfinite(sum)) {
    const double v = vb / sum, w = vc / sum;
    return {1 - v - w, v, w};
  }
  // Degenerate (collinear) triangle: the closest of its three edges.
  Vector3d best(1, 0, 0);
  double bestD2 = kInf;
  const Vector3d* corner[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const int i = e, j = (e + 1) % 3;
    const double t = segmentParameter(p, *corner[i], *corner[j]);
    const double d2e = (p - ((1 - t) * *corner[i] + t * *corner[j])).squaredNorm();
    if (d2e < bestD2) {
      bestD2 = d2e;
      best.setZero();
      best[i] = 1 - t;
      best[j] = t;
    }
  }
  return best;
}

namespace {

// The query-independent part of tetBarycentric(), kept per tet by VolumeLocator (the same
// arithmetic, so the same weights to the bit).
struct TetFrame {
  Vector3d a, ab, ac, ad, normal;  // normal = ac x ad
  double det = 0;
  bool valid = false;  // not degenerate
};

TetFrame tetFrame(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  TetFrame f;
  f.a = a;
  f.ab = b - a;
  f.ac = c - a;
  f.ad = d - a;
  f.normal = f.ac.cross(f.ad);
  f.det = f.ab.dot(f.normal);
  const double scale = f.ab.norm() * f.ac.norm() * f.ad.norm();
  f.valid = std::abs(f.det) > 1e-14 * scale;
  return f;
}

Vector4d frameBarycentric(const TetFrame& f, const Vector3d& p) {
  const Vector3d ap = p - f.a;
  const double wb = ap.dot(f.normal) / f.det;
  const double wc = f.ab.dot(ap.cross(f.ad)) / f.det;
  const double wd = f.ab.dot(f.ac.cross(ap)) / f.det;
  return Vector4d(1 - wb - wc - wd, wb, wc, wd);
}

}  // namespace

bool tetBarycentric(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c,
                    const Vector3d& d, Vector4d& weights) {
  const TetFrame f = tetFrame(a, b, c, d);
  if (!f.valid) return false;
  weights = frameBarycentric(f, p);
  return true;
}

// ---------------------------------------------------------------------------------------------
// SurfaceLocator

struct SurfaceLocator::Impl {
  detail::Device device;
  detail::Scene scene{device};
  std::vector<Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  double extent = 1;
};

namespace {}  // namespace

SurfaceLocator::SurfaceLocator(const std::vector<Vector3d>& points,
                               const std::vector<std::array<int, 3>>& triangles)
    : mImpl(std::make_unique<Impl>()) {
  Impl& m = *mImpl;
  m.points = points;
  m.triangles = triangles;
  m.extent = extentOf(points);
  for (const auto& t : triangles)
    for (int v : t)
      if (v < 0 || std::size_t(v) >= points.size())
        throw GeometryError("SurfaceLocator: triangle vertex " + std::to_string(v) +
                            " out of range");
  RTCGeometry geom = rtcNewGeometry(m.device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  m.device.check("rtcNewGeometry(triangle)");
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), points.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  if (!vb || !ib) {
    rtcReleaseGeometry(geom);
    m.device.check("rtcSetNewGeometryBuffer");
    throw GeometryError("SurfaceLocator: Embree could not allocate buffers");
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(points[i][k]);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(triangles[i][k]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.scene.get(), geom);
  rtcReleaseGeometry(geom);
  detail::commitScene(m.scene.get());
  m.device.check("SurfaceLocator scene");
}

SurfaceLocator::~SurfaceLocator() = default;

SurfaceHit SurfaceLocator::locate(const Vector3d& point, double radius) const {
  const Impl& m = *mImpl;
  SurfaceQuery q{&m.points, &m.triangles, point};
  double r = radius > 0 ? radius : 1e-2;
  const double limit = 4 * m.extent + (point.cwiseAbs().maxCoeff());
  while (true) {
    runPointQuery(m.scene.get(), point, r, surfaceCallback, &q);
    if (q.triangle >= 0) break;
    if (r > limit || m.triangles.empty()) return {};
    r *= 16;
  }
  return {q.triangle, q.barycentric, std::sqrt(q.bestD2)};
}

std::vector<SurfaceHit> SurfaceLocator::locate(const std::vector<Vector3d>& points,
                                               double radius) const {
  return locateAll<SurfaceHit>(points, [&](const Vector3d& p) { return locate(p, radius); });
}

// ---------------------------------------------------------------------------------------------
// VolumeLocator

struct VolumeLocator::Impl {
  detail::Device device;
  detail::Scene scene{device};
  std::vector<Vector3d> points;
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<float, 6>> bounds;
  std::vector<TetFrame> frames;
  double extent = 1;
};

namespace {

struct TetQuery {
  const VolumeLocator::Impl* impl;
  Vector3d p;
  double tolerance = 1e-9;
  bool nearest = false;  // second pass: nearest tet instead of a containing one
  int tet = -1;
  Vector4d barycentric = Vector4d::Zero();
  double bestD2 = kInf;
};

void tetBounds(const RTCBoundsFunctionArguments* args) {
  const auto* m = static_cast<const VolumeLocator::Impl*>(args->geometryUserPtr);
  const auto& b = m->bounds[args->primID];
  RTCBounds* o = args->bounds_o;
  o->lower_x = b[0];
  o->lower_y = b[1];
  o->lower_z = b[2];
  o->upper_x = b[3];
  o->upper_y = b[4];
  o->upper_z = b[5];
}

bool tetCallback(RTCPointQueryFunctionArguments* args) {
  auto& q = *static_cast<TetQuery*>(args->userPtr);
  const int t = static_cast<int>(args->primID);
  const auto& tet = q.impl->tets[t];
  const auto& pts = q.impl->points;
  const Vector3d* v[4] = {&pts[tet[0]], &pts[tet[1]], &pts[tet[2]], &pts[tet[3]]};
  if (!q.nearest) {
    if (q.tet >= 0 && t > q.tet) return false;  // keep the smallest containing id
    const TetFrame& f = q.impl->frames[t];
    if (!f.valid) return false;
    const Vector4d w = frameBarycentric(f, q.p);
    if (w.minCoeff() >= -q.tolerance) {
      q.tet = t;
      q.barycentric = w;
      q.bestD2 = 0;
    }
    return false;
  }
  // Nearest tet: the closest of its four faces (works for degenerate tets too).
  double best = kInf;
  Vector4d bestW = Vector4d::Zero();
  for (int opposite = 0; opposite < 4; ++opposite) {
    int ids[3], n = 0;
    for (int k = 0; k < 4; ++k)
      if (k != opposite) ids[n++] = k;
    const Vector3d w = closestPointBarycentric(q.p, *v[ids[0]], *v[ids[1]], *v[ids[2]]);
    const Vector3d c = w[0] * *v[ids[0]] + w[1] * *v[ids[1]] + w[2] * *v[ids[2]];
    const double d2 = (q.p - c).squaredNorm();
    if (d2 < best) {
      best = d2;
      bestW.setZero();
      for (int k = 0; k < 3; ++k) bestW[ids[k]] = w[k];
    }
  }
  return offerCandidate(args, best, t, bestW, q.bestD2, q.tet, q.barycentric);
}

}  // namespace

VolumeLocator::VolumeLocator(const std::vector<Vector3d>& points,
                             const std::vector<std::array<int, 4>>& tets)
    : mImpl(std::make_unique<Impl>()) {
  Impl& m = *mImpl;
  m.points = points;
  m.tets = tets;
  m.extent = extentOf(points);
  m.bounds.resize(tets.size());
  for (std::size_t i = 0; i < tets.size(); ++i) {
    Vector3d lo = Vector3d::Constant(kInf), hi = Vector3d::Constant(-kInf);
    for (int v : tets[i]) {
      if (v < 0 || std::size_t(v) >= points.size())
        throw GeometryError("VolumeLocator: tet vertex " + std::to_string(v) + " out of range");
      lo = lo.cwiseMin(points[v]);
      hi = hi.cwiseMax(points[v]);
    }
    for (int k = 0; k < 3; ++k) {
      m.bounds[i][k] = floorFloat(lo[k]);
      m.bounds[i][3 + k] = ceilFloat(hi[k]);
    }
  }
  m.frames.resize(tets.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tets.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const auto& t = tets[i];
                        m.frames[i] =
                            tetFrame(points[t[0]], points[t[1]], points[t[2]], points[t[3]]);
                      }
                    });
  RTCGeometry geom = rtcNewGeometry(m.device.get(), RTC_GEOMETRY_TYPE_USER);
  m.device.check("rtcNewGeometry(user)");
  rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(tets.size()));
  rtcSetGeometryUserData(geom, &m);
  rtcSetGeometryBoundsFunction(geom, tetBounds, &m);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.scene.get(), geom);
  rtcReleaseGeometry(geom);
  detail::commitScene(m.scene.get());
  m.device.check("VolumeLocator scene");
}

VolumeLocator::~VolumeLocator() = default;

TetHit VolumeLocator::locate(const Vector3d& point, double tolerance) const {
  const Impl& m = *mImpl;
  TetQuery q{&m, point, tolerance};
  auto run = [&](double r) { runPointQuery(m.scene.get(), point, r, tetCallback, &q); };

  // Float rounding of the query point: a small radius keeps tets whose bounds touch it.
  const double eps = 1e-6 * (1 + point.cwiseAbs().maxCoeff());
  run(eps);
  if (q.tet >= 0) return {q.tet, q.barycentric, true, 0};
  if (m.tets.empty()) return {};
  q.nearest = true;
  q.bestD2 = kInf;
  const double limit = 4 * m.extent + point.cwiseAbs().maxCoeff();
  for (double r = std::max(eps, 1e-2 * m.extent); q.tet < 0; r *= 16) {
    run(r);
    if (r > limit) break;
  }
  if (q.tet < 0) return {};
  return {q.tet, q.barycentric, false, std::sqrt(q.bestD2)};
}

std::vector<TetHit> VolumeLocator::locate(const std::vector<Vector3d>& points,
                                          double tolerance) const {
  return locateAll<TetHit>(points, [&](const Vector3d& p) { return locate(p, tolerance); });
}

}  // namespace polyfab::mapping
