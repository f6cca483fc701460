// librths_mpi.so: `rths run` on one MPI rank (see mpi_ranks.hpp). Every rank runs one shard
// (shard = rank) into its own file, with serial HDF5; rank 0 then merges them into the study's
// results file and removes them.
#define OMPI_SKIP_MPICXX 1  // the C API only (the deprecated C++ bindings need another library)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <fmt/core.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/mpi_ranks.hpp"
#include "rths/error.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/campaign/shard_merge.hpp"
#include "rths/campaign/history_replay.hpp"
#include "util/available_cpus.hpp"

extern "C" int rths_run_under_mpi(rths::cli::MpiRunRequest* request) {
  using namespace rths;
  CampaignRunOptions o = request->options;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::filesystem::path final_output = o.output.empty() ? request->study.output : o.output;
  int code = 0;
  std::string error;
  std::optional<Campaign> campaign;
  CampaignRunSummary summary;
  try {
    if (o.threads == 0) {  // share the node's cores among the ranks on it
      const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
      const int per_node = local ? std::max(1, std::atoi(local)) : 1;
      o.threads = std::max(1, available_cpus() / per_node);
    }
    o.shard_index = static_cast<std::uint32_t>(rank);
    o.shard_count = static_cast<std::uint32_t>(size);
    o.output = shard_path(final_output, o.shard_index, o.shard_count);
    if (rank != 0) o.progress = CampaignRunOptions::Progress::kNone;
    campaign.emplace(std::move(request->study));
    summary = run_campaign(*campaign, o);
    if (!summary.complete) code = 4;
  } catch (const InputError& e) {
    error = e.what();
    code = 2;
  } catch (const std::exception& e) {
    error = e.what();
    code = 1;
  }
  if (!error.empty()) {
    fmt::print(stderr, "rths: error (rank {}): {}\n", rank, error);
  } else {
    request->print_summary(summary, fmt::format(" (rank {} of {})", rank, size));
  }
  int worst = 0;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0 && worst == 0) {
    try {
      std::vector<std::filesystem::path> shards;
      for (int r = 0; r < size; ++r) shards.push_back(shard_path(final_output, static_cast<std::uint32_t>(r), size));
      ResultsFile merged = merge_shards(shards);
      merged.write(final_output, history_source(*campaign, merged));
      std::error_code ec;
      for (const auto& p : shards) std::filesystem::remove(p, ec);
      fmt::print(stderr, "rths: merged {} ranks into {}\n", size, final_output.string());
    } catch (const std::exception& e) {
      fmt::print(stderr, "rths: error: merging the ranks' shards: {}\n", e.what());
      worst = 1;
    }
  }
  MPI_Bcast(&worst, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
