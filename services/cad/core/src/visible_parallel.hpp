#pragma once
// Private: dynamic tile scheduling for the visibility passes. Unlike ray_parallel.hpp's static
// halves, threads take small tiles from a counter: in a depth image the background rays are far
// cheaper than the rays that traverse the part, so equal-sized static chunks would leave a core idle.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace seampath::cad::detail {

inline unsigned visible_threads(unsigned threads) {
  return threads ? threads : std::max(1u, std::thread::hardware_concurrency());
}

// fn(begin, end) over [0, n) in tiles of `tile` items; the calling thread works too.
template <class Fn>
void parallel_tiles(std::size_t n, std::size_t tile, unsigned threads, Fn&& fn) {
  tile = std::max<std::size_t>(1, tile);
  const std::size_t tiles = (n + tile - 1) / tile;
  const unsigned t = static_cast<unsigned>(std::min<std::size_t>(visible_threads(threads), tiles));
  if (t <= 1) {
    if (n) fn(std::size_t{0}, n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      for (std::size_t k; (k = next.fetch_add(1, std::memory_order_relaxed)) < tiles;)
        fn(k * tile, std::min(n, (k + 1) * tile));
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      next = tiles;  // the others stop after their current tile
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(t - 1);
  for (unsigned k = 0; k + 1 < t; ++k) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace seampath::cad::detail
