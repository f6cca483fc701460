#include "rths/io/progress_display.hpp"

#include <unistd.h>

#include <cmath>
#include <fmt/core.h>

namespace rths {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const auto total = static_cast<long>(std::lround(s));
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

ProgressDisplay::ProgressDisplay(ProgressMode mode, double log_interval_s, std::uint64_t total, std::uint64_t already,
                                 std::string unit)
    : total_(total), already_(already), log_interval_s_(log_interval_s), unit_(std::move(unit)),
      start_(Clock::now()), last_(start_) {
  if (mode == ProgressMode::kAuto) mode = ::isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLog;
  mode_ = mode;
}

void ProgressDisplay::update(std::uint64_t done_now, bool force, const std::string& note) {
  if (mode_ == ProgressMode::kNone) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  const double interval = mode_ == ProgressMode::kBar ? 0.2 : log_interval_s_;
  if (!force && since < interval) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::uint64_t done = already_ + done_now;
  const double rate = elapsed > 0 ? static_cast<double>(done_now) / elapsed : 0.0;
  const double eta = rate > 0 && total_ >= done ? static_cast<double>(total_ - done) / rate : NAN;
  const double frac = total_ ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)) : 1.0;
  const std::string extra = note.empty() ? "" : "  " + note;
  if (mode_ == ProgressMode::kBar) {
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    fmt::print(stderr, "\r[{}{}] {}/{} {}  {:.1f} {}/s  ETA {}{}   ", std::string(filled, '#'),
               std::string(width - filled, '.'), done, total_, unit_, rate, unit_, format_duration(eta), extra);
  } else {
    fmt::print(stderr, "rths: {}/{} {} ({:.1f} %), {:.1f} {}/s, elapsed {}, ETA {}{}\n", done, total_, unit_,
               100.0 * frac, rate, unit_, format_duration(elapsed), format_duration(eta), note.empty() ? "" : ", " + note);
  }
}

void ProgressDisplay::finish(std::uint64_t done_now, const std::string& note) {
  update(done_now, true, note);
  if (mode_ == ProgressMode::kBar) fmt::print(stderr, "\n");
}

}  // namespace rths
