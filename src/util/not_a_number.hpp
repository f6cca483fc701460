// The quiet NaN that marks a value not computed or not defined, one name for the library.
#pragma once

#include <limits>

namespace rths {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace rths
