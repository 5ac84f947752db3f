#pragma once
// Private: split [0, n) into one contiguous chunk per thread. Plain std::thread: one ICP pass is
// tens of thousands of queries, so thread start-up (~tens of µs) is negligible; a pool would be
// one more thing to own for no measurable gain at 2 cores.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace seampath::registration::detail {

inline constexpr std::size_t kMinItemsPerThread = 512;

inline unsigned resolve_threads(unsigned threads, std::size_t n) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t useful = std::max<std::size_t>(1, n / kMinItemsPerThread);
  return static_cast<unsigned>(std::min<std::size_t>(threads, useful));
}

// fn(chunk, begin, end) once per chunk (chunk < resolve_threads(threads, n)); the calling
// thread takes the last chunk. Exceptions are rethrown on the caller.
template <class Fn>
void parallel_chunks(std::size_t n, unsigned threads, Fn&& fn) {
  const unsigned t = resolve_threads(threads, n);
  if (t <= 1) {
    fn(0u, std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(t);
  workers.reserve(t - 1);
  auto run = [&](unsigned k) {
    try {
      fn(k, n * k / t, n * (k + 1) / t);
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

}  // namespace seampath::registration::detail
