// How many CPUs this process may use: what "all cores" means for every command, the Python
// module and the MEX (threads = 0).
#pragma once

namespace rths {

/// The CPUs of this process's affinity mask (sched_getaffinity: taskset, a batch scheduler's or
/// a container's cpuset), at most its cgroup's CPU quota rounded up (cgroup v2 cpu.max of its
/// cgroup and each parent, or v1 cpu.cfs_quota_us / cpu.cfs_period_us); at least 1. The
/// machine's core count (std::thread::hardware_concurrency) only when neither can be read.
int available_cpus();

/// `threads` when positive, else available_cpus().
int threads_or_available(int threads);

}  // namespace rths
