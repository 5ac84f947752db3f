#pragma once
// Keep freed heap memory in the process instead of handing it back to the kernel, so the next
// request reuses pages that are already mapped. Why: a page fault costs ~15 µs per 4 KiB page
// on the project's VMs (measured: 65,536 first touches of fresh memory in ~1 s), so a 1M-point
// scan's buffers (~100 MiB, ~25,000 pages) cost ~0.4 s in faults alone when every request maps
// them anew, which glibc does by default for blocks of ≥ 128 KiB (mmap'ed, unmapped on free).
// With this policy a block of up to 32 MiB (glibc's largest mmap threshold) comes from the heap,
// the heap is trimmed only when more than `bytes` lie free at its top, and every thread shares
// one arena: with an arena per thread, a request served by another worker than the last found
// that arena's memory cold (measured: reading a 1M-point scan artifact took 190 ms with the
// default arenas, 12 ms with one). The costs: the resident size stays near the largest request's
// peak, and threads share one malloc lock (the services allocate in few, large blocks).
#include <cstddef>
#include <limits>

#include <malloc.h>

namespace seampath::memory {

inline constexpr std::size_t kLargestHeapBlock = std::size_t{32} << 20;

// bytes = 0 leaves glibc's defaults. Returns false if the C library refused a setting.
inline bool keep_freed_memory(std::size_t bytes) {
  if (bytes == 0) return true;
  const auto trim = static_cast<int>(std::min<std::size_t>(bytes, std::numeric_limits<int>::max()));
  return mallopt(M_MMAP_THRESHOLD, static_cast<int>(kLargestHeapBlock)) == 1 && mallopt(M_TRIM_THRESHOLD, trim) == 1 &&
         mallopt(M_ARENA_MAX, 1) == 1;
}

}  // namespace seampath::memory
