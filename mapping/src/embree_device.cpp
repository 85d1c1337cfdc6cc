#include <polyfab/detail/embree_device.h>

#include <polyfab/io/error.h>

#include <polyfab/mapping/pieces.h>
#include <tbb/task_arena.h>

namespace polyfab::mapping {
const char* embreeVersion() { return RTC_VERSION_STRING; }
}  // namespace polyfab::mapping

namespace polyfab::mapping::detail {

namespace {
void onError(void* user, RTCError code, const char* message) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}
thread_local std::string tLastError;
}  // namespace

Device::Device() {
  mDevice = rtcNewDevice("set_affinity=0");
  if (!mDevice) throw GeometryError("could not create an Embree device (rtcNewDevice failed)");
  rtcSetDeviceErrorFunction(mDevice, onError, &tLastError);
}

Device::~Device() {
  if (mDevice) rtcReleaseDevice(mDevice);
}

void Device::check(const char* what) const {
  if (!tLastError.empty()) {
    std::string message = std::string(what) + ": " + tLastError;
    tLastError.clear();
    throw GeometryError(message);
  }
}

void commitScene(RTCScene scene) {
  tbb::task_arena alone(1);
  alone.execute([&] { rtcCommitScene(scene); });
}

Scene::Scene(const Device& device) : mScene(rtcNewScene(device.get())) {
  device.check("rtcNewScene");
}

Scene::~Scene() {
  if (mScene) rtcReleaseScene(mScene);
}

}  // namespace polyfab::mapping::detail
