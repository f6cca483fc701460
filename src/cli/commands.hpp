// The rths command-line subcommands. Each add_* registers its options on the app and returns
// the function to run once parsing succeeded.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace rths {
struct Study;
}

namespace rths::cli {

using Command = std::function<int()>;

Command add_simulate_command(CLI::App& app);
Command add_reproduce_command(CLI::App& app);
Command add_run_command(CLI::App& app);
Command add_summary_command(CLI::App& app);
Command add_export_command(CLI::App& app);
Command add_merge_command(CLI::App& app);
Command add_sensitivity_command(CLI::App& app);
Command add_report_command(CLI::App& app);
Command add_controllers_command(CLI::App& app);
Command add_parameters_command(CLI::App& app);
Command add_tune_command(CLI::App& app);
Command add_reliability_command(CLI::App& app);
Command add_stability_command(CLI::App& app);

/// Prints what the study reader noticed on stderr: its warnings ("rths: warning: ...") and notes
/// ("rths: note: ...", a motion file's skipped header).
void print_study_messages(const Study& study);

/// Validator: the option's value must parse as a finite number.
const CLI::Validator& finite_number();

}  // namespace rths::cli
