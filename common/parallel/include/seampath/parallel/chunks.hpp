#pragma once
// Split [0, n) into one contiguous chunk per thread. Plain std::thread rather than a pool: the
// batches are large (thousands of rays, tens of thousands of queries), so thread start-up
// (~tens of µs) is negligible, and a pool would be one more thing to own at 2 cores.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <type_traits>
#include <vector>

namespace seampath::parallel {

// Threads worth starting: `threads` (0 = one per core), but no more than one per
// min_items_per_thread items, below which starting a thread costs more than it saves.
inline unsigned resolve_threads(unsigned threads, std::size_t n, std::size_t min_items_per_thread) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t useful = std::max<std::size_t>(1, n / min_items_per_thread);
  return static_cast<unsigned>(std::min<std::size_t>(threads, useful));
}

// fn(chunk, begin, end) — or fn(begin, end) — once per chunk (chunk < resolve_threads(...));
// the calling thread takes the last chunk. Exceptions are rethrown on the caller.
template <class Fn>
void parallel_chunks(std::size_t n, unsigned threads, std::size_t min_items_per_thread, Fn&& fn) {
  auto call = [&](unsigned k, std::size_t b, std::size_t e) {
    if constexpr (std::is_invocable_v<Fn&, unsigned, std::size_t, std::size_t>) fn(k, b, e);
    else fn(b, e);
  };
  const unsigned t = resolve_threads(threads, n, min_items_per_thread);
  if (t <= 1) {
    call(0u, std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(t);
  workers.reserve(t - 1);
  auto run = [&](unsigned k) {
    try {
      call(k, n * k / t, n * (k + 1) / t);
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

}  // namespace seampath::parallel
