// rths: Monte Carlo robustness studies of controllers for real-time hybrid simulation.
#include <exception>
#include <malloc.h>
#include <fmt/core.h>
#include <filesystem>
#include <map>
#include <string>

#include "cli/mpi_ranks.hpp"
#include "commands.hpp"
#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"
#include "rths/simulation/batch.hpp"
#include "rths/simulation/criteria.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/version.hpp"
#include "util/available_cpus.hpp"

namespace {

/// The folder `find` returns, or why there is none.
std::string shipped(std::filesystem::path (*find)()) {
  try {
    return find().string();
  } catch (const std::exception& e) {
    return std::string("none: ") + e.what();
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Buffers of a megabyte or more (records, reference responses, the kernel's logs, histories)
  // come from mmap and go back to the system when freed. Left to itself, glibc raises this
  // threshold after the first such buffer is freed and serves later ones from the heap, where
  // they fragment: a full study's peak memory was 80 MB higher.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  CLI::App app{"rths: virtual real-time hybrid simulation (RTHS) benchmark engine.\n"
               "Simulates the RTHS benchmark of Silva et al. (2020) with its PI-P, the published controllers "
               "(SMC, AMB, NSMC, ASMC) and yours, and reports the benchmark's criteria " +
               rths::criteria_span_text() + "."};
  app.set_version_flag("--version", [] {
    std::string targets;
    for (const auto& t : rths::simd_targets_compiled()) targets += (targets.empty() ? "" : ", ") + t;
    std::string in_use;
    try {
      in_use = rths::simd_target_in_use();
    } catch (const std::exception& e) {
      in_use = std::string("none: ") + e.what();
    }
    const auto mpi = rths::cli::find_mpi_module();
    return std::string(rths::kVersion) + " (" + rths::kGitCommit + "), numerics version " +
           std::to_string(rths::kNumericsVersion) + "\nbatched kernel: " +
           std::to_string(rths::kBatchLanes) + " lanes; SIMD targets compiled: " + targets + "; in use: " + in_use +
           " (RTHS_SIMD_TARGET=baseline pins the lowest)\nthreads: " + std::to_string(rths::available_cpus()) +
           " by default (the CPUs this process may use: its affinity mask and cgroup quota; --threads N sets them)" +
           "\nMPI: " +
           (mpi.empty() ? std::string("no module (built without MPI): use --shard K/N on a cluster")
                        : mpi.string() + " (loaded only by rths run under mpirun/srun)") +
           "\nlibrary: " + rths::library_directory().string() + "\ndata: " + shipped(rths::data_directory) +
           "\nanalysis scripts: " + shipped(rths::analysis_directory);
  });
  app.require_subcommand(1);
  std::map<CLI::App*, rths::cli::Command> commands;
  for (auto add : {rths::cli::add_run_command, rths::cli::add_summary_command, rths::cli::add_export_command, rths::cli::add_merge_command,
                   rths::cli::add_sensitivity_command, rths::cli::add_report_command,
                   rths::cli::add_simulate_command, rths::cli::add_reproduce_command,
                   rths::cli::add_controllers_command, rths::cli::add_parameters_command, rths::cli::add_tune_command,
                   rths::cli::add_reliability_command, rths::cli::add_stability_command}) {
    auto command = add(app);
    commands[app.get_subcommands({}).back()] = std::move(command);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {  // CLI11 would only say one is required
      std::string names;
      for (const auto* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
      fmt::print(stderr, "rths: error: unknown command '{}': expected one of {}\n", argv[1], names);
      return 2;
    }
    // app.exit prints the help, the version or the error; a command line rths cannot take is
    // bad input, exit status 2 like every other (CLI11's own codes are 100 and up).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, command] : commands) {
      if (sub->parsed()) return command();
    }
  } catch (const rths::InputError& e) {
    fmt::print(stderr, "rths: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rths: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
