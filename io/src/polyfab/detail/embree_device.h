#pragma once
// RAII ownership of Embree devices and scenes; Embree errors become polyfab::GeometryError.

#include <embree3/rtcore.h>

#include <memory>
#include <string>

namespace polyfab::mapping::detail {

/// An Embree device whose error callback records the error; check() throws it. It leaves the
/// thread count to the application: Embree's "threads=N" would set a process-wide
/// tbb::global_control for as long as the device lives, running every TBB loop of the process on
/// N threads meanwhile (commit scenes with commitScene()).
class Device {
 public:
  Device();
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  RTCDevice get() const { return mDevice; }
  /// Throw GeometryError if Embree reported an error since the last check.
  void check(const char* what) const;

 private:
  RTCDevice mDevice = nullptr;
};

/// rtcCommitScene() on the calling thread alone (in a one-thread task arena): the same build as
/// on any thread count, and no other thread waits on it.
void commitScene(RTCScene scene);

/// A committed-or-not scene that releases itself.
class Scene {
 public:
  explicit Scene(const Device& device);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  RTCScene get() const { return mScene; }

 private:
  RTCScene mScene = nullptr;
};

}  // namespace polyfab::mapping::detail
