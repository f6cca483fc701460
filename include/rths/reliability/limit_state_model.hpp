// What the reliability estimators sample: a limit-state function g(u) of a point u in the
// d-dimensional standard normal space, failure where g(u) ≤ 0. The engine's model
// (engine_limit_state.hpp) runs the RTHS loop for the plant of u; the tests' analytic models
// are a line of code. The estimators ask for points in batches, so that a model can evaluate
// them in parallel (the engine: through the batched kernel); the values must not depend on how
// the points are batched.
#pragma once

#include <cstddef>
#include <span>

namespace rths {

class LimitStateModel {
 public:
  virtual ~LimitStateModel() = default;
  /// d, the number of standard normal variables.
  virtual std::size_t dimension() const = 0;
  /// g of each of the n = g.size() points of `u` (n × d, row-major).
  virtual void evaluate(std::span<const double> u, std::span<double> g) = 0;
};

}  // namespace rths
