// Where the wall time of a study goes: reading it and preparing its campaign, the runs, and
// writing the results file (the kept histories' replays included), on a given thread count, in
// this process (the rths program adds its own start, some 12 ms). Then the wall time projected
// at 16 and 64 threads if only the runs scale with the threads (Amdahl's law: the parts outside
// the runs stay as they are; the runs' own scaling, about 1.75x on 2 threads here, makes the
// projection a bound).
// Usage: rths_bench_study_split STUDY.toml [threads (default 2)]
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <unistd.h>

#include "rths/campaign/campaign.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/study/study.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: rths_bench_study_split STUDY.toml [threads (default 2)]\n");
    return 2;
  }
  const int threads = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const rths::Campaign campaign(rths::Study::from_file(argv[1]));
  const double prepare_s = std::chrono::duration<double>(Clock::now() - start).count();
  const auto dir = std::filesystem::temp_directory_path() / ("rths-bench-split-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  rths::CampaignRunOptions o;
  o.threads = threads;
  o.output = dir / "split.h5";
  o.progress = rths::CampaignRunOptions::Progress::kNone;
  const auto s = rths::run_campaign(campaign, o);
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::filesystem::remove_all(dir);
  const double outside_s = prepare_s + s.write_seconds;
  fmt::print("{}: {} runs on {} threads in {:.2f} s\n", argv[1], s.runs_done_now, threads, total_s);
  fmt::print("  reading the study, preparing the campaign  {:8.2f} s\n", prepare_s);
  fmt::print("  the runs (and their journal commits)       {:8.2f} s\n", s.seconds);
  fmt::print("  writing the results, replaying histories   {:8.2f} s\n", s.write_seconds);
  fmt::print("  outside the runs                            {:8.2f} s ({:.1f} %)\n", outside_s, 100.0 * outside_s / total_s);
  for (const int t : {16, 64}) {
    fmt::print("  projected at {:2} threads: {:.2f} s (runs {:.2f} s, the rest as measured)\n", t,
               outside_s + s.seconds * threads / t, s.seconds * threads / t);
  }
  return 0;
}
