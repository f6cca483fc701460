#include "io/history_datasets.hpp"

#include <string>

namespace rths {

void write_history_datasets(h5::Id group, const TimeHistory& h,
                            const std::array<std::span<const double>, 3>& reference_m) {
  const std::size_t n = h.t_s.size();
  h5::write_vector(group, "t", h.t_s, "s", "tick time t_k = k dt");
  h5::write_vector(group, "x1", h.x1_m, "m", "numerical substructure floor 1 displacement (target x_d)");
  h5::write_vector(group, "x2", h.x2_m, "m", "numerical substructure floor 2 displacement");
  h5::write_vector(group, "x3", h.x3_m, "m", "numerical substructure floor 3 displacement");
  for (int floor = 0; floor < 3; ++floor) {
    h5::write_vector(group, "x" + std::to_string(floor + 1) + "_ref", reference_m[floor].first(n), "m",
                     "reference structure floor " + std::to_string(floor + 1) + " displacement");
  }
  h5::write_vector(group, "x_m", h.x_m_m, "m", "measured specimen displacement");
  h5::write_vector(group, "f_m", h.f_m_N, "N", "measured specimen force");
  h5::write_vector(group, "y_gc", h.y_gc_m, "m", "actuator command");
  h5::Handle controller = h5::create_group(group, "controller");
  for (std::size_t s = 0; s < h.signal_info.size(); ++s) {
    const auto& info = h.signal_info[s];
    h5::write_vector(controller.id(), info.name, h.signals[s], info.unit, info.description);
  }
}

}  // namespace rths
