// The ray caster of render.h: Embree primary rays on a supersampled grid, headlight + ambient
// occlusion, outlines where the visible mesh changes. Every subpixel is computed on its own from
// a fixed pattern, so the image does not depend on the thread count.
#include <polyfab/detail/embree_device.h>
#include <polyfab/io/error.h>
#include <polyfab/output/render.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace polyfab::output {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A pinhole camera fitted to a box: rays leave mEye along mForward + tx * mRight + ty * mUp.
struct Camera {
  Eigen::Vector3f eye, forward, right, up;
  float centerX = 0, centerY = 0;       ///< view-plane offset that centres the fitted box
  float halfWidth = 1, halfHeight = 1;  ///< view-plane half extents (tangent units)

  Eigen::Vector3f direction(float ndcX, float ndcY) const {
    const float tx = centerX + ndcX * halfWidth, ty = centerY + ndcY * halfHeight;
    return (forward + tx * right + ty * up).normalized();
  }
};

/// Fit the box [lo, hi] (already relative to its centre) into the view: the camera distance
/// comes from the vertical field of view, then the view plane is shifted and scaled so that the
/// projected box fills the image minus the margin.
Camera fitCamera(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const RenderOptions& o) {
  const double az = o.azimuth * kPi / 180, el = o.elevation * kPi / 180;
  const Eigen::Vector3f toEye(float(std::cos(el) * std::sin(az)), float(std::sin(el)),
                              float(std::cos(el) * std::cos(az)));
  Camera cam;
  cam.forward = -toEye;
  cam.right = cam.forward.cross(Eigen::Vector3f::UnitY()).normalized();
  cam.up = cam.right.cross(cam.forward);
  const float tanV = float(std::tan(o.fieldOfView * kPi / 360));
  const float aspect = float(o.width) / float(o.height);
  const float tanH = tanV * aspect;
  std::array<Eigen::Vector3f, 8> corners;
  for (int i = 0; i < 8; ++i)
    corners[i] =
        Eigen::Vector3f(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  float distance = 0;
  for (const auto& c : corners) {
    const float x = c.dot(cam.right), y = c.dot(cam.up), z = c.dot(toEye);
    distance = std::max({distance, z + std::abs(x) / tanH, z + std::abs(y) / tanV});
  }
  const float diagonal = (hi - lo).norm();
  distance = std::max(distance, 1e-3f * diagonal + 1e-6f);
  cam.eye = distance * toEye;
  float x0 = std::numeric_limits<float>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& c : corners) {
    const float depth = std::max(distance - c.dot(toEye), 1e-6f);
    const float x = c.dot(cam.right) / depth, y = c.dot(cam.up) / depth;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  cam.centerX = 0.5f * (x0 + x1);
  cam.centerY = 0.5f * (y0 + y1);
  const float fill = float(std::max(1 - 2 * o.margin, 0.05));
  cam.halfHeight = std::max({0.5f * (y1 - y0), 0.5f * (x1 - x0) / aspect, 1e-6f}) / fill;
  cam.halfWidth = cam.halfHeight * aspect;
  return cam;
}

/// A 32-bit integer hash (lowbias32), the source of the per-subpixel occlusion pattern.
std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

float unitFloat(std::uint32_t bits) { return float(bits >> 8) * (1.0f / 16777216.0f); }

/// What a primary ray hit: a mesh index (-1 = background), its triangle and distance.
struct Hit {
  int mesh = -1;
  int triangle = 0;
  float t = 0;
};

void validate(const RenderScene& scene, const RenderOptions& o) {
  auto bad = [](const std::string& what, const std::string& fix) {
    throw InputError("", 0, what, fix);
  };
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    bad("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
            " is out of range",
        "use a width and height between 1 and 16384");
  if (o.supersampling < 1 || o.supersampling > 8)
    bad("supersampling " + std::to_string(o.supersampling) + " is out of range",
        "use 1 to 8 subpixels per side");
  if (o.occlusionRays < 0 || o.occlusionRays > 1024)
    bad("occlusion rays " + std::to_string(o.occlusionRays) + " is out of range", "use 0 to 1024");
  if (!(o.fieldOfView > 1 && o.fieldOfView < 170) || !(std::abs(o.elevation) <= 89.9))
    bad("field of view or elevation out of range",
        "use a field of view of 1..170 degrees and an elevation of -89..89");
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const RenderMesh& mesh = scene.meshes[m];
    if (!mesh.interfaceFaces.empty() && mesh.interfaceFaces.size() != mesh.triangles.size())
      bad("render mesh " + std::to_string(m) + " has " +
              std::to_string(mesh.interfaceFaces.size()) + " interface flags for " +
              std::to_string(mesh.triangles.size()) + " triangles",
          "give one flag per triangle or none");
    for (const auto& tri : mesh.triangles)
      for (int v : tri)
        if (v < 0 || std::size_t(v) >= mesh.points.size())
          bad("render mesh " + std::to_string(m) + " refers to point " + std::to_string(v) +
                  " of " + std::to_string(mesh.points.size()),
              "");
    for (const auto& p : mesh.points)
      if (!p.allFinite()) bad("render mesh " + std::to_string(m) + " has a non-finite point", "");
  }
}

}  // namespace

namespace {

/// The meshes as one Embree scene, vertices relative to @a center (float precision). Returns
/// the scene mesh of every Embree geometry id.
std::vector<int> buildScene(const RenderScene& scene, const Eigen::Vector3d& center,
                            mapping::detail::Device& device, mapping::detail::Scene& rtScene) {
  rtcSetSceneFlags(rtScene.get(), RTC_SCENE_FLAG_ROBUST);
  std::vector<int> meshOfGeometry;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const RenderMesh& mesh = scene.meshes[m];
    if (mesh.triangles.empty()) continue;
    RTCGeometry geom = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    device.check("rtcNewGeometry");
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.points.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    if (!vertices || !indices) {
      rtcReleaseGeometry(geom);
      device.check("rtcSetNewGeometryBuffer");
      throw GeometryError("Embree could not allocate the render buffers");
    }
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = float(mesh.points[i][k] - center[k]);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) indices[3 * t + k] = unsigned(mesh.triangles[t][k]);
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(rtScene.get(), geom);
    rtcReleaseGeometry(geom);
    device.check("rtcAttachGeometry");
    if (meshOfGeometry.size() <= id) meshOfGeometry.resize(id + 1, -1);
    meshOfGeometry[id] = int(m);
  }
  mapping::detail::commitScene(rtScene.get());
  device.check("rtcCommitScene");

  return meshOfGeometry;
}

/// Fraction of @a rays cosine-weighted hemisphere rays from @a p around @a normal that escape
/// within @a radius (ambient occlusion; a rotated Fibonacci lattice per subpixel @a seed).
float openness(RTCScene rtScene, RTCIntersectContext& context, const Eigen::Vector3f& p,
               const Eigen::Vector3f& normal, std::uint32_t seed, int rays, float radius) {
  // Orthonormal basis around the normal (Duff et al. 2017).
  const float s = std::copysign(1.0f, normal.z());
  const float q = -1.0f / (s + normal.z());
  const float bxy = normal.x() * normal.y() * q;
  const Eigen::Vector3f t1(1 + s * normal.x() * normal.x() * q, s * bxy, -s * normal.x());
  const Eigen::Vector3f t2(bxy, s + normal.y() * normal.y() * q, -normal.y());
  const float r1 = unitFloat(seed), r2 = unitFloat(hash32(seed));
  int blocked = 0;
  for (int k = 0; k < rays; ++k) {
    // A rotated Fibonacci lattice, cosine-weighted on the hemisphere.
    float u1 = (float(k) + 0.5f) / float(rays) + r1;
    float u2 = float(k) * 0.61803398875f + r2;
    u1 -= std::floor(u1), u2 -= std::floor(u2);
    const float rr = std::sqrt(u1), phi = float(2 * kPi) * u2;
    const Eigen::Vector3f dir = rr * std::cos(phi) * t1 + rr * std::sin(phi) * t2 +
                                std::sqrt(std::max(0.0f, 1 - u1)) * normal;
    RTCRay ray{};
    ray.org_x = p.x(), ray.org_y = p.y(), ray.org_z = p.z();
    ray.dir_x = dir.x(), ray.dir_y = dir.y(), ray.dir_z = dir.z();
    ray.tnear = 0;
    ray.tfar = radius;
    ray.mask = 0xFFFFFFFFu;
    rtcOccluded1(rtScene, &context, &ray);
    if (ray.tfar < 0) ++blocked;
  }
  return 1 - float(blocked) / float(rays);
}

/// Primary hit of every subpixel of a (sw x sh) grid.
template <class DirectionF>
std::vector<Hit> primaryHits(RTCScene rtScene, const std::vector<int>& meshOfGeometry,
                             const Camera& cam, int sw, int sh, const DirectionF& subDirection) {
  std::vector<Hit> hits(std::size_t(sw) * sh);
  tbb::parallel_for(tbb::blocked_range<int>(0, sh, 8), [&](const tbb::blocked_range<int>& rows) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (int sy = rows.begin(); sy < rows.end(); ++sy)
      for (int sx = 0; sx < sw; ++sx) {
        const Eigen::Vector3f d = subDirection(sx, sy);
        RTCRayHit rh{};
        rh.ray.org_x = cam.eye.x(), rh.ray.org_y = cam.eye.y(), rh.ray.org_z = cam.eye.z();
        rh.ray.dir_x = d.x(), rh.ray.dir_y = d.y(), rh.ray.dir_z = d.z();
        rh.ray.tnear = 0;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtScene, &context, &rh);
        Hit& h = hits[std::size_t(sy) * sw + sx];
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
          h.mesh = meshOfGeometry[rh.hit.geomID];
          h.triangle = int(rh.hit.primID);
          h.t = rh.ray.tfar;
        }
      }
  });

  return hits;
}

}  // namespace

Image render(const RenderScene& scene, const RenderOptions& o) {
  validate(scene, o);
  Image image(o.width, o.height, o.background);

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const auto& mesh : scene.meshes)
    for (const auto& tri : mesh.triangles)
      for (int v : tri) lo = lo.cwiseMin(mesh.points[v]), hi = hi.cwiseMax(mesh.points[v]);
  if (!(lo.array() <= hi.array()).all()) return image;  // nothing to draw
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  float diagonal = float((hi - lo).norm());
  if (!(diagonal > 0)) diagonal = 1;

  // Embree scene, vertices relative to the box centre (float precision).
  mapping::detail::Device device;
  mapping::detail::Scene rtScene(device);
  const std::vector<int> meshOfGeometry = buildScene(scene, center, device, rtScene);

  const Camera cam = fitCamera((lo - center).cast<float>(), (hi - center).cast<float>(), o);
  const int n = o.supersampling;
  const int sw = o.width * n, sh = o.height * n;
  auto subDirection = [&](int sx, int sy) {
    // Subpixel centres of an n x n grid inside each pixel.
    const float ndcX = 2 * (float(sx) + 0.5f) / float(sw) - 1;
    const float ndcY = 1 - 2 * (float(sy) + 0.5f) / float(sh);
    return cam.direction(ndcX, ndcY);
  };

  // Pass 1: primary hits of every subpixel.
  const std::vector<Hit> hits =
      primaryHits(rtScene.get(), meshOfGeometry, cam, sw, sh, subDirection);

  // Pass 2: shade the subpixels and average them per pixel.
  const float eps = 1e-4f * diagonal;
  const float radius = float(o.occlusionRadius) * diagonal;
  const int rays = o.occlusionRays;
  const Eigen::Vector3f lineColor(0.12f, 0.12f, 0.14f);
  auto meshAt = [&](int sx, int sy) {
    if (sx < 0 || sy < 0 || sx >= sw || sy >= sh) return -1;
    return hits[std::size_t(sy) * sw + sx].mesh;
  };
  tbb::parallel_for(
      tbb::blocked_range<int>(0, o.height, 4), [&](const tbb::blocked_range<int>& rows) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (int x = 0; x < o.width; ++x) {
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            for (int j = 0; j < n; ++j)
              for (int i = 0; i < n; ++i) {
                const int sx = x * n + i, sy = y * n + j;
                const Hit& h = hits[std::size_t(sy) * sw + sx];
                Eigen::Vector3f c = o.background;
                if (h.mesh >= 0) {
                  const RenderMesh& mesh = scene.meshes[h.mesh];
                  const auto& tri = mesh.triangles[h.triangle];
                  const Eigen::Vector3f a = (mesh.points[tri[0]] - center).cast<float>();
                  const Eigen::Vector3f b = (mesh.points[tri[1]] - center).cast<float>();
                  const Eigen::Vector3f e = (mesh.points[tri[2]] - center).cast<float>();
                  const Eigen::Vector3f d = subDirection(sx, sy);
                  Eigen::Vector3f normal = (b - a).cross(e - a);
                  if (normal.squaredNorm() > 0) normal.normalize();
                  if (normal.dot(d) > 0) normal = -normal;
                  const float facing = std::max(0.0f, -normal.dot(d));
                  float open = 1;
                  if (rays > 0) {
                    const std::uint32_t seed = hash32(std::uint32_t(sy) * std::uint32_t(sw) +
                                                      std::uint32_t(sx) + 0x9e3779b9U);
                    open = openness(rtScene.get(), context, cam.eye + h.t * d + eps * normal,
                                    normal, seed, rays, radius);
                  }
                  const bool cut = !mesh.interfaceFaces.empty() && mesh.interfaceFaces[h.triangle];
                  const Eigen::Vector3f albedo =
                      cut ? Eigen::Vector3f(mesh.color * o.interfaceShade) : mesh.color;
                  const float light = 0.22f + 0.78f * open * (0.3f + 0.7f * facing);
                  c = albedo * light;
                }
                if (o.outlines) {
                  const int self = h.mesh;
                  if (meshAt(sx - 1, sy) != self || meshAt(sx + 1, sy) != self ||
                      meshAt(sx, sy - 1) != self || meshAt(sx, sy + 1) != self)
                    c = 0.35f * c + 0.65f * lineColor;
                }
                sum += c;
              }
            sum /= float(n * n);
            std::uint8_t* px = image.pixel(x, y);
            for (int k = 0; k < 3; ++k)
              px[k] = std::uint8_t(std::lround(std::clamp(sum[k], 0.0f, 1.0f) * 255.0f));
          }
      });
  return image;
}

}  // namespace polyfab::output
