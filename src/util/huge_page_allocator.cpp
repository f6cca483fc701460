#include "rths/huge_page_allocator.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace rths::huge_pages {

namespace {

constexpr std::size_t kSmallPage_B = 4096;

std::size_t round_up(std::size_t bytes, std::size_t page) { return (bytes + page - 1) / page * page; }

/// The size of the mapping for `bytes`: whole huge pages when that wastes at most an eighth of
/// `bytes` (a 43 MB batch log: 2 %), else whole 4 KiB pages, of which the part past the last
/// whole huge page stays on 4 KiB pages (a 1.35 MB array of El Centro ticks would waste 48 %:
/// a full study's scenarios held 40 MB more).
std::size_t mapping_size(std::size_t bytes) {
  const std::size_t huge = round_up(bytes, kPage_B);
  return (huge - bytes) * 8 <= bytes ? huge : round_up(bytes, kSmallPage_B);
}

}  // namespace

void* map(std::size_t bytes) {
  const std::size_t size = mapping_size(bytes);
  // One huge page more than needed, of which the part that starts on a 2 MiB boundary is kept
  // and the rest given back: the kernel puts a huge page only where a whole aligned 2 MiB lies
  // inside a mapping.
  const std::size_t mapped = size + kPage_B;
  void* p = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t aligned = round_up(start, kPage_B);
  const std::size_t head = aligned - start, tail = mapped - head - size;
  if (head > 0) munmap(p, head);
  if (tail > 0) munmap(reinterpret_cast<void*>(aligned + size), tail);
  void* data = reinterpret_cast<void*>(aligned);
  (void)madvise(data, size, MADV_HUGEPAGE);  // advice only: without it the pages are 4 KiB
  return data;
}

void unmap(void* p, std::size_t bytes) noexcept {
  if (p != nullptr) munmap(p, mapping_size(bytes));
}

}  // namespace rths::huge_pages
