#include "rths/campaign/run_replay.hpp"

#include <span>

#include "rths/error.hpp"
#include "rths/io/hdf5_file.hpp"
#include "rths/io/results_file.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/stability/delay_tolerance.hpp"

namespace rths {
namespace {

/// When the study's results file is there, its runs must be of this build's numerics version:
/// else the replay would not be the run the file holds.
void refuse_other_numerics(const Study& st) {
  if (h5::file_format(st.output) != "rths-results" || ResultsFile::read_identity(st.output).first != st.hash()) return;
  const auto [numerics, written_by] = ResultsFile::read_numerics(st.output);
  require_numerics_version(numerics, written_by, "the study's results file '" + st.output.string() + "'",
                           "this replay would not be the run it holds; run the study again (rths run --overwrite), "
                           "or replay with the rths that ran it");
}

template <class List>
std::uint32_t index_of(const List& list, const std::string& label, const std::string& what, const Study& st) {
  std::string known;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].label == label) return static_cast<std::uint32_t>(i);
    known += (known.empty() ? "" : ", ") + list[i].label;
  }
  throw InputError(what + " '" + label + "' is not in study '" + st.name + "' (it has " + known + ")");
}

}  // namespace

RunReplay replay_run(const Campaign& campaign, const RunReplayRequest& request) {
  const Study& st = campaign.study();
  RunReplay out;
  const std::string& p = request.name_prefix;
  out.key.controller = index_of(st.controllers, request.controller, p + "controller", st);
  out.key.case_index = index_of(st.cases, request.case_label, p + "case", st);
  out.key.motion = index_of(st.motions, request.motion, p + "motion", st);
  if (request.sample >= campaign.num_samples()) {
    throw InputError(p + "sample " + std::to_string(request.sample) + ": study '" + st.name + "' has samples 0.." +
                     std::to_string(campaign.num_samples() - 1));
  }
  out.key.sample = request.sample;
  refuse_other_numerics(st);
  out.options = campaign.options(out.key, request.record_history);
  out.result = campaign.run(out.key, request.record_history);
  out.plant = campaign.run_plant(out.key);
  if (request.record_history && st.stability.delay_tolerance) {  // Campaign::run leaves it out of history replays
    record_delay_tolerances(std::span<SimulationResult>(&out.result, 1), std::span<const PlantParameters>(&out.plant, 1),
                            std::span<const SimulationOptions>(&out.options, 1),
                            *campaign.scenario(out.key.case_index, out.key.motion), campaign.controller(out.key.controller),
                            st.stability.tolerance);
  }
  return out;
}

}  // namespace rths
