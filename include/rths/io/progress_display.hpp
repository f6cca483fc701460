// Progress of a long command on stderr: done/total, rate and ETA, as a bar redrawn on a terminal
// or a plain log line now and then (for files, pipes and batch schedulers).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace rths {

enum class ProgressMode {
  kAuto,  ///< a bar on a terminal, log lines otherwise
  kBar,
  kLog,
  kNone,
};

/// "42s", "3m07s", "1h05m"; "--" for an unknown (non-finite or negative) duration.
std::string format_duration(double seconds);

class ProgressDisplay {
 public:
  /// `total` items (of `unit`, e.g. "runs"), `already` of them done before this process started
  /// (they count as done but not in the rate).
  ProgressDisplay(ProgressMode mode, double log_interval_s, std::uint64_t total, std::uint64_t already,
                  std::string unit);

  /// `done_now` items done by this process; redraws at most every 0.2 s (bar) or log interval
  /// unless `force`. `note` is appended (e.g. "best 7.9").
  void update(std::uint64_t done_now, bool force = false, const std::string& note = {});
  /// The last update, and a newline after a bar.
  void finish(std::uint64_t done_now, const std::string& note = {});

 private:
  using Clock = std::chrono::steady_clock;
  ProgressMode mode_;
  std::uint64_t total_, already_;
  double log_interval_s_;
  std::string unit_;
  Clock::time_point start_, last_;
};

}  // namespace rths
