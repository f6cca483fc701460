// The datasets of one run's time histories, as both the history file of `rths simulate
// --history` (at its root) and the results file's kept histories (in a group per run) store
// them: docs/history-format.md.
#pragma once

#include <array>
#include <span>

#include "rths/io/hdf5_file.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths {

/// t, x1..x3, x1_ref..x3_ref, x_m, f_m, y_gc and the group "controller" with the controller's
/// signals, into `group`. `reference_m` are the reference structure's floors, at least as long
/// as the history.
void write_history_datasets(h5::Id group, const TimeHistory& history,
                            const std::array<std::span<const double>, 3>& reference_m);

}  // namespace rths
