// One run of a study, replayed exactly as its campaign ran it: `rths simulate --study`, and
// rths.simulate(study=...) in Python. A run is a pure function of its key (sample, controller,
// case, motion), so the replay is the run its results file holds, with the time histories when
// asked.
#pragma once

#include <cstdint>
#include <string>

#include "rths/campaign/campaign.hpp"

namespace rths {

/// The labels of the run to replay, as the study names them.
struct RunReplayRequest {
  std::uint64_t sample = 0;  ///< 0 .. num_samples − 1 (0 is the nominal plant when the study has one)
  std::string controller;    ///< a [controllers.LABEL]
  std::string case_label;    ///< a case's label ("1" for benchmark case 1, a case file's name)
  std::string motion;        ///< a motion's label
  bool record_history = false;
  /// Put before the names in messages: "--" on the command line ("--controller 'X' is not in
  /// study ..."), empty where they are arguments of the same name (Python).
  std::string name_prefix;
};

struct RunReplay {
  RunKey key;
  SimulationResult result;
  SimulationOptions options;
  PlantParameters plant;
};

/// Throws InputError naming the label and the study's labels, or the sample range; and when the
/// study's results file holds runs of another numerics version (the replay would not be them).
/// With histories and [stability] delay_tolerance, the tolerance is searched (Campaign::run
/// leaves it out of history replays).
RunReplay replay_run(const Campaign& campaign, const RunReplayRequest& request);

}  // namespace rths
