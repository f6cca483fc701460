#include "simulation/noise_cache.hpp"

#include <algorithm>
#include <stdexcept>

namespace rths::loop {

namespace {

thread_local NoiseCache* lent = nullptr;  // the cache a NoiseCacheLease lent this thread

}  // namespace

NoiseCache::Slot& NoiseCache::slot_for(std::span<const std::uint64_t> seed, std::span<const std::uint64_t> stream,
                                       double sigma_x_m, double sigma_f_N, std::size_t n) {
  const std::size_t lanes = seed.size();
  if (lanes == 0 || lanes > kBatchLanes || stream.size() != lanes) {
    throw std::logic_error("NoiseCache: " + std::to_string(lanes) + " lanes' keys (1 to " +
                           std::to_string(kBatchLanes) + ", as many streams)");
  }
  const std::size_t slots = std::clamp<std::size_t>(kBatchLanes / lanes, 1, kSlots);
  ++uses_;
  Slot* oldest = &slots_[0];
  for (std::size_t i = 0; i < slots; ++i) {
    Slot& s = slots_[i];
    if (s.lanes_ == lanes && std::equal(seed.begin(), seed.end(), s.seed_.begin()) &&
        std::equal(stream.begin(), stream.end(), s.stream_.begin()) && s.sigma_x_m_ == sigma_x_m &&
        s.sigma_f_N_ == sigma_f_N && s.capacity_ticks_ >= n) {
      s.last_use_ = uses_;
      return s;
    }
    if (s.last_use_ < oldest->last_use_) oldest = &s;
  }
  Slot& s = *oldest;
  if (s.capacity_ticks_ < n || s.lanes_ != lanes) {
    const std::size_t doubles = 2 * n * lanes;
    s.storage_ = {};  // the old buffer goes before the new one comes
    s.storage_.resize((doubles + 7) / 8);
    s.capacity_ticks_ = n;
  }
  s.lanes_ = lanes;
  std::copy(seed.begin(), seed.end(), s.seed_.begin());
  std::copy(stream.begin(), stream.end(), s.stream_.begin());
  s.sigma_x_m_ = sigma_x_m;
  s.sigma_f_N_ = sigma_f_N;
  s.filled_ = 0;
  s.last_use_ = uses_;
  return s;
}

NoiseCache* lent_noise_cache() { return lent; }

std::unique_ptr<NoiseCache> NoiseCachePool::acquire() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (free_.empty()) return std::make_unique<NoiseCache>();
  auto cache = std::move(free_.back());
  free_.pop_back();
  return cache;
}

void NoiseCachePool::give_back(std::unique_ptr<NoiseCache> cache) {
  const std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(std::move(cache));
}

NoiseCacheLease::NoiseCacheLease(NoiseCachePool& pool) : pool_(pool), cache_(pool.acquire()), previous_(lent) {
  lent = cache_.get();
}

NoiseCacheLease::~NoiseCacheLease() {
  lent = previous_;
  try {
    pool_.give_back(std::move(cache_));
  } catch (...) {  // out of memory for the free list: the cache is freed instead
  }
}

}  // namespace rths::loop
