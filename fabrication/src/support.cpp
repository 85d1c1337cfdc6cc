// Support estimate with Embree rays: one device per estimator, one scene per call, both the
// shared RAII wrappers (polyfab/detail/embree_device.h).
#include <polyfab/detail/embree_device.h>
#include <polyfab/fabrication/orient.h>
#include <polyfab/io/error.h>

#include <cmath>
#include <limits>

namespace polyfab::fabrication {

namespace {

// A committed scene of one triangle geometry (the shared RAII scene).
class TriangleScene {
 public:
  TriangleScene(const mapping::detail::Device& device, const std::vector<Eigen::Vector3d>& points,
                const std::vector<std::array<int, 3>>& triangles)
      : mScene(device) {
    RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), points.size()));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             triangles.size()));
    if (v && t) {
      for (std::size_t i = 0; i < points.size(); ++i)
        for (int a = 0; a < 3; ++a) v[3 * i + a] = float(points[i][a]);
      for (std::size_t i = 0; i < triangles.size(); ++i)
        for (int a = 0; a < 3; ++a) t[3 * i + a] = unsigned(triangles[i][a]);
    }
    // A few rays per triangle follow, so the build is most of the cost on large pieces: the fast
    // (Morton) build of a compact tree (indices, not copies: less memory to fault in), on every
    // thread. A 2.4 M-triangle piece: 3.4 s -> about 1 s. Ray hit distances do not depend on the
    // tree (unlike the mapping's nearest-point ties), so neither does the estimate.
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_LOW);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(mScene.get(), geometry);
    rtcReleaseGeometry(geometry);
    rtcSetSceneFlags(mScene.get(), RTC_SCENE_FLAG_COMPACT);
    rtcCommitScene(mScene.get());
    device.check("building the support scene");
  }

  /// Distance from @a origin along the unit @a direction to the surface, or infinity.
  double distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                  double tnear) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit hit{};
    hit.ray.org_x = float(origin.x());
    hit.ray.org_y = float(origin.y());
    hit.ray.org_z = float(origin.z());
    hit.ray.dir_x = float(direction.x());
    hit.ray.dir_y = float(direction.y());
    hit.ray.dir_z = float(direction.z());
    hit.ray.tnear = float(tnear);
    hit.ray.tfar = std::numeric_limits<float>::infinity();
    hit.ray.mask = ~0u;
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(mScene.get(), &context, &hit);
    return hit.hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : double(hit.ray.tfar);
  }

 private:
  mapping::detail::Scene mScene;
};

}  // namespace

struct SupportEstimator::Impl {
  mapping::detail::Device device;
};

SupportEstimator::SupportEstimator() : mImpl(std::make_unique<Impl>()) {}

SupportEstimator::~SupportEstimator() = default;

Support SupportEstimator::estimate(const std::vector<Eigen::Vector3d>& posed,
                                   const std::vector<std::array<int, 3>>& triangles,
                                   const SupportOptions& options) const {
  return SupportScene(*this, posed, triangles).estimate(Pose{}, options);
}

struct SupportScene::Impl {
  const std::vector<Eigen::Vector3d>& points;
  const std::vector<std::array<int, 3>>& triangles;
  TriangleScene scene;
  double tnear = 0;
};

SupportScene::SupportScene(const SupportEstimator& estimator,
                           const std::vector<Eigen::Vector3d>& points,
                           const std::vector<std::array<int, 3>>& triangles)
    : mImpl(new Impl{points, triangles, TriangleScene(estimator.impl().device, points, triangles),
                     0}) {
  double extent = 0;
  for (const auto& p : points) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  mImpl->tnear = 1e-6 * std::max(extent, 1.0);
}

SupportScene::~SupportScene() = default;

Support SupportScene::estimate(const Pose& pose, const SupportOptions& options) const {
  Support support;
  const double limit = std::sin(options.overhangDegrees * M_PI / 180);
  // Straight down in the pose, in the scene's (unposed) coordinates.
  const Eigen::Vector3d down = pose.rotation.transpose() * -Eigen::Vector3d::UnitZ();
  const auto& pts = mImpl->points;
  for (const auto& t : mImpl->triangles) {
    const Eigen::Vector3d a = pose.apply(pts[t[0]]), b = pose.apply(pts[t[1]]),
                          c = pose.apply(pts[t[2]]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double doubleArea = n.norm();
    if (doubleArea == 0 || -n.z() / doubleArea <= limit) continue;
    if (std::max({a.z(), b.z(), c.z()}) <= options.bedTolerance) continue;
    const Eigen::Vector3d centroid = (a + b + c) / 3;
    const Eigen::Vector3d origin = (pts[t[0]] + pts[t[1]] + pts[t[2]]) / 3;
    const double height = std::min(centroid.z(), mImpl->scene.distance(origin, down, mImpl->tnear));
    support.area += doubleArea / 2;
    support.volume += (-n.z() / 2) * std::max(height, 0.0);
    ++support.faces;
  }
  return support;
}

}  // namespace polyfab::fabrication
