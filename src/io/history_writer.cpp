#include "rths/io/history_writer.hpp"

#include "rths/plant/plant_parameter_schema.hpp"

#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include "io/history_datasets.hpp"
#include "rths/io/hdf5_file.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/version.hpp"

namespace rths {
namespace {

void write_contents(h5::Id root, const Scenario& scenario, const SimulationResult& result, const RunMetadata& m) {
  h5::write_attribute(root, "format", std::string("rths-history"));
  h5::write_attribute(root, "format_version", std::int64_t{1});
  h5::write_attribute(root, "rths_version", std::string(kVersion));
  h5::write_attribute(root, "numerics_version", kNumericsVersion);
  h5::write_attribute(root, "git_commit", std::string(kGitCommit));
  h5::write_attribute(root, "controller", m.controller);
  h5::write_attribute(root, "case", m.case_name);
  h5::write_attribute(root, "motion", m.motion);
  h5::write_attribute(root, "intensity", m.intensity);
  h5::write_attribute(root, "fidelity", std::string(to_string(m.fidelity)));
  h5::write_attribute(root, "tracking_signal", std::string(to_string(m.tracking_signal)));
  h5::write_attribute(root, "seed", static_cast<std::int64_t>(m.noise_key.seed));
  h5::write_attribute(root, "noise_stream", static_cast<std::int64_t>(m.noise_key.stream));
  h5::write_attribute(root, "dt_s", scenario.dt_s);
  for (const auto& p : plant_parameter_schema()) h5::write_attribute(root, p.history_attribute, p.value_in(m.plant));
  h5::write_attribute(root, "plant_gain", m.plant.command_gain);
  h5::write_attribute(root, "status", std::string(to_string(result.status)));
  h5::write_attribute(root, "message", result.message);
  h5::write_attribute(root, "force_saturated", std::int64_t{result.force_saturated ? 1 : 0});
  for (int j = 0; j < kNumCriteria; ++j) {
    std::string name = "J";  // (not "J" + ...: g++ 12 warns falsely, -Wrestrict)
    name += std::to_string(j + 1);
    h5::write_attribute(root, name, result.criteria[j]);
  }
  const auto& ref = scenario.reference;
  write_history_datasets(root, *result.history,
                         {ref.floor_displacement_m(0), ref.floor_displacement_m(1), ref.floor_displacement_m(2)});
}

}  // namespace

void write_history_file(const std::filesystem::path& path, const Scenario& scenario,
                        const SimulationResult& result, const RunMetadata& metadata) {
  if (!result.history) throw std::runtime_error("write_history_file: the run kept no history");
  h5::write_file_atomically(path, "history file", "history-tmp",
                            [&](h5::Id root) { write_contents(root, scenario, result, metadata); });
}

}  // namespace rths
