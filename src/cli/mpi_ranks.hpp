// `rths run` over MPI ranks, in a module of its own (librths_mpi.so, built when MPI is found) that
// rths loads only when mpirun/srun started it: no other command loads MPI and its libraries.
#pragma once

#include <filesystem>
#include <string>

#include "rths/campaign/campaign_runner.hpp"
#include "rths/study/study.hpp"

namespace rths::cli {

/// What `rths run` hands the MPI module.
struct MpiRunRequest {
  Study study;
  CampaignRunOptions options;
  /// Prints a rank's one-line summary (`rths run`'s own format); `who` names the rank.
  void (*print_summary)(const CampaignRunSummary& summary, const std::string& who) = nullptr;
};

/// The module's entry point: extern "C" int rths_run_under_mpi(MpiRunRequest*), the exit status.
inline constexpr const char* kMpiEntryPoint = "rths_run_under_mpi";
using MpiEntryPoint = int (*)(MpiRunRequest*);

/// True when started by mpirun/srun (so that MPI_Init will find its peers).
bool launched_by_mpi();

/// The MPI module this rths would load (next to the executable, then in the library directory
/// of an installed rths), or an empty path; `looked_in` (if given) gets the places looked at.
std::filesystem::path find_mpi_module(std::string* looked_in = nullptr);

/// Loads librths_mpi.so (next to the rths executable, or in the library directory it is
/// installed with) and runs the request on this rank: every rank runs one shard, rank 0 merges
/// them. Throws InputError when this rths has no MPI module.
int run_over_mpi_ranks(MpiRunRequest& request);

}  // namespace rths::cli
