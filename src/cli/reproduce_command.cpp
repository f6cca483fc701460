// `rths reproduce`: the paper reproduction. PI-P and SMC on cases 1–4 with El Centro, printed
// as the papers' J tables, PI-P beside the published Table 4.
#include <fmt/core.h>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rths/control/controller_factory.hpp"
#include "rths/simulation/published_results.hpp"
#include "rths/simulation/simulation.hpp"

namespace rths::cli {
namespace {

struct Setting {
  std::string label;
  std::string controller;
  Fidelity fidelity;
  double plant_gain;
  TrackingSignal tracking;
};

struct ReproduceArgs {
  std::uint64_t seed = 1;
  std::string motion = "el-centro";
  double intensity = 0.4;
};

void print_header() {
  fmt::print("{:<6}{:<10}{:>7}", "case", "ctrl", "J1 ms");
  for (int j = 2; j <= kNumCriteria; ++j) fmt::print("{:>8}", fmt::format("J{} %", j));
  fmt::print("\n");
}

void print_row(const std::string& case_name, const std::string& label, const Criteria& c) {
  fmt::print("{:<6}{:<10}{:>7.1f}", case_name, label, c[0]);
  for (int j = 1; j < kNumCriteria; ++j) fmt::print("{:>8.2f}", c[j]);
  fmt::print("\n");
}

int run_reproduce(const ReproduceArgs& a) {
  const std::vector<Setting> settings = {
      {"PI-P", "pi-p", Fidelity::kSimulink, 1.0261, TrackingSignal::kMeasured},
      {"SMC", "smc", Fidelity::kSimulink, 1.0, TrackingSignal::kEstimate},
      {"PI-P", "pi-p", Fidelity::kExact, 1.0261, TrackingSignal::kMeasured},
      {"SMC", "smc", Fidelity::kExact, 1.0261, TrackingSignal::kMeasured},
  };
  const ControllerContext context{};
  const GroundMotion motion = GroundMotion::from_name_or_file(a.motion);
  std::vector<std::vector<Criteria>> table(settings.size());
  for (int c = 1; c <= 4; ++c) {
    const Scenario scenario = Scenario::make(StructureCase::benchmark(c), motion, a.intensity);
    for (std::size_t s = 0; s < settings.size(); ++s) {
      ControllerSpec spec;
      spec.type = settings[s].controller;
      const auto controller = make_controller(spec, context);
      PlantParameters plant;
      plant.command_gain = settings[s].plant_gain;
      SimulationOptions options;
      options.fidelity = settings[s].fidelity;
      options.tracking_signal = settings[s].tracking;
      options.noise_key = {a.seed, static_cast<std::uint64_t>(c)};
      const auto result = simulate(scenario, plant, *controller, options);
      table[s].push_back(result.criteria);
    }
  }
  fmt::print("Motion {} at intensity {}, nominal plant, noise seed {}.\n\n", motion.name(), a.intensity, a.seed);
  fmt::print("1. As published: fidelity simulink. PI-P with gain 1.0261 and measured x_m, beside the\n"
             "   SMC paper's Table 4 (pub). SMC with its paper's settings: gain 1.0, J1-J5 from x_hat1.\n");
  print_header();
  for (int c = 0; c < 4; ++c) {
    Criteria published;
    for (int j = 0; j < kNumCriteria; ++j) published[j] = kPublishedPiPElCentro[c][j];
    print_row(std::to_string(c + 1), "PI-P", table[0][c]);
    print_row("", "PI-P pub", published);
    print_row("", "SMC", table[1][c]);
  }
  fmt::print("\n2. rths defaults: fidelity exact, gain 1.0261, J1-J5 from the measured x_m.\n");
  print_header();
  for (int c = 0; c < 4; ++c) {
    print_row(std::to_string(c + 1), "PI-P", table[2][c]);
    print_row("", "SMC", table[3][c]);
  }
  return 0;
}

}  // namespace

Command add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* sub = app.add_subcommand(
      "reproduce", "Reproduce the papers' tables: PI-P and SMC, cases 1-4, El Centro, nominal plant");
  sub->add_option("--seed", args->seed, "Sensor-noise seed")->capture_default_str();
  sub->add_option("--motion", args->motion, "Ground motion (name or file)")->capture_default_str();
  sub->add_option("--intensity", args->intensity, "Scale factor on the record")
      ->capture_default_str()->check(finite_number());
  return [args] { return run_reproduce(*args); };
}

}  // namespace rths::cli
