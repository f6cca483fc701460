// `rths merge OUT.h5 SHARD.h5...`: one results file from the shards of a study.
#include <fmt/core.h>
#include <optional>

#include "commands.hpp"
#include "rths/error.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/campaign/shard_merge.hpp"
#include "rths/campaign/history_replay.hpp"

namespace rths::cli {
namespace {

struct MergeArgs {
  std::string output;
  std::vector<std::string> shards;
  std::string study;
  bool overwrite = false;
};

int run_merge(const MergeArgs& a) {
  std::vector<std::filesystem::path> paths(a.shards.begin(), a.shards.end());
  ResultsFile merged = merge_shards(paths);
  std::error_code ec;
  if (std::filesystem::exists(a.output, ec) && !a.overwrite) {
    const auto [hash, name] = ResultsFile::read_identity(a.output);
    if (hash != merged.study_hash) {
      throw InputError("'" + a.output + "' holds results of study '" + name + "'; use --overwrite to replace it");
    }
  }
  std::optional<Campaign> campaign;
  if (!a.study.empty()) {
    campaign.emplace(Study::from_file(a.study));
    if (campaign->study().hash() != merged.study_hash) {
      throw InputError("--study '" + a.study + "' is not the study the shards ran (hash " + campaign->study().hash() +
                       " vs " + merged.study_hash + ")");
    }
  } else if (merged.study_text.find("[histories]") != std::string::npos) {
    fmt::print(stderr, "rths: note: give --study STUDY.toml to keep the time histories the study asks for\n");
  }
  merged.write(a.output, campaign ? history_source(*campaign, merged) : ResultsFile::HistorySource{});
  fmt::print(stderr, "rths: merged {} shards of study '{}' ({} runs) into {}\n", paths.size(), merged.study_name,
             merged.runs_done(), a.output);
  return 0;
}

}  // namespace

Command add_merge_command(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Combine the shard files of one study (rths run --shard K/N, or MPI ranks) into one results file. "
      "Refuses shards of another study, duplicates, missing or incomplete shards, naming them.");
  sub->add_option("output", args->output, "Merged results file (.h5)")->required();
  sub->add_option("shards", args->shards, "Shard files")->required()->check(CLI::ExistingFile);
  sub->add_option("--study", args->study, "The study file, to replay and keep the time histories it asks for")
      ->check(CLI::ExistingFile);
  sub->add_flag("--overwrite", args->overwrite, "Replace an existing results file of another study");
  return [args] { return run_merge(*args); };
}

}  // namespace rths::cli
