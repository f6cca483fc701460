#include "rths/io/history_writer.hpp"

#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include "rths/io/hdf5_file.hpp"
#include "rths/version.hpp"

namespace rths {
namespace {

void write_contents(const std::filesystem::path& path, const Scenario& scenario,
                    const SimulationResult& result, const RunMetadata& m) {
  const TimeHistory& h = *result.history;
  h5::Handle file = h5::create_file(path);
  const h5::Id root = file.id();
  h5::write_attribute(root, "format", std::string("rths-history"));
  h5::write_attribute(root, "format_version", std::int64_t{1});
  h5::write_attribute(root, "rths_version", std::string(kVersion));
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
  h5::write_attribute(root, "a3_per_s", m.plant.a3_per_s);
  h5::write_attribute(root, "beta1_per_s", m.plant.beta1_per_s);
  h5::write_attribute(root, "beta2_per_s2", m.plant.beta2_per_s2);
  h5::write_attribute(root, "ke_N_per_m", m.plant.specimen_stiffness_N_per_m);
  h5::write_attribute(root, "plant_gain", m.plant.command_gain);
  h5::write_attribute(root, "status", std::string(to_string(result.status)));
  h5::write_attribute(root, "message", result.message);
  h5::write_attribute(root, "force_saturated", std::int64_t{result.force_saturated ? 1 : 0});
  for (int j = 0; j < kNumCriteria; ++j) {
    std::string name = "J";  // (not "J" + ...: g++ 12 warns falsely, -Wrestrict)
    name += std::to_string(j + 1);
    h5::write_attribute(root, name, result.criteria[j]);
  }

  const auto n = h.t_s.size();
  auto ref = [&](int floor) {
    return std::span<const double>(scenario.reference.floor_displacement_m[floor].data(), n);
  };
  h5::write_vector(root, "t", h.t_s, "s", "tick time t_k = k dt");
  h5::write_vector(root, "x1", h.x1_m, "m", "numerical substructure floor 1 displacement (target x_d)");
  h5::write_vector(root, "x2", h.x2_m, "m", "numerical substructure floor 2 displacement");
  h5::write_vector(root, "x3", h.x3_m, "m", "numerical substructure floor 3 displacement");
  h5::write_vector(root, "x1_ref", ref(0), "m", "reference structure floor 1 displacement");
  h5::write_vector(root, "x2_ref", ref(1), "m", "reference structure floor 2 displacement");
  h5::write_vector(root, "x3_ref", ref(2), "m", "reference structure floor 3 displacement");
  h5::write_vector(root, "x_m", h.x_m_m, "m", "measured specimen displacement");
  h5::write_vector(root, "f_m", h.f_m_N, "N", "measured specimen force");
  h5::write_vector(root, "y_gc", h.y_gc_m, "m", "actuator command");
  {
    h5::Handle group = h5::create_group(root, "controller");
    for (std::size_t s = 0; s < h.signal_info.size(); ++s) {
      const auto& info = h.signal_info[s];
      h5::write_vector(group.id(), info.name, h.signals[s], info.unit, info.description);
    }
  }
  h5::close_file(file, path);
}

}  // namespace

void write_history_file(const std::filesystem::path& path, const Scenario& scenario,
                        const SimulationResult& result, const RunMetadata& metadata) {
  if (!result.history) throw std::runtime_error("write_history_file: the run kept no history");
  auto tmp = path;
  tmp += ".tmp-";
  tmp += std::to_string(::getpid());
  try {
    write_contents(tmp, scenario, result, metadata);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write history file '" + path.string() + "': " + ec.message());
  }
}

}  // namespace rths
