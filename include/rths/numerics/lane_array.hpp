// A run-sized array of lane values (double, or Lanes<W> of rths/numerics/lanes.hpp): the loop's
// states and its RK4 scratch. Zero-filled (+0.0 in every lane) and aligned to the
// lane type, it is allocated as raw storage and never constructs or copies its elements one by
// one: lane types are implicit-lifetime types, which an allocation creates. std::vector of a
// 32-byte vector type (Lanes<4>, AVX2's width) made GCC 12 fail with an internal compiler error
// ("in convert_move, at expr.cc") when its element-wise construction was compiled outside the
// kernel's target attributes; this array has no such code.
#pragma once

#include <cstddef>
#include <cstring>
#include <memory>
#include <utility>

namespace rths {

template <class L, class Allocator = std::allocator<L>>
class LaneArray {
 public:
  LaneArray() = default;
  /// n values, each +0.0 in every lane.
  explicit LaneArray(std::size_t n) : data_(n ? Allocator().allocate(n) : nullptr), size_(n) {
    if (n) std::memset(static_cast<void*>(data_), 0, n * sizeof(L));
  }
  LaneArray(LaneArray&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
  LaneArray& operator=(LaneArray&& other) noexcept {
    if (this != &other) {
      release();
      data_ = std::exchange(other.data_, nullptr);
      size_ = std::exchange(other.size_, 0);
    }
    return *this;
  }
  LaneArray(const LaneArray&) = delete;
  LaneArray& operator=(const LaneArray&) = delete;
  ~LaneArray() { release(); }

  std::size_t size() const { return size_; }
  L* data() { return data_; }
  const L* data() const { return data_; }
  L* begin() { return data_; }
  L* end() { return data_ + size_; }
  const L* begin() const { return data_; }
  const L* end() const { return data_ + size_; }
  L& operator[](std::size_t i) { return data_[i]; }
  const L& operator[](std::size_t i) const { return data_[i]; }

 private:
  void release() {
    if (data_) Allocator().deallocate(data_, size_);
    data_ = nullptr;
    size_ = 0;
  }
  L* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace rths
