// Points of the unit cube (0, 1)^d for the plant samples. Every point is a pure function of
// (seed, method, design size n, sample index, dimension): never of thread or rank scheduling.
#pragma once

#include "rths/stats/counter_random.hpp"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace rths {

enum class SamplingMethod {
  kMonteCarlo,      ///< independent uniforms; point i depends on (seed, i) only
  kLatinHypercube,  ///< each dimension's n strata hit once (random permutation per dimension)
  kSobol,           ///< Sobol points (Boost.Random) with a random digital shift (XOR)
  kSaltelli,        ///< Saltelli's design for Sobol indices: A, B and the d matrices AB_i
  kFile,            ///< the plants of a design file (design_file.hpp): no sampling
};

std::string_view to_string(SamplingMethod m);
std::optional<SamplingMethod> parse_sampling_method(std::string_view s);


class UnitCubeSampler {
 public:
  /// `dimension_ids` identify each dimension (e.g. stable_hash of the parameter name): Monte
  /// Carlo draws of a dimension then do not change when other dimensions are added.
  UnitCubeSampler(SamplingMethod method, std::uint64_t seed, std::uint64_t n,
                  std::vector<std::uint64_t> dimension_ids);

  /// Point i (0 ≤ i < n) of the design, one value in (0, 1) per dimension.
  std::vector<double> point(std::uint64_t i) const;

  std::uint64_t size() const { return n_; }
  std::size_t dimensions() const { return ids_.size(); }

 private:
  SamplingMethod method_;
  std::uint64_t seed_;
  std::uint64_t n_;
  std::vector<std::uint64_t> ids_;
  std::vector<std::vector<std::uint64_t>> permutations_;  // LHS: stratum of point i, per dimension
  std::vector<std::uint64_t> shifts_;                     // Sobol: digital shift per dimension
};

/// Saltelli's design for first-order and total Sobol indices over d dimensions with base size N:
/// a 2d-dimensional shifted Sobol sequence gives N rows [A | B]; the design has N·(d + 2)
/// points, in blocks of N: A, B, then AB_1 … AB_d (A with column i taken from B).
class SaltelliDesign {
 public:
  SaltelliDesign(std::uint64_t seed, std::uint64_t base_n, std::size_t dimensions);
  std::uint64_t size() const { return base_n_ * (dimensions_ + 2); }
  std::uint64_t base_size() const { return base_n_; }
  std::vector<double> point(std::uint64_t j) const;

 private:
  std::uint64_t base_n_;
  std::size_t dimensions_;
  UnitCubeSampler sobol_;
};

}  // namespace rths
