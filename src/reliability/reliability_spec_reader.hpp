// The reliability room's parser of a study's [reliability] table
// (rths/reliability/reliability_spec.hpp), called by the study reader.
#pragma once

#include <optional>

#include "rths/reliability/reliability_spec.hpp"
#include "study/toml_reader.hpp"

namespace rths {

/// The [reliability] table of `root`, or nullopt without one; InputError "FILE:LINE: key
/// 'reliability.K': ..." for a bad one, and for a study whose plant does not vary
/// (`plant_varies` false: nothing to be uncertain about).
std::optional<ReliabilitySpec> read_reliability_table(const TomlReader& r, const toml::value& root, bool plant_varies);

}  // namespace rths
