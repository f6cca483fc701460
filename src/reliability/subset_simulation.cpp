#include "rths/reliability/subset_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <numeric>

#include "rths/reliability/standard_normal.hpp"
#include "rths/error.hpp"
#include "rths/stats/counter_random.hpp"

namespace rths {
namespace {

/// Counter streams, each keyed by stream_key(seed, purpose): level 0's points; a chain's proposal
/// normals; its component acceptance uniforms. The level, chain and step make the counter's first
/// word, the component its second.
constexpr std::string_view kPurposeStart = "subset:start", kPurposeProposal = "subset:proposal",
                           kPurposeAccept = "subset:accept";

std::uint64_t counter(std::uint64_t level, std::uint64_t chain, std::uint64_t step) {
  return (level << 48) ^ (chain << 20) ^ step;
}

double log_phi_ratio(double to, double from) { return 0.5 * (from * from - to * to); }

/// Au & Beck's γ_j from the failure indicators of Nc chains of Ns states each (chain-major).
double chain_correlation_factor(const std::vector<std::uint8_t>& indicator, std::size_t chains, std::size_t length,
                                double p) {
  if (length < 2 || !(p > 0.0) || !(p < 1.0)) return 0.0;
  const double r0 = p * (1.0 - p);
  double gamma = 0.0;
  for (std::size_t tau = 1; tau < length; ++tau) {
    double sum = 0.0;
    for (std::size_t c = 0; c < chains; ++c) {
      for (std::size_t l = 0; l + tau < length; ++l) sum += indicator[c * length + l] * indicator[c * length + l + tau];
    }
    const double r = sum / static_cast<double>(chains * (length - tau)) - p * p;
    gamma += 2.0 * (1.0 - static_cast<double>(tau) / static_cast<double>(length)) * (r / r0);
  }
  return gamma;
}

}  // namespace

bool SubsetOptions::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (!(conditional_probability > 0.0 && conditional_probability <= 0.5)) {
    return fail(fmt::format("conditional_probability = {}: expected a value in (0, 0.5]", conditional_probability));
  }
  if (samples_per_level < 10) return fail(fmt::format("samples_per_level = {}: expected at least 10", samples_per_level));
  const double seeds = static_cast<double>(samples_per_level) * conditional_probability;
  const double length = 1.0 / conditional_probability;
  if (std::fabs(seeds - std::round(seeds)) > 1e-9 || std::fabs(length - std::round(length)) > 1e-9) {
    return fail(fmt::format("samples_per_level = {} and conditional_probability = {}: N·p0 and 1/p0 must be whole "
                            "numbers (e.g. 1000 and 0.1)",
                            samples_per_level, conditional_probability));
  }
  if (max_levels < 1) return fail("max_levels = 0: expected at least 1");
  if (!(proposal_std > 0.0) || !std::isfinite(proposal_std)) return fail("proposal_std must be > 0");
  return true;
}

namespace {

/// The streams of one estimate's purposes (stream_key: independent for every purpose and seed).
struct SubsetKeys {
  std::uint64_t start, proposal, accept;
};

/// The next level: Markov chains (component-wise Metropolis, Au and Beck) from the `chains`
/// points of `level` with the smallest g (`order`), each `length` points long, kept in the region
/// g <= b; j is the level being left (its candidates' counters are level j + 1's). Adds the runs
/// to `runs`.
SubsetLevel conditional_level(LimitStateModel& model, const SubsetOptions& o, const SubsetKeys& keys,
                              const SubsetLevel& level, const std::vector<std::size_t>& order, double b, std::uint32_t j,
                              std::size_t chains, std::size_t length, std::uint64_t& runs) {
  const std::size_t d = model.dimension(), n = o.samples_per_level;
  // Seeds: the Nc points with the smallest g (all ≤ b).
  SubsetLevel next;
  next.u.resize(n * d);
  next.g.resize(n);
  for (std::size_t c = 0; c < chains; ++c) {
    const std::size_t s = order[c];
    std::copy_n(level.u.begin() + static_cast<long>(s * d), d, next.u.begin() + static_cast<long>(c * length * d));
    next.g[c * length] = level.g[s];
  }
  std::vector<double> candidates(chains * d), g_candidates(chains);
  std::uint64_t accepted = 0;
  for (std::size_t step = 1; step < length; ++step) {
    for (std::size_t c = 0; c < chains; ++c) {
      const double* from = &next.u[(c * length + step - 1) * d];
      for (std::size_t k = 0; k < d; ++k) {
        const std::uint64_t at = counter(j + 1, c, step);
        const double xi = from[k] + o.proposal_std * counter_normal(keys.proposal, at, k);
        const double accept = counter_uniform(keys.accept, at, k);
        candidates[c * d + k] = std::log(accept) < log_phi_ratio(xi, from[k]) ? xi : from[k];
      }
    }
    model.evaluate(candidates, g_candidates);
    runs += chains;
    for (std::size_t c = 0; c < chains; ++c) {
      const std::size_t at = c * length + step;
      const bool in = limit_state_or_failure(g_candidates[c]) <= b;  // a NaN candidate is a failure: in
      accepted += in;
      const std::size_t from = in ? c : std::size_t(-1);
      for (std::size_t k = 0; k < d; ++k) {
        next.u[at * d + k] = from != std::size_t(-1) ? candidates[c * d + k] : next.u[(at - 1) * d + k];
      }
      next.g[at] = in ? g_candidates[c] : next.g[at - 1];
    }
  }
  next.acceptance_rate = static_cast<double>(accepted) / static_cast<double>(chains * (length - 1));
  return next;
}

}  // namespace

SubsetResult subset_simulation(LimitStateModel& model, const SubsetOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("subset simulation: " + why);
  const SubsetKeys keys{stream_key(o.seed, kPurposeStart), stream_key(o.seed, kPurposeProposal),
                        stream_key(o.seed, kPurposeAccept)};
  const std::size_t d = model.dimension();
  const std::size_t n = o.samples_per_level;
  const auto chains = static_cast<std::size_t>(std::llround(static_cast<double>(n) * o.conditional_probability));
  const auto length = static_cast<std::size_t>(std::llround(1.0 / o.conditional_probability));
  SubsetResult r;
  // Level 0.
  SubsetLevel level;
  level.u.resize(n * d);
  level.g.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < d; ++k) level.u[i * d + k] = counter_normal(keys.start, counter(0, i, 0), k);
  }
  model.evaluate(level.u, level.g);
  r.runs += n;
  level.acceptance_rate = 1.0;
  double probability = 1.0, cov2 = 0.0;
  std::vector<std::uint8_t> indicator;  // of the current level's points, chain-major (level 0: in order)
  for (std::uint32_t j = 0;; ++j) {
    // The p0-quantile of this level's g: the threshold of the next.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const double ga = limit_state_or_failure(level.g[a]), gb = limit_state_or_failure(level.g[b]);
      return ga < gb;
    });
    const auto g_at = [&](std::size_t rank) { return limit_state_or_failure(level.g[order[rank]]); };
    const double b = 0.5 * (g_at(chains - 1) + g_at(chains));
    const bool last = !(b > 0.0) || j == o.max_levels;
    const double threshold = last ? 0.0 : b;
    std::size_t below = 0;
    for (double v : level.g) below += !(v > threshold);
    const double p = static_cast<double>(below) / static_cast<double>(n);
    level.threshold = threshold;
    level.conditional_probability = p;
    indicator.assign(n, 0);
    if (j == 0) {
      for (std::size_t i = 0; i < n; ++i) indicator[i] = !(level.g[i] > threshold);
    } else {  // level points are stored chain-major
      for (std::size_t i = 0; i < n; ++i) indicator[i] = !(level.g[i] > threshold);
      level.gamma = chain_correlation_factor(indicator, chains, length, p);
    }
    const double prior = probability;  // P of this level's conditioning event
    probability *= p;
    if (p > 0.0) cov2 += (1.0 - p) / (static_cast<double>(n) * p) * (1.0 + level.gamma);
    r.levels.push_back(level);
    if (last) {
      r.converged = !(b > 0.0);
      r.message = r.converged ? fmt::format("converged after {} levels", j + 1)
                              : fmt::format("max_levels = {} reached before the threshold reached 0 (b = {:.4g}): "
                                            "P_f is the last level's share of g <= 0 times {:.3g}; with none, P_f is "
                                            "below {:.3g}",
                                            o.max_levels, b, prior, prior);
      break;
    }
    level = conditional_level(model, o, keys, level, order, b, j, chains, length, r.runs);
  }
  r.probability = probability;
  r.cov = probability > 0.0 ? std::sqrt(cov2) : std::nan("");
  return r;
}

}  // namespace rths
