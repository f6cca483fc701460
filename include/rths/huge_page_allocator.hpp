// Memory for per-tick signals (one value per tick or half step: 168,674 ticks for El Centro),
// on transparent huge pages where the kernel offers them.
//
// A run touches megabytes of fresh memory, and each first touch of a 4 KiB page is a page
// fault: on the machine this was measured on (a virtual machine), filling a fresh 12 MB buffer
// took 28 ms on 4 KiB pages and about 1 ms on 2 MiB pages, as long as a whole El Centro run.
// HugePageAllocator maps each buffer of 1 MiB or more on its own, aligned to 2 MiB, and asks for
// huge pages (Linux madvise(MADV_HUGEPAGE)); each whole 2 MiB of it gets one, and the rest is
// rounded up to one more when that wastes at most an eighth of the buffer (else it stays on
// 4 KiB pages). Smaller buffers come from operator new. A kernel without huge pages to give
// gives 4 KiB pages and the buffers work the same.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace rths {

namespace huge_pages {
/// Huge-page size asked for, bytes (x86-64's 2 MiB).
inline constexpr std::size_t kPage_B = std::size_t{2} << 20;
/// Buffers from this size up are mapped on huge pages, bytes.
inline constexpr std::size_t kThreshold_B = std::size_t{1} << 20;
/// `bytes` (≥ kThreshold_B) of zeroed memory aligned to kPage_B; throws std::bad_alloc.
void* map(std::size_t bytes);
/// Gives back what map(bytes) returned.
void unmap(void* p, std::size_t bytes) noexcept;
}  // namespace huge_pages

/// A standard allocator (stateless: every instance can free what another allocated).
template <class T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT: converting, as the standard's

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= huge_pages::kThreshold_B) return static_cast<T*>(huge_pages::map(bytes));
    return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= huge_pages::kThreshold_B) {
      huge_pages::unmap(p, bytes);
    } else {
      ::operator delete(p, std::align_val_t{alignof(T)});  // (sized delete needs -fsized-deallocation in clang)
    }
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

/// One value per tick (or half step) of a run: a std::vector on huge pages.
using TickSeries = std::vector<double, HugePageAllocator<double>>;

}  // namespace rths
