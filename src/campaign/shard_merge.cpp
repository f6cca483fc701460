#include "rths/campaign/shard_merge.hpp"

#include <algorithm>
#include <fmt/core.h>
#include <map>

#include "rths/error.hpp"

namespace rths {

namespace {

/// Runs of shard `f` still pending.
std::uint64_t pending_in_shard(const ResultsFile& f) {
  return f.run_index().runs_in_shard(f.shard_index, f.shard_count) - f.runs_done();
}

/// Every shard belongs to the same study, is one of the same N, appears once, is complete and
/// is not missing; else InputError naming the file.
void check_shards(const std::vector<ResultsFile>& files, const std::vector<std::filesystem::path>& shards) {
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
    if (f.numerics_version != first.numerics_version) {
      throw InputError(fmt::format("merge: '{}' holds values of numerics version {} (rths {}), but '{}' of numerics "
                                   "version {} (rths {}) (docs/model.md §12); run every shard with one rths",
                                   shards[i].string(), f.numerics_version, f.rths_version, shards[0].string(),
                                   first.numerics_version, first.rths_version));
    }
    if (f.shard_count != count) {
      throw InputError(fmt::format("merge: '{}' is shard {} of {}, but '{}' is one of {}", shards[i].string(),
                                   f.shard_index, f.shard_count, shards[0].string(), count));
    }
    if (f.format_version < 2 && count > 1) {
      throw InputError(fmt::format("merge: '{}' was written by an older rths whose shards hold other runs; run its "
                                   "shards again with this rths",
                                   shards[i].string()));
    }
    if (const auto it = seen.find(f.shard_index); it != seen.end()) {
      throw InputError(fmt::format("merge: shard {} of {} given twice: '{}' and '{}'", f.shard_index, count,
                                   it->second.string(), shards[i].string()));
    }
    seen[f.shard_index] = shards[i];
    if (!f.complete) {
      throw InputError(fmt::format("merge: '{}' (shard {} of {}) is incomplete: {} runs still pending; re-run "
                                   "`rths run STUDY --shard {}/{}` to finish it",
                                   shards[i].string(), f.shard_index, count, pending_in_shard(f), f.shard_index,
                                   count));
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
}

/// The shards' runs in one file: each run must come from exactly one shard.
ResultsFile combine(const std::vector<ResultsFile>& files, const std::vector<std::filesystem::path>& shards) {
  const ResultsFile& first = files.front();
  ResultsFile out = first;
  out.shard_index = 0;
  out.shard_count = 1;
  out.format_version = 2;
  out.histories.clear();
  out.allocate_runs();
  const RunIndex runs = out.run_index();
  std::vector<const std::filesystem::path*> owner(runs.num_runs(), nullptr);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const ResultsFile& f = files[i];
    if (f.sample_values != first.sample_values) {
      throw InputError(fmt::format("merge: '{}' holds other plant samples than '{}'", shards[i].string(), shards[0].string()));
    }
    for (std::size_t c = 0; c < runs.num_combinations(); ++c) {
      for (std::uint64_t s = 0; s < f.num_samples; ++s) {
        if (!f.has_run(c, s)) continue;
        const std::uint64_t run = runs.index(c, s);
        if (owner[run]) {
          throw InputError(fmt::format("merge: run {} (sample {}, {}) is in both '{}' and '{}'", run, s,
                                       out.controllers[runs.combination_key(c).controller], owner[run]->string(),
                                       shards[i].string()));
        }
        owner[run] = &shards[i];
        out.store(c, s, f.record(c, s));
      }
    }
  }
  for (std::uint64_t run = 0; run < owner.size(); ++run) {
    if (!owner[run]) throw InputError(fmt::format("merge: run {} is in no shard", run));
  }
  for (const auto& f : files) {
    out.started_at = std::min(out.started_at, f.started_at);
    out.finished_at = std::max(out.finished_at, f.finished_at);
  }
  out.complete = true;
  return out;
}

}  // namespace

ResultsFile merge_shards(const std::vector<std::filesystem::path>& shards) {
  if (shards.empty()) throw InputError("merge: no shard files given");
  std::vector<ResultsFile> files;
  for (const auto& p : shards) files.push_back(ResultsFile::read(p));
  check_shards(files, shards);
  return combine(files, shards);
}

}  // namespace rths
