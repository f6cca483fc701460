// The text of a study value without its surrounding blanks, for the small parsers of the study
// reader (failure events, tuning constraints).
#pragma once

#include <cctype>
#include <string_view>

namespace rths {

inline std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace rths
