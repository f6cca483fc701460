// A small, fast study for campaign tests: 6 s of El Centro, two controllers, two cases.
#pragma once

#include <fmt/core.h>
#include <fstream>
#include <string>

#include "rths/model/ground_motion.hpp"
#include "test_util.hpp"

namespace rths::test {

/// Writes the first `seconds` of El Centro as quake.csv in `dir`; returns the study text.
inline std::string small_study(const TempDir& dir, int perturbed_samples, double seconds = 6.0,
                               const std::string& extra = "") {
  const auto el = GroundMotion::benchmark("el-centro");
  std::ofstream out(dir.path() / "quake.csv");
  out << "time_s,accel_m_per_s2\n";
  for (std::size_t i = 0; i < el.record_time_s().size() && el.record_time_s()[i] <= seconds; ++i) {
    out << fmt::format("{},{}\n", el.record_time_s()[i], el.record_accel_mps2()[i]);
  }
  return fmt::format(R"(name = "small"
seed = 99
samples = {}
cases = [1, 3]
motions = ["quake.csv"]
output = "small.h5"
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
{})",
                     perturbed_samples, extra);
}

}  // namespace rths::test
