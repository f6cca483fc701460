// Campaign throughput: runs/s of a small study (PI-P and SMC, case 1, El Centro) on 1 and 2
// threads, and the speed-up. Target on the 2-core CI machine: speed-up >= 1.8.
// Usage: rths_bench_campaign [samples (default 64)]
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <unistd.h>

#include "rths/campaign/campaign_runner.hpp"

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::max(1, std::atoi(argv[1])) : 64;
  const std::string text = fmt::format(
      "name = \"bench\"\nseed = 3\nsamples = {}\ncases = [1]\nmotions = [\"el-centro\"]\n"
      "[controllers.PI-P]\ntype = \"pi-p\"\n[controllers.SMC]\ntype = \"smc\"\n",
      samples - 1);
  const rths::Campaign campaign(rths::Study::from_text(text, "bench.toml"));
  const auto dir = std::filesystem::temp_directory_path() / ("rths-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  double rate1 = 0.0;
  for (int threads : {1, 2}) {
    rths::CampaignRunOptions o;
    o.threads = threads;
    o.output = dir / fmt::format("bench-{}.h5", threads);
    o.progress = rths::CampaignRunOptions::Progress::kNone;
    const auto s = rths::run_campaign(campaign, o);
    const double rate = static_cast<double>(s.runs_done_now) / s.seconds;
    if (threads == 1) rate1 = rate;
    fmt::print("{} thread{}: {} runs in {:.2f} s = {:.2f} runs/s{}\n", threads, threads > 1 ? "s" : " ",
               s.runs_done_now, s.seconds, rate,
               threads > 1 ? fmt::format("  (speed-up {:.2f}x)", rate / rate1) : "");
  }
  std::filesystem::remove_all(dir);
  return 0;
}
