// How a study's runs are numbered: the one map between a run index and its (sample,
// controller, case, motion). Everything that stores or schedules runs (campaign, runner,
// journal, results file, shards) goes through it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rths {

/// Indices of one run.
struct RunKey {
  std::uint64_t sample = 0;
  std::uint32_t controller = 0;
  std::uint32_t case_index = 0;
  std::uint32_t motion = 0;
};

/// Runs are numbered combination-major: the runs of one (controller, case, motion) over
/// consecutive samples have consecutive indices, so that a batch of plants simulated together is
/// a range of indices.
///   combination = (controller · K + case) · M + motion
///   index       = combination · S + sample
/// for C controllers, K cases, M motions and S samples. Shard k of n holds the runs with
/// index ≡ k (mod n).
class RunIndex {
 public:
  RunIndex(std::uint64_t samples, std::size_t controllers, std::size_t cases, std::size_t motions)
      : samples_(samples), controllers_(controllers), cases_(cases), motions_(motions) {}

  std::uint64_t num_samples() const { return samples_; }
  std::size_t num_combinations() const { return controllers_ * cases_ * motions_; }
  std::uint64_t num_runs() const { return samples_ * num_combinations(); }

  std::size_t combination(std::size_t controller, std::size_t case_index, std::size_t motion) const {
    return (controller * cases_ + case_index) * motions_ + motion;
  }
  std::size_t combination(const RunKey& k) const { return combination(k.controller, k.case_index, k.motion); }
  std::uint64_t index(std::size_t combination, std::uint64_t sample) const { return combination * samples_ + sample; }
  std::uint64_t index(const RunKey& k) const { return index(combination(k), k.sample); }

  std::size_t combination_of(std::uint64_t index) const { return static_cast<std::size_t>(index / samples_); }
  std::uint64_t sample_of(std::uint64_t index) const { return index % samples_; }
  RunKey key(std::uint64_t index) const {
    std::size_t c = combination_of(index);
    RunKey k;
    k.sample = sample_of(index);
    k.motion = static_cast<std::uint32_t>(c % motions_);
    c /= motions_;
    k.case_index = static_cast<std::uint32_t>(c % cases_);
    k.controller = static_cast<std::uint32_t>(c / cases_);
    return k;
  }
  /// The controller, case and motion of a combination (sample 0).
  RunKey combination_key(std::size_t combination) const { return key(index(combination, 0)); }

  static bool in_shard(std::uint64_t index, std::uint32_t shard_index, std::uint32_t shard_count) {
    return index % shard_count == shard_index;
  }
  /// How many of the runs are in shard `shard_index` of `shard_count`.
  std::uint64_t runs_in_shard(std::uint32_t shard_index, std::uint32_t shard_count) const {
    const std::uint64_t n = num_runs();
    return n > shard_index ? (n - shard_index + shard_count - 1) / shard_count : 0;
  }

 private:
  std::uint64_t samples_;
  std::size_t controllers_, cases_, motions_;
};

}  // namespace rths
