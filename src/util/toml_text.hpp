// Pieces of TOML text that read back exactly: what rths writes when it composes a study (the
// tuner's best study, the Python and MATLAB interfaces' studies).
#pragma once

#include <string>

namespace rths {

/// A TOML basic string ("..." with the needed escapes).
std::string toml_string(const std::string& s);
/// A bare key when it may be one, else a quoted one.
std::string toml_key(const std::string& k);
/// A TOML float that reads back to the same bits (shortest round trip; always a float).
std::string toml_double(double x);

}  // namespace rths
