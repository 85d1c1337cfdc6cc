// The Embree device must leave the process's TBB thread count alone: Embree turns a "threads=N"
// configuration into a process-wide tbb::global_control for as long as the device lives.
#include <gtest/gtest.h>
#include <polyfab/detail/embree_device.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <array>
#include <vector>

namespace {

using polyfab::mapping::detail::commitScene;
using polyfab::mapping::detail::Device;
using polyfab::mapping::detail::Scene;

std::size_t allowedThreads() {
  return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
}

TEST(EmbreeDevice, LeavesTheThreadCountAlone) {
  const std::size_t before = allowedThreads();
  {
    Device device;
    Scene scene(device);
    RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 1));
    const std::array<float, 9> corners{0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (int i = 0; i < 9; ++i) v[i] = corners[std::size_t(i)];
    for (int i = 0; i < 3; ++i) t[i] = unsigned(i);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene.get(), geometry);
    rtcReleaseGeometry(geometry);
    commitScene(scene.get());
    device.check("committing");
    EXPECT_EQ(allowedThreads(), before);
    // The committed scene answers: a ray down onto the triangle hits it at distance 1.
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit hit{};
    hit.ray.org_x = 0.25f;
    hit.ray.org_y = 0.25f;
    hit.ray.org_z = 1;
    hit.ray.dir_z = -1;
    hit.ray.tfar = 10;
    hit.ray.mask = ~0u;
    hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene.get(), &context, &hit);
    EXPECT_EQ(hit.hit.geomID, 0u);
    EXPECT_FLOAT_EQ(hit.ray.tfar, 1.0f);
  }
  EXPECT_EQ(allowedThreads(), before);
}

}  // namespace
