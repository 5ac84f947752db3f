#include "ray_device.hpp"

#include <mutex>
#include <stdexcept>
#include <string>

namespace seampath::raycast::detail {
namespace {

// Embree reports errors through a callback on the thread that made the failing call; throwing
// through Embree's C frames is undefined, so the callback only records and callers throw.
thread_local std::string t_embree_error;

void record_error(void*, RTCError code, const char* message) {
  if (t_embree_error.empty())
    t_embree_error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

}  // namespace

RTCDevice shared_device() {
  static std::mutex mutex;
  static RTCDevice device = nullptr;
  const std::lock_guard lock(mutex);  // a failed creation is retried by the next caller
  if (device) return device;
  RTCDevice created = rtcNewDevice(nullptr);
  if (!created)
    throw std::runtime_error("RayScene: rtcNewDevice failed, Embree error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))));
  rtcSetDeviceErrorFunction(created, record_error, nullptr);
  device = created;
  return device;
}

void clear_errors(RTCDevice device) {
  t_embree_error.clear();
  rtcGetDeviceError(device);  // reading the code also clears it
}

void throw_if_error(RTCDevice device, const char* step) {
  const RTCError code = rtcGetDeviceError(device);  // also clears this thread's error code
  if (t_embree_error.empty() && code == RTC_ERROR_NONE) return;
  std::string message = t_embree_error.empty() ? "Embree error " + std::to_string(static_cast<int>(code))
                                               : std::move(t_embree_error);
  t_embree_error.clear();
  throw std::runtime_error(std::string("RayScene: ") + step + ": " + message);
}

}  // namespace seampath::raycast::detail
