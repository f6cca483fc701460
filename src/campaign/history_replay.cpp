#include "rths/campaign/history_replay.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rths/simulation/numerics_version.hpp"

namespace rths {
namespace {

/// One history to keep: which run, why, and its scenario (Campaign::scenario_index).
struct Request {
  std::uint64_t sample;
  std::size_t combination;
  std::string reason;
  std::size_t scenario = 0;
};

/// The runs whose histories the policy keeps, at most histories.max_total, in scenario order
/// (every controller's histories of a case and motion one after the other, in the policy's order
/// otherwise): replaying prepares a scenario again, and each is released after its last replay.
std::vector<Request> requested_histories(const Campaign& campaign, const ResultsFile& f) {
  const HistoryPolicy& policy = campaign.study().histories;
  std::vector<Request> requests;
  for (std::size_t c = 0; c < f.combinations.size(); ++c) {
    if (policy.keep == HistoryPolicy::Keep::kNominal) {
      requests.push_back({0, c, "nominal"});
      continue;
    }
    const auto j = static_cast<std::size_t>(policy.criterion);
    auto criterion = [&](std::uint64_t i) { return f.criteria_of(c, i)[j]; };
    std::vector<std::uint64_t> order;
    for (std::uint64_t i = 0; i < f.num_samples; ++i) {
      if (std::isfinite(criterion(i))) order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [&](std::uint64_t a, std::uint64_t b) {
      const double ja = criterion(a), jb = criterion(b);
      return ja != jb ? ja > jb : a < b;
    });
    for (std::size_t r = 0; r < order.size() && r < static_cast<std::size_t>(policy.count); ++r) {
      requests.push_back({order[r], c, fmt::format("worst J{} #{}", policy.criterion + 1, r + 1)});
    }
  }
  if (requests.size() > policy.max_total) {
    fmt::print(stderr, "rths: note: keeping {} of the {} time histories the study asks for (histories.max_total)\n",
               policy.max_total, requests.size());
    requests.resize(policy.max_total);
  }
  for (Request& q : requests) {
    q.scenario = campaign.scenario_index(campaign.run_key(campaign.runs().index(q.combination, q.sample)));
  }
  std::stable_sort(requests.begin(), requests.end(),
                   [](const Request& a, const Request& b) { return a.scenario < b.scenario; });
  return requests;
}

/// The run of `q` replayed with its histories and its reference's floor displacements; the
/// scenario released afterwards when `release` (its last replay), however the replay ends.
std::optional<ResultsFile::KeptHistory> replay(const Campaign& campaign, const Request& q, bool release) {
  const RunKey key = campaign.run_key(campaign.runs().index(q.combination, q.sample));
  struct Release {
    const Campaign& campaign;
    const RunKey& key;
    bool release;
    ~Release() {
      try {
        if (release) campaign.release_scenario(key.case_index, key.motion);
      } catch (...) {  // a mutex that failed to lock: the scenario stays prepared
      }
    }
  } releasing{campaign, key, release};
  auto result = campaign.run(key, true);
  if (!result.history) return std::nullopt;
  ResultsFile::KeptHistory k;
  k.sample = q.sample;
  k.combination = q.combination;
  k.reason = q.reason;
  const auto scenario = campaign.scenario(key.case_index, key.motion);
  const std::size_t n = result.history->t_s.size();
  for (int fl = 0; fl < 3; ++fl) {
    const auto ref = scenario->reference.floor_displacement_m(fl);
    k.reference_m[fl].assign(ref.begin(), ref.begin() + static_cast<long>(n));
  }
  k.history = std::move(*result.history);
  return k;
}

}  // namespace

ResultsFile::HistorySource history_source(const Campaign& campaign, const ResultsFile& f) {
  if (campaign.study().histories.keep == HistoryPolicy::Keep::kNone) return {};
  require_numerics_version(f.numerics_version, f.rths_version,
                           "the results of study '" + f.study_name + "' whose time histories are to be kept",
                           "this rths would replay runs other than those; merge them without --study, or with the "
                           "rths that ran them");
  // Each call returns one replayed history and starts replaying the next, which runs while the
  // caller writes (compresses) this one: the replays, one serial run each, no longer wait for the
  // writing, and at most two histories are in memory at a time.
  struct Replays {
    std::vector<Request> requests;
    std::size_t next = 0;  // the first request not yet started
    std::future<std::optional<ResultsFile::KeptHistory>> ahead;
  };
  auto replays = std::make_shared<Replays>();
  replays->requests = requested_histories(campaign, f);
  auto start_next = [replays, &campaign] {
    const auto& q = replays->requests;
    if (replays->next < q.size()) {
      const std::size_t i = replays->next++;
      const bool last_of_scenario = i + 1 == q.size() || q[i + 1].scenario != q[i].scenario;  // (in scenario order)
      replays->ahead = std::async(std::launch::async, [&campaign, request = q[i], last_of_scenario] {
        return replay(campaign, request, last_of_scenario);
      });
    }
  };
  return [replays, start_next](ResultsFile::KeptHistory& k) {
    if (!replays->ahead.valid()) start_next();  // the first call
    while (replays->ahead.valid()) {
      auto got = replays->ahead.get();  // a replay's exception propagates to the writer
      start_next();
      if (got) {
        k = std::move(*got);
        return true;
      }
    }
    return false;
  };
}

}  // namespace rths
