#pragma once
// Private: correspondences and sums split over threads (seampath::parallel) with the
// registration core's chunk floor.
#include <cstddef>

#include "seampath/parallel/chunks.hpp"

namespace seampath::registration::detail {

inline constexpr std::size_t kMinItemsPerThread = 512;

inline unsigned resolve_threads(unsigned threads, std::size_t n) {
  return parallel::resolve_threads(threads, n, kMinItemsPerThread);
}

// fn(chunk, begin, end) once per chunk (chunk < resolve_threads(threads, n)).
template <class Fn>
void parallel_chunks(std::size_t n, unsigned threads, Fn&& fn) {
  parallel::parallel_chunks(n, threads, kMinItemsPerThread, fn);
}

}  // namespace seampath::registration::detail
