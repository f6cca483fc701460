#include "util/available_cpus.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

namespace rths {
namespace {

constexpr double kNoQuota = std::numeric_limits<double>::infinity();

/// The CPUs of the affinity mask; 0 when it cannot be read.
int affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;
  return CPU_COUNT(&set);
}

/// Quota / period from a cgroup v2 cpu.max ("max 100000" or "200000 100000"); inf for none.
double v2_quota(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string quota;
  double period = 0.0;
  if (!(in >> quota >> period) || quota == "max" || period <= 0.0) return kNoQuota;
  try {
    return std::stod(quota) / period;
  } catch (...) {
    return kNoQuota;
  }
}

/// Quota / period from cgroup v1 files in `dir` (quota −1: none); inf for none.
double v1_quota(const std::filesystem::path& dir) {
  std::ifstream q(dir / "cpu.cfs_quota_us"), p(dir / "cpu.cfs_period_us");
  double quota = -1.0, period = 0.0;
  if (!(q >> quota) || !(p >> period) || quota <= 0.0 || period <= 0.0) return kNoQuota;
  return quota / period;
}

/// The smallest CPU quota of this process's cgroup and its parents, in CPUs; inf for none.
double cgroup_quota() {
  std::ifstream self("/proc/self/cgroup");
  std::string line;
  double quota = kNoQuota;
  while (std::getline(self, line)) {
    // "0::/user.slice/x.scope" (v2) or "4:cpu,cpuacct:/docker/abc" (v1)
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::filesystem::path path = std::filesystem::path(line.substr(second + 1)).relative_path();
    if (controllers.empty()) {  // cgroup v2: each level may set its own limit
      for (std::filesystem::path p = path;; p = p.parent_path()) {
        quota = std::min(quota, v2_quota(std::filesystem::path("/sys/fs/cgroup") / p / "cpu.max"));
        if (p.empty()) break;
      }
    } else if (("," + controllers + ",").find(",cpu,") != std::string::npos) {
      for (const char* mount : {"/sys/fs/cgroup/cpu,cpuacct", "/sys/fs/cgroup/cpu"}) {
        quota = std::min(quota, v1_quota(std::filesystem::path(mount) / path));
        quota = std::min(quota, v1_quota(mount));  // in a container the cgroup is the mount's root
      }
    }
  }
  return quota;
}

}  // namespace

int available_cpus() {  // read anew each time: the mask may change (taskset -p) while a process runs
  int n = affinity_cpus();
  if (n <= 0) n = static_cast<int>(std::thread::hardware_concurrency());
  const double quota = cgroup_quota();
  if (std::isfinite(quota)) n = std::min(n, static_cast<int>(std::ceil(quota)));
  return std::max(1, n);
}

int threads_or_available(int threads) { return threads > 0 ? threads : available_cpus(); }

}  // namespace rths
