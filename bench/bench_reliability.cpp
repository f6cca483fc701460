// What subset simulation costs for a small probability, against plain Monte Carlo: on linear
// limit states in 4 standard normal variables with P_f = 1e-3, 1e-4 and 1e-5 (the engine's study
// has four uncertain parameters), 50 independent estimates each (N = 1000 per level, p0 = 0.1):
// runs used, mean estimate against the exact value, the CoV reported (Au & Beck) and the CoV
// of the 50 estimates, and the Monte Carlo runs that CoV would take, (1 − P)/(P δ²).
//
//   build/rths_bench_reliability
#include <cmath>
#include <fmt/core.h>
#include <vector>

#include "rths/reliability/standard_normal.hpp"
#include "rths/reliability/subset_simulation.hpp"

namespace {

class Linear final : public rths::LimitStateModel {
 public:
  explicit Linear(double beta) : beta_(beta) {}
  std::size_t dimension() const override { return 4; }
  void evaluate(std::span<const double> u, std::span<double> g) override {
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = beta_ - 0.5 * (u[4 * i] + u[4 * i + 1] + u[4 * i + 2] + u[4 * i + 3]);
  }

 private:
  double beta_;
};

}  // namespace

int main() {
  fmt::print("{:>9} {:>9} {:>11} {:>13} {:>13} {:>11} {:>14}\n", "exact P_f", "runs", "mean P_f", "reported CoV",
             "observed CoV", "MC runs", "MC / subset");
  for (double p : {1e-3, 1e-4, 1e-5}) {
    const double beta = -rths::normal_quantile(p);
    const int repetitions = 50;
    std::vector<double> estimates;
    double runs = 0.0, reported = 0.0;
    for (int i = 0; i < repetitions; ++i) {
      Linear model(beta);
      rths::SubsetOptions o;
      o.seed = 500 + static_cast<std::uint64_t>(i);
      const auto r = rths::subset_simulation(model, o);
      estimates.push_back(r.probability);
      runs += static_cast<double>(r.runs) / repetitions;
      reported += r.cov / repetitions;
    }
    double mean = 0.0, var = 0.0;
    for (double x : estimates) mean += x / repetitions;
    for (double x : estimates) var += (x - mean) * (x - mean) / (repetitions - 1);
    const double observed = std::sqrt(var) / mean;
    const double mc = (1.0 - p) / (p * observed * observed);
    fmt::print("{:>9.1e} {:>9.0f} {:>11.3e} {:>13.2f} {:>13.2f} {:>11.0f} {:>13.0f}x\n", p, runs, mean, reported, observed, mc,
               mc / runs);
  }
  return 0;
}
