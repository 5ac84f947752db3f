#pragma once
// Private: the process-wide Embree device and the translation of Embree errors to exceptions.
#include <embree3/rtcore.h>

namespace seampath::raycast::detail {

// One device per process, created on first use (thread-safe) and kept until exit: a device owns
// Embree's build thread pool, so one per scene would oversubscribe the cores.
// Throws std::runtime_error when Embree cannot create it.
RTCDevice shared_device();

// Forget errors left on this thread (e.g. by earlier queries), so that the next check reports
// only what follows.
void clear_errors(RTCDevice device);

// Throws std::runtime_error naming `step` when Embree reported an error on this thread since the
// last check.
void throw_if_error(RTCDevice device, const char* step);

}  // namespace seampath::raycast::detail
