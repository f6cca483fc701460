// Counter-based randomness for everything rths draws outside the sensor noise: the sampling
// designs (study/sampler.hpp), the bootstrap of the sensitivity indices, the tuner's plants. A
// value is a pure function of (seed, a, b), never of the order in which values are drawn, so
// results do not depend on threads, shards or batches (docs/model.md §10).
#pragma once

#include <cstdint>
#include <string_view>

namespace rths {

/// 64 random bits from (seed, a, b): the first word of Philox 2×64 keyed by the seed, counter (a, b).
std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

/// A uniform in (0, 1) from (seed, a, b): counter_bits' top 53 bits, plus half a step.
double counter_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

/// FNV-1a 64-bit hash: stable identifiers for streams (parameter, case and motion names).
std::uint64_t stable_hash(std::string_view text);

/// The key of one purpose's stream under a seed: counter_bits(seed, stable_hash(purpose), 0).
/// Streams of different purposes, or of one purpose under different seeds, are independent
/// (keys seed + 1, seed + 2 were not: seed s's second stream was seed s + 1's first).
std::uint64_t stream_key(std::uint64_t seed, std::string_view purpose);

}  // namespace rths
