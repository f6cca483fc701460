#include <algorithm>
#include <catch2/catch.hpp>

#include "rths/control/controller_factory.hpp"
#include "rths/io/hdf5_file.hpp"
#include "rths/io/history_writer.hpp"
#include "test_util.hpp"

using namespace rths;

TEST_CASE("a run's time histories round-trip through the HDF5 history file") {
  const auto el = GroundMotion::benchmark("el-centro");
  const auto scenario = Scenario::make(StructureCase::benchmark(3), GroundMotion::from_record(
      "short", {0.0, 0.5, 1.0, 2.0}, {0.0, 1.0, -1.0, 0.0}, "test"), 1.0);
  ControllerSpec spec;
  spec.type = "smc";
  const auto smc = make_controller(spec, {kDt_s, {}});
  SimulationOptions o;
  o.record_history = true;
  const auto r = simulate(scenario, {}, *smc, o);
  REQUIRE(r.history);
  test::TempDir dir;
  const auto path = dir.path() / "h.h5";
  write_history_file(path, scenario, r, {"smc", "3", "short", 1.0, Fidelity::kExact, TrackingSignal::kMeasured, {1, 0}, {}});
  REQUIRE(std::filesystem::exists(path));
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    CHECK(e.path().filename() == "h.h5");  // no temporary left behind
  }
  const h5::Handle f = h5::open_file_read(path);
  CHECK(std::ranges::equal(h5::read_vector(f.id(), "t"), r.history->t_s));
  CHECK(std::ranges::equal(h5::read_vector(f.id(), "x1"), r.history->x1_m));
  CHECK(std::ranges::equal(h5::read_vector(f.id(), "y_gc"), r.history->y_gc_m));
  CHECK(std::ranges::equal(h5::read_vector(f.id(), "x1_ref"), scenario.reference.floor_displacement_m(0)));
  CHECK(std::ranges::equal(h5::read_vector(f.id(), "controller/x_hat1"), r.history->signals[0]));
  CHECK(std::ranges::equal(h5::read_vector(f.id(), "controller/e"), r.history->signals[4]));
  CHECK(h5::read_string_attribute(f.id(), "controller") == "smc");
  CHECK(h5::read_string_attribute(f.id(), "status") == "ok");
  CHECK(h5::read_double_attribute(f.id(), "J2") == r.criteria[1]);
  CHECK(h5::read_double_attribute(f.id(), "ke_N_per_m") == 1.19e6);
}
