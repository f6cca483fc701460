// The one exception type rths throws for bad input: its message names the file, key or value
// and what was expected. The CLI prints it and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace rths {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace rths
