#include "rths/stability/delay_tolerance.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/simulation/batch.hpp"

namespace rths {

int DelayToleranceOptions::cap_ticks(double dt_s) const {
  // 1e-9 tick of slack: 30 ms at dt = 1/4000 s is 120 ticks, not 119.99999999999999.
  return std::max(1, static_cast<int>(std::floor(max_delay_ms * 1e-3 / dt_s + 1e-9)));
}

bool DelayToleranceOptions::IsValid(std::string* why) const {
  if (!(max_delay_ms > 0.0 && max_delay_ms <= kMaxDelay_ms)) {
    if (why) *why = fmt::format("max_delay_ms = {}: expected > 0 and <= {} ms", max_delay_ms, kMaxDelay_ms);
    return false;
  }
  return true;
}

PlantParameters with_added_command_delay(const PlantParameters& plant, int added_ticks, double dt_s) {
  PlantParameters p = plant;
  // command_delay_ticks rounds halves up: (own + added) ticks exactly, whatever own's rounding.
  p.command_delay_ms = static_cast<double>(plant.command_delay_ticks(dt_s) + added_ticks) * dt_s * 1e3;
  return p;
}

std::vector<DelayTolerance> find_delay_tolerances(std::span<const PlantParameters> plants, const std::vector<bool>& base_ok,
                                                  double dt_s, const DelayToleranceOptions& options,
                                                  const DelayProbe& probe, std::size_t batch,
                                                  std::span<const int> hints) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("delay tolerance: " + why);
  if (base_ok.size() != plants.size() || (!hints.empty() && hints.size() != plants.size())) {
    throw std::invalid_argument(fmt::format("find_delay_tolerances: {} plants but {} base outcomes and {} hints",
                                            plants.size(), base_ok.size(), hints.size()));
  }
  if (batch == 0) throw std::invalid_argument("find_delay_tolerances: batch must be >= 1");
  const int cap = options.cap_ticks(dt_s);
  // Per run: ok with `lo` ticks (known), not ok with `hi` (cap + 1: beyond the search, taken as
  // not ok); the next probe is the hint's, then its neighbour, then (lo + hi) / 2. Done when
  // hi − lo = 1: the tolerance is lo (capped when lo = cap).
  struct Search {
    int lo = 0, hi = 0;
    std::vector<int> queued;  // hints still to probe, last first
    bool done = false;
  };
  std::vector<DelayTolerance> out(plants.size());
  std::vector<Search> s(plants.size());
  for (std::size_t i = 0; i < plants.size(); ++i) {
    s[i].hi = cap + 1;
    if (!base_ok[i]) s[i].done = true;  // ticks = −1: not ok without added delay
    if (!hints.empty() && hints[i] >= 0) s[i].queued = {std::clamp(hints[i], 1, cap)};
  }
  const auto next_probe = [&](Search& x) {
    while (!x.queued.empty()) {
      const int h = x.queued.back();
      if (h > x.lo && h < x.hi) return h;
      x.queued.pop_back();  // already decided by what is known
    }
    return (x.lo + x.hi) / 2;
  };
  while (true) {
    std::vector<std::size_t> searching;
    for (std::size_t i = 0; i < plants.size(); ++i) {
      if (!s[i].done) searching.push_back(i);
    }
    if (searching.empty()) break;
    for (std::size_t start = 0; start < searching.size(); start += batch) {
      const std::size_t count = std::min(batch, searching.size() - start);
      const std::span<const std::size_t> runs(searching.data() + start, count);
      std::vector<PlantParameters> probed;
      std::vector<int> ticks;
      for (const std::size_t i : runs) {
        ticks.push_back(next_probe(s[i]));
        probed.push_back(with_added_command_delay(plants[i], ticks.back(), dt_s));
      }
      const std::vector<bool> ok = probe(runs, probed);
      if (ok.size() != count) {
        throw std::logic_error(fmt::format("delay tolerance: the probe answered {} runs of {}", ok.size(), count));
      }
      for (std::size_t k = 0; k < count; ++k) {
        Search& x = s[runs[k]];
        DelayTolerance& t = out[runs[k]];
        ++t.runs;
        const bool hinted = !x.queued.empty() && x.queued.back() == ticks[k];
        if (hinted) x.queued.pop_back();
        if (ok[k]) {
          x.lo = ticks[k];
          if (hinted) x.queued.push_back(ticks[k] + 1);  // the first failure is likely the next tick
        } else {
          x.hi = ticks[k];
          if (hinted) x.queued.push_back(ticks[k] - 1);
        }
        if (x.hi - x.lo <= 1) {
          x.done = true;
          t.ticks = x.lo;
          t.capped = x.lo == cap;
        }
      }
    }
  }
  return out;
}

void record_delay_tolerances(std::span<SimulationResult> runs, std::span<const PlantParameters> plants,
                             std::span<const SimulationOptions> options, const Scenario& scene,
                             const Controller& controller, const DelayToleranceOptions& tolerance) {
  if (runs.empty()) return;
  if (plants.size() != runs.size() || options.size() != runs.size()) {
    throw std::invalid_argument("record_delay_tolerances: runs, plants and options differ in number");
  }
  std::vector<bool> base_ok;
  for (const auto& r : runs) base_ok.push_back(r.status == RunStatus::kOk);
  const bool batched = has_batched_form(controller);
  const DelayProbe probe = [&](std::span<const std::size_t> which, std::span<const PlantParameters> probed) {
    std::vector<SimulationOptions> o;
    for (const std::size_t i : which) {
      o.push_back(options[i]);
      o.back().record_history = false;
    }
    std::vector<bool> ok;
    if (batched && which.size() > 1) {
      try {
        for (const auto& r : simulate_batch(scene, probed, controller, o)) ok.push_back(r.status == RunStatus::kOk);
        return ok;
      } catch (const InputError&) {  // a plant the loop refuses: each probe alone, as the runs
        ok.clear();
      }
    }
    for (std::size_t k = 0; k < which.size(); ++k) {
      try {
        ok.push_back(simulate(scene, probed[k], controller, o[k]).status == RunStatus::kOk);
      } catch (const std::exception&) {  // e.g. a delay beyond the plant's range: not ok
        ok.push_back(false);
      }
    }
    return ok;
  };
  // An exact margin (a linear law) is the tolerance to the tick where the outcome follows the
  // linear loop: its whole ticks and the next are probed first (two runs instead of seven).
  std::vector<int> hints(runs.size(), -1);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const double m = runs[i].delay_margin_ms;
    if (runs[i].margin_basis == margin_basis::kExact && std::isfinite(m) && m >= 0.0) {
      hints[i] = static_cast<int>(std::min(std::floor(m * 1e-3 / scene.dt_s), 1e6));
    }
  }
  const auto found =
      find_delay_tolerances(plants, base_ok, scene.dt_s, tolerance, probe, batched ? kBatchLanes : 1, hints);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].delay_tolerance_ms = found[i].ms(scene.dt_s);
    runs[i].delay_tolerance_capped = found[i].capped;
  }
}

}  // namespace rths
