#include "rths/simulation/numerics_version.hpp"

#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/version.hpp"

namespace rths {

void require_numerics_version(std::int64_t found, const std::string& written_by, const std::string& what,
                              const std::string& remedy) {
  if (found == kNumericsVersion) return;
  throw InputError(fmt::format("{} holds values of numerics version {}{}, but this rths {} computes numerics version "
                               "{} (docs/model.md §12): {}",
                               what, found, written_by.empty() ? "" : " (rths " + written_by + ")", kVersion,
                               kNumericsVersion, remedy));
}

}  // namespace rths
