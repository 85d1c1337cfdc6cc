#pragma once
// The closest-point machinery of SurfaceLocator (private to the mapping module; the mapping
// benchmark runs the very same callback in a bare rtcPointQuery loop as the mapping's ceiling).

#include <embree3/rtcore.h>
#include <polyfab/mapping/locate.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace polyfab::mapping::detail {

/// A float radius no smaller than d (the next float above float(d)), so that Embree never culls
/// the primitive at distance d. Equal to std::nextafter(float(d), inf), without the libm call for
/// positive finite radii.
inline float radiusAbove(double d) {
  const float r = static_cast<float>(d);
  if (!(r > 0) || r == std::numeric_limits<float>::infinity())
    return std::nextafter(r, std::numeric_limits<float>::infinity());
  std::uint32_t bits;
  std::memcpy(&bits, &r, sizeof bits);
  ++bits;  // non-negative finite floats are ordered like their bit patterns
  float next;
  std::memcpy(&next, &bits, sizeof next);
  return next;
}

// Offer a candidate at squared distance d2 to a closest-point search: accepted when within the
// query radius and closer (ties: smaller id); an accepted candidate shrinks the radius.
template <typename WeightsT>
inline bool offerCandidate(RTCPointQueryFunctionArguments* args, double d2, int id,
                           const WeightsT& weights, double& bestD2, int& bestId,
                           WeightsT& bestWeights) {
  const double radius = args->query->radius;
  if (d2 > radius * radius) return false;
  if (!(d2 < bestD2 || (d2 == bestD2 && id < bestId))) return false;
  bestD2 = d2;
  bestId = id;
  bestWeights = weights;
  const float r = radiusAbove(std::sqrt(d2));
  if (r >= args->query->radius) return false;
  args->query->radius = r;
  return true;
}

inline void runPointQuery(RTCScene scene, const Eigen::Vector3d& point, double radius,
                          RTCPointQueryFunction callback, void* user) {
  RTCPointQuery query;
  query.x = static_cast<float>(point.x());
  query.y = static_cast<float>(point.y());
  query.z = static_cast<float>(point.z());
  query.radius = radiusAbove(radius);
  query.time = 0;
  RTCPointQueryContext context;  // one per call: queries run on many threads
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene, &query, &context, callback, user);
}

/// One closest-point query on a triangle surface (double precision distances).
struct SurfaceQuery {
  const std::vector<Eigen::Vector3d>* points;
  const std::vector<std::array<int, 3>>* triangles;
  Eigen::Vector3d p;
  double bestD2 = std::numeric_limits<double>::infinity();
  int triangle = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

inline bool surfaceCallback(RTCPointQueryFunctionArguments* args) {
  auto& q = *static_cast<SurfaceQuery*>(args->userPtr);
  const int t = static_cast<int>(args->primID);
  const auto& tri = (*q.triangles)[t];
  const auto& pts = *q.points;
  const Eigen::Vector3d& a = pts[tri[0]];
  const Eigen::Vector3d& b = pts[tri[1]];
  const Eigen::Vector3d& c = pts[tri[2]];
  const Eigen::Vector3d w = closestPointBarycentric(q.p, a, b, c);
  const double d2 = (q.p - (w[0] * a + w[1] * b + w[2] * c)).squaredNorm();
  return offerCandidate(args, d2, t, w, q.bestD2, q.triangle, q.barycentric);
}

}  // namespace polyfab::mapping::detail
