// The sensor noise of whole runs, kept for the next loops on the same plants (docs/model.md §10:
// the noise of a sample, case and motion is every controller's).
//
// A batch's loop (loop.hpp) asks the cache of its thread for the slot of its lanes' noise keys
// and levels: when an earlier loop generated that noise, it reads it, else it generates it into
// the slot. A campaign runs the batches of one block of samples, case and motion one controller
// after the other in one task (campaign_runner.cpp), so every controller after the first reads
// the noise the first one's loops generated. A slot holds exactly the values the loop would
// generate, so reading it changes no bit.
//
// Whose cache: a task of the campaign runner lends its thread a cache from the runner's pool
// (NoiseCacheLease), and the pool frees them all when the runs are done. A loop on a thread
// without a lease (one simulate_batch, the tuner's runs, which repeat no plants one after the
// other) generates its noise block by block as it goes and keeps none of it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "rths/huge_page_allocator.hpp"
#include "rths/numerics/lanes.hpp"

namespace rths::loop {

class NoiseCache {
 public:
  /// One loop's lanes' noise for a whole record: displacement (m) then force (N), lanes values a
  /// tick each, 2 × lanes × 8 B a tick (47 MB for the chirp with 8 lanes).
  class Slot {
   public:
    /// The noise of ticks [0, filled()) is held (fewer than the record when the loop that
    /// generated it stopped early, every lane having diverged).
    std::size_t filled() const { return filled_; }
    void set_filled(std::size_t ticks) { filled_ = ticks; }
    /// lanes() doubles per tick, tick after tick, 64-byte aligned (a loop reads them as its
    /// lane type).
    double* displacement_m() { return reinterpret_cast<double*>(storage_.data()); }
    double* force_N() { return displacement_m() + capacity_ticks_ * lanes_; }

   private:
    friend class NoiseCache;
    struct alignas(64) Block {
      double values[8];
    };
    std::size_t lanes_ = 0;
    std::array<std::uint64_t, kBatchLanes> seed_{}, stream_{};
    double sigma_x_m_ = 0.0, sigma_f_N_ = 0.0;
    std::size_t filled_ = 0;
    std::size_t capacity_ticks_ = 0;
    std::vector<Block, HugePageAllocator<Block>> storage_;
    std::uint64_t last_use_ = 0;
  };

  /// The slot of these lanes' noise (seed and stream per lane, at most kBatchLanes) at these
  /// levels for n ticks: the one that holds it, else the least recently used of the
  /// kBatchLanes / lanes slots a batch of kBatchLanes runs needs, emptied (and grown when shorter).
  Slot& slot_for(std::span<const std::uint64_t> seed, std::span<const std::uint64_t> stream, double sigma_x_m,
                 double sigma_f_N, std::size_t n);

 private:
  static constexpr std::size_t kSlots = kBatchLanes / 2;  // loops of two lanes (SSE4, the baseline)
  std::array<Slot, kSlots> slots_;
  std::uint64_t uses_ = 0;
};

/// The cache a NoiseCacheLease lent this thread, or null.
NoiseCache* lent_noise_cache();

/// Caches for the tasks of one campaign: a task borrows one for its thread while it runs
/// (NoiseCacheLease), and the pool's destruction frees them all. As many exist as tasks ran at
/// once (the threads).
class NoiseCachePool {
 public:
  std::unique_ptr<NoiseCache> acquire();
  void give_back(std::unique_ptr<NoiseCache> cache);

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<NoiseCache>> free_;
};

/// Lends the calling thread a cache of `pool` until the lease ends (the thread's previous cache
/// is restored then).
class NoiseCacheLease {
 public:
  explicit NoiseCacheLease(NoiseCachePool& pool);
  ~NoiseCacheLease();
  NoiseCacheLease(const NoiseCacheLease&) = delete;
  NoiseCacheLease& operator=(const NoiseCacheLease&) = delete;

 private:
  NoiseCachePool& pool_;
  std::unique_ptr<NoiseCache> cache_;
  NoiseCache* previous_;
};

}  // namespace rths::loop
