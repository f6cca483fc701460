// The lock that makes one process at a time run a study into a results file: an advisory lock
// (flock) on the study's journal, held for the run's lifetime. The kernel releases it when the
// holder exits, however it exits: kill -9 leaves no stale lock. Readers (`rths summary` of the
// results so far) take no lock; shards have journals of their own and run side by side.
#pragma once

#include <filesystem>

namespace rths {

class RunLock {
 public:
  /// Locks `journal` (creating it empty if absent). Throws InputError naming the journal and, when
  /// it can be found (/proc/locks), the process that holds it.
  explicit RunLock(const std::filesystem::path& journal);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  /// Empties the locked journal (for --overwrite: the lock stays on the same file).
  void truncate();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace rths
