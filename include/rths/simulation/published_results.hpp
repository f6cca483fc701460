// Published benchmark results that rths is validated against.
#pragma once

#include <array>

#include "rths/simulation/criteria.hpp"

namespace rths {

/// PI-P on the nominal plant, El Centro at intensity 0.4, measured x_m: the SMC paper's Table 4
/// (docs/model.md §5), indexed by case − 1. J1 in ms, J2–J9 in %.
inline constexpr std::array<std::array<double, kNumCriteria>, 4> kPublishedPiPElCentro = {{
    {4.6, 10.38, 11.54, 36.08, 19.01, 32.26, 32.38, 14.85, 14.78},
    {4.6, 9.81, 11.08, 33.06, 17.05, 30.45, 30.54, 15.26, 15.21},
    {4.6, 9.04, 10.18, 49.85, 36.67, 49.79, 49.80, 35.53, 35.59},
    {4.6, 10.47, 11.31, 72.61, 35.19, 68.55, 68.71, 33.45, 33.32},
}};

}  // namespace rths
