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
    // thread. A 2.4 M-triangle piece: 3.4 s -> about 1 s. The scene's own quality too: with the
    // geometry's alone Embree still built the scene's tree at medium quality (10 k triangles
    // on one thread 1.6 -> 0.7 ms). Ray hit distances do not depend on the tree (unlike the
    // mapping's nearest-point ties), so neither does the estimate.
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_LOW);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(mScene.get(), geometry);
    rtcReleaseGeometry(geometry);
    rtcSetSceneFlags(mScene.get(), RTC_SCENE_FLAG_COMPACT);
    rtcSetSceneBuildQuality(mScene.get(), RTC_BUILD_QUALITY_LOW);
    rtcCommitScene(mScene.get());
    device.check("building the support scene");
  }

  /// Distance from each of @a origins along the unit @a direction to the surface, or infinity:
  /// one stream of parallel rays, marked coherent (Embree's stream API), into @a out.
  void distances(const std::vector<Eigen::Vector3d>& origins, const Eigen::Vector3d& direction,
                 double tnear, std::vector<double>& out) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    std::vector<RTCRayHit> hits(origins.size());
    for (std::size_t i = 0; i < origins.size(); ++i) {
      RTCRayHit& hit = hits[i];
      hit = RTCRayHit{};
      hit.ray.org_x = float(origins[i].x());
      hit.ray.org_y = float(origins[i].y());
      hit.ray.org_z = float(origins[i].z());
      hit.ray.dir_x = float(direction.x());
      hit.ray.dir_y = float(direction.y());
      hit.ray.dir_z = float(direction.z());
      hit.ray.tnear = float(tnear);
      hit.ray.tfar = std::numeric_limits<float>::infinity();
      hit.ray.mask = ~0u;
      hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    }
    if (!hits.empty())
      rtcIntersect1M(mScene.get(), &context, hits.data(), unsigned(hits.size()), sizeof(RTCRayHit));
    out.resize(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i)
      out[i] = hits[i].hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : double(hits[i].ray.tfar);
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
  // Per triangle, unposed: (b - a) x (c - a), its norm and the centroid (the ray origin).
  std::vector<Eigen::Vector3d> normals, centroids;
  std::vector<double> doubleAreas;
};

SupportScene::SupportScene(const SupportEstimator& estimator,
                           const std::vector<Eigen::Vector3d>& points,
                           const std::vector<std::array<int, 3>>& triangles)
    : mImpl(new Impl{points,
                     triangles,
                     TriangleScene(estimator.impl().device, points, triangles),
                     0,
                     {},
                     {},
                     {}}) {
  double extent = 0;
  for (const auto& p : points) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  mImpl->tnear = 1e-6 * std::max(extent, 1.0);
  mImpl->normals.resize(triangles.size());
  mImpl->centroids.resize(triangles.size());
  mImpl->doubleAreas.resize(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    mImpl->normals[i] = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    mImpl->doubleAreas[i] = mImpl->normals[i].norm();
    mImpl->centroids[i] = (points[t[0]] + points[t[1]] + points[t[2]]) / 3;
  }
}

SupportScene::~SupportScene() = default;

Support SupportScene::estimate(const Pose& pose, const SupportOptions& options) const {
  Support support;
  const double limit = std::sin(options.overhangDegrees * M_PI / 180);
  // Straight down in the pose, in the scene's (unposed) coordinates; heights in the pose are
  // up . p + lift, and a posed normal's z is up . n.
  const Eigen::Vector3d up = pose.rotation.row(2).transpose();
  const Eigen::Vector3d down = -up;
  const double lift = pose.translation.z();
  const Impl& m = *mImpl;
  std::vector<double> z(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) z[i] = up.dot(m.points[i]) + lift;
  // The faces that need support: facing down more steeply than the limit, not on the bed.
  std::vector<std::size_t> faces;
  std::vector<Eigen::Vector3d> origins;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const double doubleArea = m.doubleAreas[i];
    if (doubleArea == 0 || -up.dot(m.normals[i]) / doubleArea <= limit) continue;
    if (std::max({z[std::size_t(t[0])], z[std::size_t(t[1])], z[std::size_t(t[2])]}) <=
        options.bedTolerance)
      continue;
    faces.push_back(i);
    origins.push_back(m.centroids[i]);
  }
  std::vector<double> below;
  m.scene.distances(origins, down, m.tnear, below);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const std::size_t i = faces[k];
    const double centroid = up.dot(m.centroids[i]) + lift;
    const double height = std::min(centroid, below[k]);
    support.area += m.doubleAreas[i] / 2;
    support.volume += (-up.dot(m.normals[i]) / 2) * std::max(height, 0.0);
    ++support.faces;
  }
  return support;
}

}  // namespace polyfab::fabrication
