#include "rths/model/ground_motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"
#include "rths/io/motion_files.hpp"

namespace rths {
namespace {

struct BenchmarkRecord {
  std::string_view name;
  std::string_view file;
};
constexpr std::array<BenchmarkRecord, 3> kRecords = {{
    {"el-centro", "el_centro_1940.csv"},
    {"kobe", "kobe_1995.csv"},
    {"morgan-hill", "morgan_hill_1984.csv"},
}};

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

GroundMotion GroundMotion::from_record(std::string name, std::vector<double> time_s,
                                       std::vector<double> accel_mps2, const std::string& source) {
  if (time_s.size() != accel_mps2.size()) {
    throw InputError(source + ": " + std::to_string(time_s.size()) + " times but " +
                     std::to_string(accel_mps2.size()) + " accelerations");
  }
  if (time_s.size() < 2) {
    throw InputError(source + ": a record needs at least 2 samples, found " +
                     std::to_string(time_s.size()));
  }
  if (!(time_s.front() >= 0.0)) {
    throw InputError(source + ": the first time is " + std::to_string(time_s.front()) +
                     " s, expected >= 0");
  }
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]) || !std::isfinite(accel_mps2[i])) {
      throw InputError(source + ": sample " + std::to_string(i + 1) + " is not finite");
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      throw InputError(source + ": times must increase strictly; sample " + std::to_string(i + 1) +
                       " (t = " + std::to_string(time_s[i]) + " s) does not");
    }
  }
  GroundMotion g;
  g.name_ = std::move(name);
  g.time_s_ = std::move(time_s);
  g.accel_mps2_ = std::move(accel_mps2);
  return g;
}

GroundMotion GroundMotion::chirp(const ChirpParameters& p) {
  if (!(p.start_frequency_Hz > 0.0) || !(p.end_frequency_Hz > p.start_frequency_Hz) ||
      !(p.duration_s > 0.0) || !std::isfinite(p.end_frequency_Hz) || !std::isfinite(p.duration_s)) {
    throw InputError("chirp: expected 0 < f0 < f1 and T > 0, all finite");
  }
  GroundMotion g;
  g.name_ = "chirp";
  g.is_chirp_ = true;
  g.chirp_ = p;
  return g;
}

bool GroundMotion::is_benchmark_name(std::string_view name) {
  if (name == "chirp") return true;
  return std::any_of(kRecords.begin(), kRecords.end(),
                     [&](const BenchmarkRecord& r) { return r.name == name; });
}

GroundMotion GroundMotion::benchmark(std::string_view name) {
  if (name == "chirp") return chirp();
  for (const auto& r : kRecords) {
    if (r.name == name) {
      const auto path = data_directory() / "benchmark" / std::string(r.file);
      auto cols = read_motion_text(path);
      return from_record(std::string(name), std::move(cols.time_s), std::move(cols.accel_mps2),
                         "motion file '" + path.string() + "'");
    }
  }
  throw InputError("unknown motion '" + std::string(name) +
                   "': expected el-centro, kobe, morgan-hill, chirp or a file path");
}

GroundMotion GroundMotion::from_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("motion file '" + path.string() + "' does not exist or is not a file");
  }
  const std::string ext = lower_extension(path);
  MotionColumns cols = ext == ".at2"   ? read_motion_at2(path)
                       : ext == ".mat" ? read_motion_mat(path)
                                       : read_motion_text(path);
  GroundMotion g = from_record(path.stem().string(), std::move(cols.time_s), std::move(cols.accel_mps2),
                               "motion file '" + path.string() + "'");
  g.notes_ = std::move(cols.notes);
  return g;
}

GroundMotion GroundMotion::from_name_or_file(const std::string& name_or_path) {
  if (is_benchmark_name(name_or_path)) return benchmark(name_or_path);
  std::error_code ec;
  if (std::filesystem::exists(name_or_path, ec)) return from_file(name_or_path);
  const auto absolute = std::filesystem::absolute(name_or_path, ec);
  throw InputError("unknown motion '" + name_or_path + "': no benchmark motion, and no file at " +
                   (ec ? name_or_path : absolute.string()) + "; expected el-centro, kobe, morgan-hill, chirp or an existing file");
}

double GroundMotion::duration_s() const {
  return is_chirp_ ? chirp_.duration_s : time_s_.back();
}

int GroundMotion::num_ticks(double dt_s) const {
  return static_cast<int>(std::floor(duration_s() / dt_s)) + 1;
}

double GroundMotion::at(double t_s) const {
  if (is_chirp_) {
    const double f0 = chirp_.start_frequency_Hz;
    const double f1 = chirp_.end_frequency_Hz;
    const double phase = f0 * t_s + (f1 - f0) * t_s * t_s / (2.0 * chirp_.duration_s);
    return std::sin(2.0 * std::numbers::pi * phase);
  }
  if (t_s <= time_s_.front()) return accel_mps2_.front();
  if (t_s >= time_s_.back()) return accel_mps2_.back();
  const auto it = std::upper_bound(time_s_.begin(), time_s_.end(), t_s);
  const auto i = static_cast<std::size_t>(it - time_s_.begin());
  const double w = (t_s - time_s_[i - 1]) / (time_s_[i] - time_s_[i - 1]);
  return accel_mps2_[i - 1] + w * (accel_mps2_[i] - accel_mps2_[i - 1]);
}

TickSeries GroundMotion::sample_half_steps(double intensity, double dt_s) const {
  const int n_ticks = num_ticks(dt_s);
  const std::size_t n = 2 * static_cast<std::size_t>(n_ticks - 1) + 1;
  TickSeries out(n);
  std::size_t cursor = 1;  // time_s_[cursor-1] <= t < time_s_[cursor] for records
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) * (0.5 * dt_s);
    if (is_chirp_ || t <= time_s_.front() || t >= time_s_.back()) {
      out[j] = intensity * at(t);
      continue;
    }
    while (time_s_[cursor] <= t) ++cursor;
    const double w = (t - time_s_[cursor - 1]) / (time_s_[cursor] - time_s_[cursor - 1]);
    out[j] = intensity * (accel_mps2_[cursor - 1] + w * (accel_mps2_[cursor] - accel_mps2_[cursor - 1]));
  }
  return out;
}

}  // namespace rths
