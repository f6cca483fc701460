// The [reliability] table of a study file (docs/study-format.md, "Reliability"): its fields,
// read and checked by the reliability room's parser (src/reliability/reliability_spec.cpp) when
// the study is read.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rths/study/failure_event.hpp"

namespace rths {

/// The [reliability] table: what `rths reliability` estimates (docs/study-format.md,
/// "Reliability").
struct ReliabilitySpec {
  enum class Method { kMonteCarlo, kSubset, kForm, kWorstCase };
  std::vector<FailureEvent> failure;       ///< any of these is a failure; at least one
  Method method = Method::kSubset;
  std::uint64_t samples_per_level = 1000;  ///< subset: N per level
  double conditional_probability = 0.1;    ///< subset: p0, in (0, 0.5]
  std::uint32_t max_levels = 10;           ///< subset: levels beyond level 0
  std::uint64_t samples = 10000;           ///< monte-carlo: N
  std::uint32_t budget = 0;                ///< form, worst-case: evaluations (0: 200 and 300)
  /// worst-case: the box's half-width in standard normal space: 3 for box = "3-sigma" (any
  /// "K-sigma"), Φ⁻¹(1 − q) for box = [q, 1 − q].
  double box_half_width = 3.0;
  std::string box_text = "3-sigma";        ///< as written
  std::uint64_t seed = 1;                  ///< of the estimator's points and chains
  /// subset: independent estimates per controller × case × motion (1..100), replicate r > 0 with
  /// seed stream_key(seed, "replicate:r"); their mean is reported with their spread.
  std::uint32_t replicates = 1;
  std::string where;                       ///< "FILE:LINE" of [reliability]

  /// "monte-carlo", "subset", "form", "worst-case".
  static std::string_view method_name(Method m);
};

}  // namespace rths
