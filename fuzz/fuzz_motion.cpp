// Fuzz target: one of the motion-file readers, chosen at build time (RTHS_FUZZ_READER = 0 text,
// 1 AT2, 2 MATLAB). Any input must give a record or InputError, never a crash or a hang.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "rths/error.hpp"
#include "rths/io/motion_files.hpp"
#include "rths/model/ground_motion.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rths::fuzz::MemoryFile file(data, size, "");
  if (!file.ok()) return 0;
  try {
#if RTHS_FUZZ_READER == 0
    auto cols = rths::read_motion_text(file.path());
#elif RTHS_FUZZ_READER == 1
    auto cols = rths::read_motion_at2(file.path());
#else
    auto cols = rths::read_motion_mat(file.path());
#endif
    // What the engine does next with a record: validate it and sample it briefly.
    if (cols.time_s.size() < 1'000'000) {
      const auto g = rths::GroundMotion::from_record("fuzz", std::move(cols.time_s), std::move(cols.accel_mps2), "fuzz");
      if (g.duration_s() < 2.0) (void)g.sample_half_steps(1.0, 1.0 / 4096.0);
    }
  } catch (const rths::InputError&) {
  }
  return 0;
}
