// Finding and loading librths_mpi.so (mpi_ranks.hpp): only `rths run` started by mpirun/srun
// loads MPI.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli/mpi_ranks.hpp"
#include "rths/error.hpp"

namespace rths::cli {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

std::filesystem::path find_mpi_module(std::string* looked_in) {
  std::vector<std::filesystem::path> candidates;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "librths_mpi.so");
    candidates.push_back(exe.parent_path() / ".." / RTHS_INSTALL_LIBDIR / "librths_mpi.so");
  }
  std::string tried;
  for (const auto& path : candidates) {
    if (std::filesystem::is_regular_file(path, ec)) return path.lexically_normal();
    tried += (tried.empty() ? "" : ", ") + path.lexically_normal().string();
  }
  if (looked_in) *looked_in = tried;
  return {};
}

int run_over_mpi_ranks(MpiRunRequest& request) {
  std::string tried;
  const auto path = find_mpi_module(&tried);
  if (path.empty()) {
    throw InputError("started by mpirun/srun, but this rths has no MPI module (built without MPI, or librths_mpi.so "
                     "is not installed; looked for " + tried + "): run it without mpirun, or use --shard");
  }
  // RTLD_GLOBAL: Open MPI's own components resolve MPI's symbols when they load.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!module) throw InputError("started by mpirun, but rths's MPI module does not load: " + std::string(dlerror()));
  auto* entry = reinterpret_cast<MpiEntryPoint>(dlsym(module, kMpiEntryPoint));
  if (!entry) throw InputError("rths's MPI module " + path.string() + " has no " + kMpiEntryPoint);
  return entry(&request);  // the module stays loaded: MPI is finalized, not unloaded
}

}  // namespace rths::cli
