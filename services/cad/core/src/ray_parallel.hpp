#pragma once
// Private: split [0, n) into one contiguous chunk per thread. Plain std::thread rather than a pool
// because batches are large (thousands of rays) and thread start-up (~tens of µs) is negligible.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace seampath::cad::detail {

// Below this many items per thread, starting a thread costs more than it saves.
inline constexpr std::size_t kMinItemsPerThread = 256;

inline unsigned resolve_threads(unsigned threads, std::size_t n) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t useful = std::max<std::size_t>(1, n / kMinItemsPerThread);
  return static_cast<unsigned>(std::min<std::size_t>(threads, useful));
}

// fn(begin, end) is called once per chunk; the calling thread works on the last chunk.
template <class Fn>
void parallel_chunks(std::size_t n, unsigned threads, Fn&& fn) {
  const unsigned t = resolve_threads(threads, n);
  if (t <= 1) {
    fn(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(t);
  workers.reserve(t - 1);
  auto run = [&](unsigned k) {
    try {
      fn(n * k / t, n * (k + 1) / t);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  for (unsigned k = 0; k + 1 < t; ++k) workers.emplace_back(run, k);
  run(t - 1);
  for (auto& w : workers) w.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace seampath::cad::detail
