#include "rths/io/motion_files.hpp"

#include <algorithm>
#include <cctype>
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

/// A field no locale reads as a number: it holds a letter and is not "nan", "inf" or an
/// exponent form (from_chars reads those).
bool is_text_field(std::string_view field) {
  double ignored = 0.0;
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  const auto* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, ignored);
  if (ec == std::errc{} && ptr == end) return false;
  return std::any_of(field.begin(), field.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; });
}

bool has_text_field(const std::vector<std::string_view>& fields) {
  return std::any_of(fields.begin(), fields.end(), is_text_field);
}

bool is_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// "0,02;0,0123", "0,02 0,0123" (a comma inside each number, another separator between them)
/// or "0,02,0,0123" (commas only: four integer parts, the 2nd and 4th unsigned digits).
bool looks_like_decimal_commas(std::string_view line, const std::vector<std::string_view>& fields) {
  if (line.find(',') == std::string_view::npos) return false;
  std::string dotted(line);
  std::replace(dotted.begin(), dotted.end(), ',', '.');
  const auto dotted_fields = split_fields(dotted);
  double a = 0.0, b = 0.0;
  if (dotted_fields.size() == 2 && parse_double(dotted_fields[0], a) && parse_double(dotted_fields[1], b)) return true;
  if (fields.size() != 4) return false;
  auto integer = [](std::string_view f) {
    if (!f.empty() && (f.front() == '-' || f.front() == '+')) f.remove_prefix(1);
    return is_digits(f);
  };
  return integer(fields[0]) && is_digits(fields[1]) && integer(fields[2]) && is_digits(fields[3]);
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
  std::size_t header_line = 0;  // the line skipped as the header, 0: none
  bool seen_content = false;    // a header or data line
  while (std::getline(in, line)) {
    ++number;
    std::string_view view(line);
    if (!view.empty() && view.back() == '\r') view.remove_suffix(1);
    const auto first = view.find_first_not_of(" \t");
    if (first == std::string_view::npos || view[first] == '#') continue;
    const auto fields = split_fields(view);
    double t = 0.0;
    double a = 0.0;
    if (fields.size() == 2 && parse_double(fields[0], t) && parse_double(fields[1], a)) {
      seen_content = true;
      out.time_s.push_back(t);
      out.accel_mps2.push_back(a);
      continue;
    }
    const bool text = has_text_field(fields);
    if (!seen_content && text) {  // the one header line a file may have
      seen_content = true;
      header_line = number;
      out.notes.push_back("motion file '" + path.string() + "': skipped header line " + std::to_string(number) + ": '" +
                          std::string(view) + "'");
      continue;
    }
    std::string cause;
    if (looks_like_decimal_commas(view, fields)) {
      cause = " (decimal commas? rths reads '.' as the decimal point and ',' as a separator: write 0.02, not 0,02)";
    } else if (text && out.time_s.empty() && header_line != 0) {
      cause = " (a second header line: only the first line may be one, line " + std::to_string(header_line) +
              " was skipped as the header)";
    } else if (text && !out.time_s.empty()) {
      cause = " (text among the data)";
    } else if (fields.size() != 2) {
      cause = " (" + std::to_string(fields.size()) + " fields)";
    }
    throw InputError(where(path, number) + ": expected two finite numbers (time s, acceleration m/s²) separated by "
                     "a comma, semicolon, tab or blanks, got '" + std::string(view) + "'" + cause);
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
      bool comma_in_number = false;  // "DT= 0,0100" or "DT= ,0100" ("NPTS=  3930, DT=" has no digit after it)
      for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        if (line[i] == ',' && std::isdigit(static_cast<unsigned char>(line[i + 1]))) comma_in_number = true;
      }
      throw InputError(where(path, number) + ": expected 'NPTS= <count>, DT= <step> SEC' with "
                       "count >= 2 and step > 0, got '" + line + "'" +
                       (comma_in_number ? " (decimal commas? write .0100, not ,0100 or 0,0100)" : ""));
    }
  }
  MotionColumns out;
  out.accel_mps2.reserve(static_cast<std::size_t>(std::min(npts, 10'000'000L)));
  while (std::getline(in, line)) {
    ++number;
    if (line.find(',') != std::string::npos) {  // AT2 separates by blanks: a comma is a decimal one or foreign
      std::string dotted = line;
      std::replace(dotted.begin(), dotted.end(), ',', '.');
      const auto fields = split_fields(dotted);
      double ignored = 0.0;
      const bool decimal = !fields.empty() && std::all_of(fields.begin(), fields.end(), [&](std::string_view f) {
        return parse_double(f, ignored);
      });
      throw InputError(where(path, number) + ": AT2 values are separated by blanks with '.' the decimal point, got '" +
                       line + "'" + (decimal ? " (decimal commas? write 0.0012, not 0,0012)" : ""));
    }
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
