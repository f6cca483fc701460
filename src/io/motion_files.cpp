#include "rths/io/motion_files.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "io/formats_module.hpp"
#include "rths/error.hpp"
#include "rths/io/mat_file_check.hpp"
#include "rths/types.hpp"

namespace rths {
namespace {

std::string where(const std::filesystem::path& path, std::size_t line) {
  return "motion file '" + path.string() + "', line " + std::to_string(line);
}

bool is_separator(char c) { return c == ',' || c == ';' || c == ' ' || c == '\t' || c == '\r'; }

/// Splits a line into fields on separators (runs of blanks count once; commas do not merge).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_separator(line[j])) ++j;
    out.push_back(line.substr(i, j - i));
    while (j < line.size() && (line[j] == ' ' || line[j] == '\t' || line[j] == '\r')) ++j;
    if (j < line.size() && (line[j] == ',' || line[j] == ';')) ++j;
    i = j;
  }
  return out;
}

/// Parses a whole field as a finite double; false otherwise.
bool parse_double(std::string_view field, double& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const auto* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, out);
  return ec == std::errc{} && ptr == end && std::isfinite(out);
}

std::ifstream open(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open motion file '" + path.string() + "'");
  return in;
}

}  // namespace

MotionColumns read_motion_text(const std::filesystem::path& path) {
  auto in = open(path);
  MotionColumns out;
  std::string line;
  std::size_t number = 0;
  bool seen_data_or_header = false;
  while (std::getline(in, line)) {
    ++number;
    std::string_view view(line);
    const auto first = view.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || view[first] == '#') continue;
    const auto fields = split_fields(view);
    double t = 0.0;
    double a = 0.0;
    const bool numeric = fields.size() == 2 && parse_double(fields[0], t) && parse_double(fields[1], a);
    if (!numeric) {
      if (!seen_data_or_header) {  // one header line is allowed before the data
        seen_data_or_header = true;
        continue;
      }
      throw InputError(where(path, number) + ": expected two finite numbers (time s, "
                       "acceleration m/s²), got '" + line + "'");
    }
    seen_data_or_header = true;
    out.time_s.push_back(t);
    out.accel_mps2.push_back(a);
  }
  if (in.bad()) throw InputError("error reading motion file '" + path.string() + "'");
  return out;
}

MotionColumns read_motion_at2(const std::filesystem::path& path) {
  auto in = open(path);
  std::string line;
  std::size_t number = 0;
  for (int i = 0; i < 3; ++i) {
    if (!std::getline(in, line)) {
      throw InputError("motion file '" + path.string() + "': AT2 header ends at line " +
                       std::to_string(number) + ", expected 4 header lines");
    }
    ++number;
  }
  if (!std::getline(in, line)) {
    throw InputError("motion file '" + path.string() + "': AT2 header has no NPTS/DT line 4");
  }
  ++number;
  // Either "NPTS=  3930, DT=   .0100 SEC" (NGA) or "3930   .0100   NPTS, DT" (older files).
  long npts = -1;
  double dt = 0.0;
  {
    std::string upper = line;
    for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    auto number_after = [&](const std::string& key, double& value) {
      const auto pos = upper.find(key);
      if (pos == std::string::npos) return false;
      auto p = upper.find_first_of("0123456789.+-", pos + key.size());
      if (p == std::string::npos) return false;
      auto e = upper.find_first_not_of("0123456789.+-E", p);
      return parse_double(std::string_view(upper).substr(p, e == std::string::npos ? e : e - p),
                          value);
    };
    double n = 0.0;
    bool found = false;
    if (upper.find('=') != std::string::npos) {
      found = number_after("NPTS", n) && number_after("DT", dt);
    } else {
      const auto fields = split_fields(line);
      found = fields.size() >= 2 && parse_double(fields[0], n) && parse_double(fields[1], dt);
    }
    // At most 10^8 samples (over 11 days at 100 Hz): larger counts are corrupt headers.
    if (found && n >= 2.0 && n <= 1e8 && n == std::floor(n)) npts = static_cast<long>(n);
    if (npts <= 1 || !(dt > 0.0) || !std::isfinite(dt)) {
      throw InputError(where(path, number) + ": expected 'NPTS= <count>, DT= <step> SEC' with "
                       "count >= 2 and step > 0, got '" + line + "'");
    }
  }
  MotionColumns out;
  out.accel_mps2.reserve(static_cast<std::size_t>(std::min(npts, 10'000'000L)));
  while (std::getline(in, line)) {
    ++number;
    for (const auto field : split_fields(line)) {
      double a_g = 0.0;
      if (!parse_double(field, a_g)) {
        throw InputError(where(path, number) + ": expected accelerations in g, got '" +
                         std::string(field) + "'");
      }
      if (static_cast<long>(out.accel_mps2.size()) == npts) {
        throw InputError(where(path, number) + ": more values than NPTS = " + std::to_string(npts));
      }
      out.accel_mps2.push_back(a_g * kGravity_mps2);
    }
  }
  if (static_cast<long>(out.accel_mps2.size()) != npts) {
    throw InputError("motion file '" + path.string() + "': NPTS = " + std::to_string(npts) +
                     " but " + std::to_string(out.accel_mps2.size()) + " values follow");
  }
  out.time_s.resize(out.accel_mps2.size());
  for (std::size_t i = 0; i < out.time_s.size(); ++i) out.time_s[i] = static_cast<double>(i) * dt;
  return out;
}

MotionColumns read_motion_mat(const std::filesystem::path& path) {
  mat_file::check_mat_file(path, "motion file");
  return formats::module().read_motion_mat(path);  // matio, in the module that holds HDF5
}

}  // namespace rths
