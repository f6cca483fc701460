// The Fletcher-32 checksum as HDF5's filter (H5Z_FILTER_FLETCHER32) computes and appends it:
// the data read as big-endian 16-bit words (an odd last byte as the high byte of a word), the
// two running sums reduced modulo 65535 by folding the carries, sum2 in the high 16 bits.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rths::h5 {

std::uint32_t fletcher32(const void* data, std::size_t bytes);

}  // namespace rths::h5
