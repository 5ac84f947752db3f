#pragma once
// Private: a fixed-size array of trivially copyable values, placed in transparent huge pages
// when the kernel offers them (THP "madvise" mode is the Debian default). RayScene reads one
// random element per hit; with 4 KiB pages nearly every such read of a large mesh's array
// also misses the TLB, which in a VM (nested page tables) costs more than the read itself.
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace seampath::raycast::detail {

template <class T>
class HugePageArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

 public:
  HugePageArray() = default;
  explicit HugePageArray(std::size_t n) : size_(n) {
    if (n == 0) return;
    const std::size_t bytes = n * sizeof(T);
    // Below one huge page the TLB is not the problem: ordinary alignment is enough.
    const std::size_t align = bytes >= kHugePage ? kHugePage : alignof(std::max_align_t);
    const std::size_t rounded = (bytes + align - 1) / align * align;  // aligned_alloc requires it
    void* p = std::aligned_alloc(align, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (align == kHugePage) madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure is harmless
#endif
    data_.reset(static_cast<T*>(p));
  }

  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }
  [[nodiscard]] const T* data() const { return data_.get(); }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0;
};

}  // namespace seampath::raycast::detail
