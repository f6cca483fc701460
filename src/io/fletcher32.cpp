#include "io/fletcher32.hpp"

#include <algorithm>

namespace rths::h5 {
namespace {

/// Folds the carries: the sum modulo 65535, represented in 1..65535 unless it is 0.
std::uint32_t fold(std::uint32_t sum) { return (sum & 0xffffu) + (sum >> 16); }

}  // namespace

std::uint32_t fletcher32(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t sum1 = 0, sum2 = 0;
  // 360 words a block keep both 32-bit sums from overflowing before they are folded.
  for (std::size_t words = bytes / 2; words > 0;) {
    const std::size_t block = std::min<std::size_t>(words, 360);
    words -= block;
    for (std::size_t i = 0; i < block; ++i, p += 2) {
      sum1 += (static_cast<std::uint32_t>(p[0]) << 8) | p[1];
      sum2 += sum1;
    }
    sum1 = fold(sum1);
    sum2 = fold(sum2);
  }
  if (bytes % 2 != 0) {  // the odd last byte, as the high byte of a word
    sum1 += static_cast<std::uint32_t>(*p) << 8;
    sum2 += sum1;
    sum1 = fold(sum1);
    sum2 = fold(sum2);
  }
  sum1 = fold(sum1);
  sum2 = fold(sum2);
  return (sum2 << 16) | sum1;
}

}  // namespace rths::h5
