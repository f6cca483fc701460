// Fixed-size Eigen aliases and the benchmark's timing constants, shared by every part of rths.
#pragma once

#include <Eigen/Core>

namespace rths {

/// Number of floors (degrees of freedom) of the benchmark's reference structure.
inline constexpr int kNumFloors = 3;
/// States of a 3-DOF structural model, z = [x; x'] (m, m/s).
inline constexpr int kStructureStates = 2 * kNumFloors;

/// Loop sampling rate of the benchmark (docs/model.md §4), Hz.
inline constexpr double kSampleRate_Hz = 4096.0;
/// Loop step, s.
inline constexpr double kDt_s = 1.0 / kSampleRate_Hz;

/// Standard gravity, m/s², used to convert records given in g.
inline constexpr double kGravity_mps2 = 9.80665;

using Vector3 = Eigen::Matrix<double, kNumFloors, 1>;
using Matrix3 = Eigen::Matrix<double, kNumFloors, kNumFloors>;
using Vector6 = Eigen::Matrix<double, kStructureStates, 1>;
using Matrix6 = Eigen::Matrix<double, kStructureStates, kStructureStates>;

}  // namespace rths
