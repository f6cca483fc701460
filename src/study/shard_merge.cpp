#include "rths/study/shard_merge.hpp"

#include <algorithm>
#include <fmt/core.h>
#include <map>

#include "rths/error.hpp"

namespace rths {

ResultsFile merge_shards(const std::vector<std::filesystem::path>& shards) {
  if (shards.empty()) throw InputError("merge: no shard files given");
  std::vector<ResultsFile> files;
  for (const auto& p : shards) files.push_back(ResultsFile::read(p));
  const ResultsFile& first = files.front();
  const std::uint32_t count = first.shard_count;
  std::map<std::uint32_t, std::filesystem::path> seen;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const ResultsFile& f = files[i];
    if (f.study_hash != first.study_hash) {
      throw InputError(fmt::format("merge: '{}' belongs to study '{}' (hash {}), but '{}' to study '{}' (hash {})",
                                   shards[i].string(), f.study_name, f.study_hash, shards[0].string(),
                                   first.study_name, first.study_hash));
    }
    if (f.shard_count != count) {
      throw InputError(fmt::format("merge: '{}' is shard {} of {}, but '{}' is one of {}", shards[i].string(),
                                   f.shard_index, f.shard_count, shards[0].string(), count));
    }
    if (const auto it = seen.find(f.shard_index); it != seen.end()) {
      throw InputError(fmt::format("merge: shard {} of {} given twice: '{}' and '{}'", f.shard_index, count,
                                   it->second.string(), shards[i].string()));
    }
    seen[f.shard_index] = shards[i];
    if (!f.complete) {
      throw InputError(fmt::format("merge: '{}' (shard {} of {}) is incomplete: {} runs still pending; re-run "
                                   "`rths run STUDY --shard {}/{}` to finish it",
                                   shards[i].string(), f.shard_index, count,
                                   [&] {
                                     std::uint64_t total = 0;
                                     for (std::uint64_t r = 0; r < f.num_samples * f.num_combinations(); ++r) {
                                       total += r % count == f.shard_index;
                                     }
                                     return total - f.runs_done();
                                   }(),
                                   f.shard_index, count));
    }
  }
  std::string missing;
  for (std::uint32_t k = 0; k < count; ++k) {
    if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!missing.empty()) {
    throw InputError(fmt::format("merge: study '{}' was split into {} shards; missing shard{} {}", first.study_name,
                                 count, missing.find(',') == std::string::npos ? "" : "s", missing));
  }

  ResultsFile out = first;
  out.shard_index = 0;
  out.shard_count = 1;
  out.histories.clear();
  out.allocate_runs();
  const std::size_t per_sample = out.num_combinations();
  std::vector<const std::filesystem::path*> owner(out.num_samples * per_sample, nullptr);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const ResultsFile& f = files[i];
    if (f.sample_values != first.sample_values) {
      throw InputError(fmt::format("merge: '{}' holds other plant samples than '{}'", shards[i].string(), shards[0].string()));
    }
    for (std::size_t c = 0; c < per_sample; ++c) {
      const auto& comb = f.combinations[c];
      for (std::uint64_t s = 0; s < f.num_samples; ++s) {
        if (comb.status[s] == kPendingStatus) continue;
        const std::uint64_t run = s * per_sample + c;
        if (owner[run]) {
          throw InputError(fmt::format("merge: run {} (sample {}, {}) is in both '{}' and '{}'", run, s,
                                       out.controllers[c / (out.cases.size() * out.motions.size())],
                                       owner[run]->string(), shards[i].string()));
        }
        owner[run] = &shards[i];
        auto& dst = out.combinations[c];
        dst.status[s] = comb.status[s];
        std::copy_n(comb.criteria.begin() + static_cast<long>(s * 9), 9, dst.criteria.begin() + static_cast<long>(s * 9));
        dst.stop_time_s[s] = comb.stop_time_s[s];
        dst.peak_force_N[s] = comb.peak_force_N[s];
        dst.force_saturated[s] = comb.force_saturated[s];
        dst.message[s] = comb.message[s];
      }
    }
  }
  for (std::uint64_t run = 0; run < owner.size(); ++run) {
    if (!owner[run]) throw InputError(fmt::format("merge: run {} is in no shard", run));
  }
  std::string started = first.started_at, finished = first.finished_at;
  for (const auto& f : files) {
    started = std::min(started, f.started_at);
    finished = std::max(finished, f.finished_at);
  }
  out.started_at = started;
  out.finished_at = finished;
  out.complete = true;
  return out;
}

}  // namespace rths
