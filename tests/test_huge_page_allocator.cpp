#include <catch2/catch.hpp>

#include <cstdint>
#include <numeric>

#include "rths/huge_page_allocator.hpp"

using namespace rths;

TEST_CASE("the huge-page allocator gives aligned, zeroed, writable buffers that grow and keep their values") {
  constexpr std::size_t kSmall = 1000, kLarge = 168674;  // 8 kB from operator new; 1.3 MB mapped
  static_assert(kLarge * sizeof(double) >= huge_pages::kThreshold_B);
  static_assert(kSmall * sizeof(double) < huge_pages::kThreshold_B);
  TickSeries v(kSmall);
  std::iota(v.begin(), v.end(), 0.0);
  v.resize(kLarge);  // crosses the threshold: the values move from the small buffer to the mapping
  CHECK(reinterpret_cast<std::uintptr_t>(v.data()) % huge_pages::kPage_B == 0);
  CHECK(v[kSmall - 1] == static_cast<double>(kSmall - 1));
  CHECK(v[kSmall] == 0.0);
  CHECK(v[kLarge - 1] == 0.0);
  for (std::size_t i = 0; i < kLarge; ++i) v[i] = static_cast<double>(i);
  TickSeries copy = v;  // a second mapping, the same values
  CHECK(copy.data() != v.data());
  CHECK(copy == v);
  v.resize(3 * kLarge);  // more than one huge page
  CHECK(v[kLarge - 1] == static_cast<double>(kLarge - 1));
  CHECK(v[3 * kLarge - 1] == 0.0);
  v.clear();
  v.shrink_to_fit();  // the mapping is given back
  CHECK(v.capacity() == 0);
  CHECK(copy[kLarge / 2] == static_cast<double>(kLarge / 2));
}

TEST_CASE("the huge-page allocator serves lane types of any alignment") {
  struct alignas(64) EightLanes {
    double v[8];
  };
  std::vector<EightLanes, HugePageAllocator<EightLanes>> small(3), large(20000);  // 192 B and 1.28 MB
  CHECK(reinterpret_cast<std::uintptr_t>(small.data()) % 64 == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(large.data()) % huge_pages::kPage_B == 0);
  large.back().v[7] = 1.5;
  CHECK(large.back().v[7] == 1.5);
}
