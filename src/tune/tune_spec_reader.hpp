// The tune room's parser of a study's [tune] table (rths/tune/tune_spec.hpp), called by the study
// reader with the study's controller entries (the tuned one must be among them).
#pragma once

#include <optional>
#include <vector>

#include "rths/study/study.hpp"
#include "study/toml_reader.hpp"

namespace rths {

/// The [tune] table of `root`, or nullopt without one; InputError "FILE:LINE: key 'tune.K': ..."
/// for a bad one.
std::optional<TuneSpec> read_tune_table(const TomlReader& r, const toml::value& root,
                                        const std::vector<ControllerEntry>& controllers);

}  // namespace rths
