// Ground excitation a_g(t) (docs/model.md §3): a recorded accelerogram with linear interpolation
// between its samples, or the benchmark's chirp; scaled by an intensity factor when sampled.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rths/huge_page_allocator.hpp"

namespace rths {

/// Linear chirp a_g = sin(2π(f0 t + (f1 − f0) t²/(2T))) over [0, T] (times the intensity).
struct ChirpParameters {
  double start_frequency_Hz = 0.1;  ///< f0, Hz (> 0)
  double end_frequency_Hz = 40.0;   ///< f1, Hz (> f0)
  double duration_s = 90.0;         ///< T, s (> 0); the run lasts T
};

class GroundMotion {
 public:
  /// A record: times strictly increasing from t ≥ 0 (s), accelerations in m/s², at least two
  /// samples, all finite. `source` names where it came from, for messages.
  static GroundMotion from_record(std::string name, std::vector<double> time_s,
                                  std::vector<double> accel_mps2, const std::string& source);
  static GroundMotion chirp(const ChirpParameters& p = {});

  /// "el-centro", "kobe", "morgan-hill" (the shipped records) or "chirp".
  static GroundMotion benchmark(std::string_view name);
  /// True for the four names benchmark() accepts.
  static bool is_benchmark_name(std::string_view name);

  /// A user's file, by extension: .AT2 (PEER NGA, in g), .mat (MATLAB: a 2×N or N×2 double
  /// matrix, time and acceleration in m/s²), anything else two-column text/CSV (time s,
  /// acceleration m/s²; an optional header line with a note; '#' comments). Errors name the
  /// file and the line.
  static GroundMotion from_file(const std::filesystem::path& path);

  /// A benchmark name or, failing that, a file path.
  static GroundMotion from_name_or_file(const std::string& name_or_path);

  const std::string& name() const { return name_; }
  /// The run lasts until this time, s (the record's last time, or the chirp's T).
  double duration_s() const;
  /// Number of loop ticks t_k = k·dt with t_k ≤ duration: floor(duration/dt) + 1.
  int num_ticks(double dt_s) const;
  /// Unscaled a_g at time t (m/s²); a record is held at its end values outside its span.
  double at(double t_s) const;
  /// intensity·a_g at the half-step times j·dt/2, j = 0 .. 2(num_ticks − 1): every time an RK4
  /// stage needs.
  TickSeries sample_half_steps(double intensity, double dt_s) const;

  /// What the file's reader passed over, once each (a skipped header line, the .mat matrices not
  /// read): MotionColumns::notes. The commands print them as warnings.
  const std::vector<std::string>& notes() const { return notes_; }

  bool is_chirp() const { return is_chirp_; }
  const std::vector<double>& record_time_s() const { return time_s_; }
  const std::vector<double>& record_accel_mps2() const { return accel_mps2_; }

 private:
  std::string name_;
  bool is_chirp_ = false;
  ChirpParameters chirp_;
  std::vector<double> time_s_;
  std::vector<double> accel_mps2_;
  std::vector<std::string> notes_;
};

}  // namespace rths
