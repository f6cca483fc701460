// Room reliability/ (limit_state_model.hpp, standard_normal.hpp,
// monte_carlo.hpp, subset_simulation.hpp, design_point.hpp, worst_case.hpp,
// engine_limit_state.hpp, reliability_file.hpp, reliability_study.hpp): how likely a controller
// makes the test fail, and on which plants. The estimators are generic over the model they
// sample (LimitStateModel), so the analytic tests run the code the engine runs; the engine's
// model maps standard normal points to plants through the study's distributions. It uses
// campaign/ and the rooms below (the failure events are the study's: study/failure_event.hpp);
// the command line uses it.
//
// What the reliability estimators sample: a limit-state function g(u) of a point u in the
// d-dimensional standard normal space, failure where g(u) ≤ 0. The engine's model
// (engine_limit_state.hpp) runs the RTHS loop for the plant of u; the tests' analytic models
// are a line of code. The estimators ask for points in batches, so that a model can evaluate
// them in parallel (the engine: through the batched kernel); the values must not depend on how
// the points are batched.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>

namespace rths {

/// The one rule for a NaN limit-state value, in every estimator: it is a failure (a run without
/// the margin its events need, e.g. one that did not finish), and where an estimator needs a
/// number (to rank points, to difference, to compare with a threshold) it is −1, the graded
/// margin of a run that stopped at its start (failure_event.hpp).
inline double limit_state_or_failure(double g) { return std::isnan(g) ? -1.0 : g; }

class LimitStateModel {
 public:
  virtual ~LimitStateModel() = default;
  /// d, the number of standard normal variables.
  virtual std::size_t dimension() const = 0;
  /// g of each of the n = g.size() points of `u` (n × d, row-major).
  virtual void evaluate(std::span<const double> u, std::span<double> g) = 0;
};

}  // namespace rths
