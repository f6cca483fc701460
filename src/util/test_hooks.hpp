// Test hooks: places in the engine where a test can stop a process at a chosen point of its
// progress, or make it fail, through the environment. They let tests aim a kill -9 or a fault at
// a moment defined by progress (the 3rd commit, half of it written, the results file written but
// not yet renamed) instead of by wall-clock time, so that they hold on a slow or fast machine.
// Without the variables set, every hook is a no-op (one cached getenv per variable).
//
//   RTHS_TEST_HOLD=POINT           hold (block until killed) when POINT is reached
//   RTHS_TEST_HOLD_NOTIFY=FILE     created when the process holds, for the test to wait on
//   RTHS_TEST_FAULT=POINT          throw std::runtime_error("test fault at POINT") there
//   RTHS_TEST_FAULT=kernel-logic-error
//                                  the batched kernel throws std::logic_error (a kernel defect)
//
// Points: "commit-K" (after this process's K-th journal commit is on disk), "commit-K-half"
// (half of the K-th commit's bytes written), "results-tmp" (results file written as a
// temporary, before the rename), and the fault points named in campaign_runner.cpp.
#pragma once

#include <string_view>

namespace rths::test_hooks {

/// Blocks forever (until the process is killed) when RTHS_TEST_HOLD names `point`.
void hold_point(std::string_view point);

/// Throws std::runtime_error when RTHS_TEST_FAULT names `point`.
void fault_point(std::string_view point);

/// Throws std::logic_error("test fault: a kernel defect") when RTHS_TEST_FAULT is
/// "kernel-logic-error": what a defect in the batched kernel raises, which must stop a campaign
/// rather than be retried run by run.
void kernel_fault_point();

/// True when RTHS_TEST_HOLD or RTHS_TEST_FAULT is set at all (lets callers skip building names).
bool active();

}  // namespace rths::test_hooks
