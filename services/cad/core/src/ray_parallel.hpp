#pragma once
// Private: ray batches split over threads (seampath::parallel) with cad's chunk floor.
#include <cstddef>

#include "seampath/parallel/chunks.hpp"

namespace seampath::cad::detail {

// Below this many rays per thread, starting a thread costs more than it saves.
inline constexpr std::size_t kMinItemsPerThread = 256;

// fn(begin, end) once per chunk; the calling thread works on the last chunk.
template <class Fn>
void parallel_chunks(std::size_t n, unsigned threads, Fn&& fn) {
  parallel::parallel_chunks(n, threads, kMinItemsPerThread, fn);
}

}  // namespace seampath::cad::detail
