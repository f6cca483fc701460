#include "rths/stats/counter_random.hpp"

#include <Random123/philox.h>

namespace rths {

std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  const r123::Philox2x64::key_type key = {{seed}};
  const r123::Philox2x64::ctr_type ctr = {{a, b}};
  return r123::Philox2x64{}(ctr, key)[0];
}

double counter_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return (static_cast<double>(counter_bits(seed, a, b) >> 11) + 0.5) * 0x1p-53;
}

std::uint64_t stable_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t stream_key(std::uint64_t seed, std::string_view purpose) {
  return counter_bits(seed, stable_hash(purpose), 0);
}

}  // namespace rths
