#pragma once
// Ray batches split over threads (seampath::parallel) with the ray casters' chunk floor: used by
// RayScene's batch intersect, cad's picking and the raw-Embree baselines of the benchmarks, so
// that all of them split rays alike.
#include <cstddef>

#include "seampath/parallel/chunks.hpp"

namespace seampath::raycast {

// Below this many rays per thread, starting a thread costs more than it saves.
inline constexpr std::size_t kMinRaysPerThread = 256;

// fn(begin, end) once per chunk; the calling thread works on the last chunk.
template <class Fn>
void parallel_ray_chunks(std::size_t n, unsigned threads, Fn&& fn) {
  parallel::parallel_chunks(n, threads, kMinRaysPerThread, fn);
}

}  // namespace seampath::raycast
