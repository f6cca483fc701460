// Controllers from linear blocks (type = "blocks"): each block type against an analytic or
// hand-computed response, MIMO input order, the benchmark's PI-P written as blocks bit for bit
// equal to the built-in PI-P (alone and in batches), MATLAB files, and the study's errors.
#include <catch2/catch.hpp>
#include <matio.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "rths/control/block_diagram.hpp"
#include "rths/control/blocks_controller.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/study/study.hpp"
#include "rths/stats/summary.hpp"
#include "rths/types.hpp"
#include "test_util.hpp"

using namespace rths;

namespace {

BlockSpec block(const std::string& name, const std::string& type, std::vector<std::string> inputs) {
  BlockSpec b;
  b.name = name;
  b.type = type;
  b.where = "test:1";
  b.inputs = std::move(inputs);
  return b;
}

BlockDiagramSpec diagram_of(std::vector<BlockSpec> blocks, const std::string& output) {
  BlockDiagramSpec s;
  s.blocks = std::move(blocks);
  s.output = output;
  s.where = "test:0";
  return s;
}

/// The diagram's output for input x_d = u (the other inputs 0), after update at tick k.
struct Driver {
  const BlockDiagram& d;
  std::vector<double> xc, xd, dxc, sig;
  explicit Driver(const BlockDiagram& diagram)
      : d(diagram), xc(static_cast<std::size_t>(diagram.num_continuous_states()), 0.0),
        xd(static_cast<std::size_t>(diagram.num_discrete_states()), 0.0), dxc(xc.size(), 0.0),
        sig(static_cast<std::size_t>(diagram.num_signals()), 0.0) {}
  double tick(long long k, double x_d, double x_m = 0.0) {
    const double in[5] = {x_d, 0.0, 0.0, x_m, 0.0};
    d.evaluate<true, double>(in, xc.data(), xd.data(), dxc.data(), k, sig.data());
    return sig[static_cast<std::size_t>(d.output_signal())];
  }
  /// One RK4 step of the continuous states over dt with the inputs held.
  void rk4(double dt, double x_d) {
    const double in[5] = {x_d, 0.0, 0.0, 0.0, 0.0};
    const std::size_t n = xc.size();
    std::vector<double> k1(n), k2(n), k3(n), k4(n), x(n);
    auto f = [&](const std::vector<double>& state, std::vector<double>& out) {
      d.evaluate<false, double>(in, state.data(), xd.data(), out.data(), 0, sig.data());
    };
    f(xc, k1);
    for (std::size_t i = 0; i < n; ++i) x[i] = xc[i] + 0.5 * dt * k1[i];
    f(x, k2);
    for (std::size_t i = 0; i < n; ++i) x[i] = xc[i] + 0.5 * dt * k2[i];
    f(x, k3);
    for (std::size_t i = 0; i < n; ++i) x[i] = xc[i] + dt * k3[i];
    f(x, k4);
    for (std::size_t i = 0; i < n; ++i) xc[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
};

/// One variable for write_mat(): name, class and type, size, column-major data.
struct MatVar {
  const char* name;
  matio_classes cls;
  matio_types type;
  std::size_t rows, cols;
  const void* data;
};

/// Writes the variables to a MATLAB v5 file with matio (as MATLAB's save('-v7') would).
void write_mat(const std::filesystem::path& p, const std::vector<MatVar>& vars, matio_compression compression = MAT_COMPRESSION_NONE) {
  mat_t* mat = Mat_CreateVer(p.string().c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  for (const auto& v : vars) {
    std::size_t dims[2] = {v.rows, v.cols};
    matvar_t* m = Mat_VarCreate(v.name, v.cls, v.type, 2, dims, const_cast<void*>(v.data), 0);
    REQUIRE(Mat_VarWrite(mat, m, compression) == 0);
    Mat_VarFree(m);
  }
  Mat_Close(mat);
}

MatVar real(const char* name, std::size_t rows, std::size_t cols, const double* data) {
  return {name, MAT_C_DOUBLE, MAT_T_DOUBLE, rows, cols, data};
}

std::string study_with(const std::string& blocks, const std::string& output = "y") {
  return "name = \"blocks-test\"\nseed = 1\nsamples = 2\ncases = [1]\nmotions = [\"el-centro\"]\n"
         "[controllers.B]\ntype = \"blocks\"\noutput = \"" + output + "\"\n" + blocks;
}

}  // namespace

TEST_CASE("a continuous first-order block integrated by RK4 follows the exponential") {
  auto tf = block("y", "transfer-function", {"x_d"});
  const double tau = 0.05;
  tf.num = {1.0};
  tf.den = {tau, 1.0};
  const BlockDiagram d(diagram_of({tf}, "y"), kDt_s);
  REQUIRE(d.num_continuous_states() == 1);
  Driver run(d);
  double worst = 0.0;
  for (int k = 0; k < 2048; ++k) {
    const double y = run.tick(k, 1.0);
    worst = std::max(worst, std::fabs(y - (1.0 - std::exp(-k * kDt_s / tau))));
    run.rk4(kDt_s, 1.0);
  }
  INFO("largest error " << worst);
  CHECK(worst < 1e-11);  // RK4: local error ~ (dt/tau)^5/120 = 2e-14 per step, over 2048 steps
}

TEST_CASE("a z-domain block is its difference equation, and ts holds the output between samples") {
  auto tf = block("y", "transfer-function", {"x_d"});
  tf.domain = "z";
  tf.num = {0.5, 0.2};
  tf.den = {1.0, -0.7};  // y_k = 0.5 u_k + 0.2 u_{k-1} + 0.7 y_{k-1}
  const BlockDiagram d(diagram_of({tf}, "y"), kDt_s);
  Driver run(d);
  double y_prev = 0.0, u_prev = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double u = std::sin(0.3 * k) + 0.1 * k;
    const double expected = 0.5 * u + 0.2 * u_prev + 0.7 * y_prev;
    CHECK(run.tick(k, u) == Approx(expected).epsilon(1e-13));
    y_prev = expected;
    u_prev = u;
  }
  // Sampled every 4 ticks: the output changes at ticks 0, 4, 8 … only.
  tf.ts_s = 4 * kDt_s;
  tf.has_ts = true;
  const BlockDiagram slow(diagram_of({tf}, "y"), kDt_s);
  Driver run4(slow);
  double held = run4.tick(0, 1.0);
  for (int k = 1; k < 12; ++k) {
    const double y = run4.tick(k, 1.0 + k);
    if (k % 4 == 0) {
      CHECK(y != held);
      held = y;
    } else {
      CHECK(y == held);
    }
  }
}

TEST_CASE("Tustin's rule on a second-order block equals the cascade of two first-order Tustin filters") {
  // 1/((s+1)(s+2)) by Tustin = (Tustin of 1/(s+1)) · (Tustin of 1/(s+2)): the substitution
  // s = (2/dt)(z-1)/(z+1) maps a product to the product.
  const double dt = 0.01;
  auto second = block("y", "transfer-function", {"x_d"});
  second.num = {1.0};
  second.den = {1.0, 3.0, 2.0};
  second.discretize = "tustin";
  auto first_a = block("a", "transfer-function", {"x_d"});
  first_a.num = {1.0};
  first_a.den = {1.0, 1.0};
  first_a.discretize = "tustin";
  auto first_b = block("y", "transfer-function", {"a"});
  first_b.num = {1.0};
  first_b.den = {1.0, 2.0};
  first_b.discretize = "tustin";
  const BlockDiagram d2(diagram_of({second}, "y"), dt);
  const BlockDiagram cascade(diagram_of({first_a, first_b}, "y"), dt);
  CHECK(d2.num_continuous_states() == 0);
  Driver run2(d2), run_c(cascade);
  for (int k = 0; k < 400; ++k) {
    const double u = k < 10 ? 0.0 : std::cos(0.05 * k);
    CHECK(run2.tick(k, u) == Approx(run_c.tick(k, u)).margin(1e-13));
  }
}

TEST_CASE("gain, sum with signs, saturation, converters and MIMO inputs in their order") {
  auto g = block("g", "gain", {"x_d"});
  g.gain = 3.0;
  auto s = block("s", "sum", {"g", "-x_m"});
  auto sat = block("sat", "saturation", {"s"});
  sat.lower = -1.0;
  sat.upper = 2.0;
  auto ss = block("y", "state-space", {"sat", "x_m"});
  ss.a = Eigen::MatrixXd(0, 0);
  ss.b = Eigen::MatrixXd(0, 2);
  ss.c = Eigen::MatrixXd(1, 0);
  ss.d = Eigen::MatrixXd(1, 2);
  ss.d << 1.0, 10.0;  // y = sat + 10 x_m
  const BlockDiagram d(diagram_of({ss, sat, s, g}, "y"), kDt_s);  // any order in the study
  CHECK(d.order() == std::vector<std::string>{"g", "s", "sat", "y"});
  Driver run(d);
  CHECK(run.tick(0, 0.5, 0.25) == (3.0 * 0.5 - 0.25) + 10.0 * 0.25);
  CHECK(run.tick(1, 2.0, 0.0) == 2.0);     // saturated at upper
  CHECK(run.tick(2, -1.0, 0.5) == -1.0 + 5.0);  // 3·(-1) - 0.5 saturated at lower, + 10·0.5
  auto ad = block("y", "ad", {"x_d"});
  const BlockDiagram q(diagram_of({ad}, "y"), kDt_s);
  Driver qr(q);
  CHECK(qr.tick(0, 0.1) == analog_to_digital(0.1, ConverterOptions{}));
  CHECK(qr.tick(1, 9.0) == analog_to_digital(ConverterOptions{}.range, ConverterOptions{}));  // clipped, then quantized
}

TEST_CASE("PI-P written as blocks gives the built-in PI-P's J1-J9 bit for bit, alone and in batches") {
  const Study study = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "studies" / "pi-p-as-blocks.toml");
  REQUIRE(study.controllers.size() == 2);
  REQUIRE(study.controllers[1].spec.type == "blocks");
  const Campaign campaign(study);
  REQUIRE(campaign.batched(1));
  const std::uint64_t samples = test::kSanitized ? 3 : campaign.num_samples();
  for (std::uint32_t k = 0; k < study.cases.size(); ++k) {
    std::vector<RunKey> pi_p, blocks;
    for (std::uint64_t i = 0; i < samples; ++i) {
      pi_p.push_back({i, 0, k, 0});
      blocks.push_back({i, 1, k, 0});
    }
    const auto a = campaign.run_batch(pi_p);
    const auto b = campaign.run_batch(blocks);
    for (std::uint64_t i = 0; i < samples; ++i) {
      INFO("case " << study.cases[k].label << ", sample " << i);
      REQUIRE(a[i].status == RunStatus::kOk);
      CHECK(b[i].status == a[i].status);
      for (int j = 0; j < kNumCriteria; ++j) CHECK(std::bit_cast<std::uint64_t>(b[i].criteria[j]) == std::bit_cast<std::uint64_t>(a[i].criteria[j]));
      CHECK(b[i].peak_force_N == a[i].peak_force_N);
    }
    // One run alone (the 1-lane path) equals its lane.
    const auto alone = campaign.run(blocks[1]);
    for (int j = 0; j < kNumCriteria; ++j) CHECK(std::bit_cast<std::uint64_t>(alone.criteria[j]) == std::bit_cast<std::uint64_t>(b[1].criteria[j]));
  }
}

TEST_CASE("a state-space block from a MATLAB file written by matio equals the same block inline") {
  test::TempDir dir;
  // A lead filter as state space: x' = -a0 x + u, y = (b0 - b1 a0) x + b1 u (column-major A, B, C, D).
  const double b1 = 50.0, b0 = 8000.0, a0 = 8000.0;
  const double A[1] = {-a0}, B[1] = {1.0}, C[1] = {b0 - b1 * a0}, D[1] = {b1};
  write_mat(dir.path() / "lead.mat", {real("A", 1, 1, A), real("B", 1, 1, B), real("C", 1, 1, C), real("D", 1, 1, D)},
            MAT_COMPRESSION_ZLIB);
  const std::string from_file = "[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\nfile = \"lead.mat\"\ninput = \"x_m\"\n";
  const std::string inline_abcd = "[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\na = [[-8000.0]]\nb = [[1.0]]\n"
                                  "c = [[-392000.0]]\nd = [[50.0]]\ninput = \"x_m\"\n";
  const Study s1 = Study::from_text(study_with(from_file), (dir.path() / "s.toml").string(), dir.path());
  const Study s2 = Study::from_text(study_with(inline_abcd), (dir.path() / "s.toml").string(), dir.path());
  const Campaign c1(s1), c2(s2);
  const auto r1 = c1.run({1, 0, 0, 0});
  const auto r2 = c2.run({1, 0, 0, 0});
  CHECK(r1.status == r2.status);
  for (int j = 0; j < kNumCriteria; ++j) CHECK(std::bit_cast<std::uint64_t>(r1.criteria[j]) == std::bit_cast<std::uint64_t>(r2.criteria[j]));
  // The .mat file is part of the study's identity.
  CHECK(s1.hash() != Study::from_text(study_with(inline_abcd), "s.toml", dir.path()).hash());
  // Column-major as MATLAB stores it: a 2x2 A and a 1x2 C written by matio read back in place,
  // and the block's response equals the same matrices inline.
  {
    const double a2[4] = {-10.0, 3.0, -2.0, -20.0};  // column-major: A = [-10 -2; 3 -20]
    const double b2[2] = {1.0, 0.5}, c2[2] = {4.0, -1.0}, d2[1] = {0.0};
    write_mat(dir.path() / "two.mat", {real("A", 2, 2, a2), real("B", 2, 1, b2), real("C", 1, 2, c2), real("D", 1, 1, d2)});
    const Study f = Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\nfile = \"two.mat\"\ninput = \"x_m\"\n"),
                                     (dir.path() / "s.toml").string(), dir.path());
    const Study i = Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\n"
                                                "a = [[-10.0, -2.0], [3.0, -20.0]]\nb = [[1.0], [0.5]]\nc = [[4.0, -1.0]]\nd = [[0.0]]\n"
                                                "input = \"x_m\"\n"),
                                     "s.toml", dir.path());
    const auto rf = Campaign(f).run({0, 0, 0, 0});
    const auto ri = Campaign(i).run({0, 0, 0, 0});
    for (int j = 0; j < kNumCriteria; ++j) CHECK(std::bit_cast<std::uint64_t>(rf.criteria[j]) == std::bit_cast<std::uint64_t>(ri.criteria[j]));
  }
  // Not a real double matrix, and non-finite entries: refused naming the variable.
  {
    const std::int32_t ints[1] = {3};
    const double unit[1] = {1.0};
    write_mat(dir.path() / "bad.mat", {{"A", MAT_C_INT32, MAT_T_INT32, 1, 1, ints}, real("B", 1, 1, unit), real("C", 1, 1, unit),
                                       real("D", 1, 1, unit)});
    CHECK_THROWS_WITH(Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\nfile = \"bad.mat\"\ninput = \"x_m\"\n"),
                                       "s.toml", dir.path()),
                      Catch::Contains("variable 'A': expected a real double matrix"));
  }
  {
    const double nan_value[1] = {std::nan("")}, unit[1] = {1.0};
    write_mat(dir.path() / "nan.mat", {real("A", 1, 1, unit), real("B", 1, 1, unit), real("C", 1, 1, nan_value), real("D", 1, 1, unit)});
    CHECK_THROWS_WITH(Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\nfile = \"nan.mat\"\ninput = \"x_m\"\n"),
                                       "s.toml", dir.path()),
                      Catch::Contains("A, B, C and D must be finite"));
  }
  CHECK_THROWS_WITH(Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\nfile = \"none.mat\"\ninput = \"x_m\"\n"), "s.toml", dir.path()),
                    Catch::Contains("s.toml:12: key 'controllers.B.block[1].file'") && Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\nfile = \"" +
                                                (std::filesystem::path(RTHS_SOURCE_DIR) / "fuzz/corpus/motion_mat/struct_cell_v5.mat").string() +
                                                "\"\ninput = \"x_m\"\n"), "s.toml", dir.path()),
                    Catch::Contains("no variable 'A'"));
}

TEST_CASE("a blocks study's errors name the file, line and key") {
  auto refused = [](const std::string& blocks, const std::string& expected, const std::string& output = "y") {
    INFO(blocks);
    CHECK_THROWS_WITH(Study::from_text(study_with(blocks, output), "s.toml"), Catch::Contains(expected));
  };
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"gain\"\ninput = \"x_q\"\n", "block 'y' (gain): unknown signal 'x_q'");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"gain\"\ninput = \"z\"\n[[controllers.B.block]]\nname = \"z\"\n"
          "type = \"sum\"\ninputs = [\"y\", \"-x_m\"]\n",
          "algebraic loop through blocks y, z");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\nnum = [1.0, 2.0, 3.0]\nden = [1.0, 1.0]\ninput = \"x_m\"\n",
          "improper transfer function");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"state-space\"\na = [[0.0, 1.0], [-1.0, 0.0]]\nb = [[1.0]]\nc = [[1.0, 0.0]]\n"
          "d = [[0.0]]\ninput = \"x_m\"\n",
          "B is 1x1; expected 2x1");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\ndomain = \"z\"\nts = 0.001\nnum = [1.0]\nden = [1.0, 0.5]\n"
          "input = \"x_m\"\n",
          "ts = 0.001 s is not a multiple of the loop step");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"gain\"\ngain = nan\ninput = \"x_m\"\n", "key 'controllers.B.block[1].gain': expected a finite number");
  // The output key by its full path and its own line (8), not the table's (6), which reads like the study's `output`.
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"gain\"\ninput = \"x_m\"\n",
          "s.toml:8: key 'controllers.B.output': unknown signal 'q'", "q");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"integrator\"\ninput = \"x_m\"\n",
          "s.toml:11: key 'controllers.B.block[1].type': unknown block type 'integrator'");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"gain\"\nnum = [1.0]\ninput = \"x_m\"\n", "controllers.B.block[1]");
  refused("[[controllers.B.block]]\nname = \"y\"\ntype = \"gain\"\ninput = \"x_m\"\n[tune]\ncontroller = \"B\"\nobjective = \"p95(J4)\"\n"
          "budget = 10\n[tune.parameters.gain]\nlower = 0.5\nupper = 2.0\n",
          "key 'tune.parameters.gain': controller 'B' (blocks) has no parameter 'gain'; it takes output, block; the "
          "numbers of its [[...block]] tables cannot be searched");
  // A strictly proper block breaks a loop: this one runs.
  const std::string loop_ok = "[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\nnum = [100.0]\nden = [1.0, 100.0]\n"
                              "input = \"e\"\n[[controllers.B.block]]\nname = \"e\"\ntype = \"sum\"\ninputs = [\"x_d\", \"-y\"]\n";
  CHECK_NOTHROW(Study::from_text(study_with(loop_ok), "s.toml"));
  CHECK(Study::from_text(study_with(loop_ok), "s.toml").warnings.empty());
  // Unstable poles: the study reads (the controller runs), with a warning naming the block.
  const Study unstable = Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\n"
                                                     "num = [1.0]\nden = [1.0, -2.0]\ninput = \"x_m\"\n"), "s.toml");
  REQUIRE(unstable.warnings.size() == 1);
  CHECK_THAT(unstable.warnings[0], Catch::Contains("s.toml:6: controller 'B' (blocks) has unstable poles (y: s = 2+0i)"));
  const Study discrete = Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\n"
                                                     "domain = \"z\"\nnum = [1.0]\nden = [1.0, -1.5]\ninput = \"x_m\"\n"), "s.toml");
  REQUIRE(discrete.warnings.size() == 1);
  CHECK_THAT(discrete.warnings[0], Catch::Contains("y: z = 1.5"));
  // Marginal poles count (Re = 0 is not stable): an undamped oscillator 1/(s² + 100²) warns,
  // an integrator 1/s and a discrete integrator 1/(z − 1) do not, nor does a damped pole.
  const auto warnings_of = [&](const std::string& den, const std::string& domain = "s") {
    return Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\n"
                                       "domain = \"" + domain + "\"\nnum = [1.0]\nden = " + den + "\ninput = \"x_m\"\n"),
                            "s.toml").warnings;
  };
  const auto oscillator = warnings_of("[1.0, 0.0, 10000.0]");
  REQUIRE(oscillator.size() == 1);
  CHECK_THAT(oscillator[0], Catch::Contains("unstable poles (y: s = ") && Catch::Contains("+100i"));
  CHECK(warnings_of("[1.0, 0.0]").empty());
  CHECK(warnings_of("[1.0, -1.0]", "z").empty());
  CHECK(warnings_of("[1.0, 20.0, 10000.0]").empty());
  REQUIRE(warnings_of("[1.0, 1.0]", "z").size() == 1);  // z = −1: on the unit circle
}

TEST_CASE("the blocks example reads its MATLAB file and its compensator tracks the nominal plant") {
  const Study study = Study::from_file(std::filesystem::path(RTHS_SOURCE_DIR) / "examples" / "blocks" / "compare.toml");
  REQUIRE(study.controllers.size() == 3);
  REQUIRE(study.controllers[2].spec.type == "blocks");
  CHECK(study.warnings.empty());
  const Campaign campaign(study);
  const auto inv = campaign.run({0, 2, 0, 0});  // sample 0: the nominal plant, case 1
  const auto smc = campaign.run({0, 1, 0, 0});
  REQUIRE(inv.status == RunStatus::kOk);
  CHECK(inv.criteria[3] < 5.0);               // J4 (%), README.md: 3.0 on the nominal plant
  CHECK(inv.criteria[3] < smc.criteria[3]);
}

TEST_CASE("a blocks controller with unstable poles runs, and the results file and the summary say so") {
  test::TempDir dir;
  const Study study = Study::from_text(study_with("[[controllers.B.block]]\nname = \"y\"\ntype = \"transfer-function\"\n"
                                                  "num = [1.0]\nden = [1.0, -2.0]\ninput = \"x_m\"\n"),
                                       "s.toml");
  const Campaign campaign(study);
  ResultsFile r = results_skeleton(campaign);
  r.store(0, 0, campaign.run({0, 0, 0, 0}));  // it runs (and diverges: a pole at s = +2)
  r.write(dir.path() / "r.h5");
  const ResultsFile back = ResultsFile::read(dir.path() / "r.h5");
  REQUIRE(back.warnings.size() == 1);
  CHECK_THAT(back.warnings[0], Catch::Contains("unstable poles (y: s = 2+0i)"));
  const auto tables = summary_tables(back, TableFormat::kText);
  REQUIRE(tables.size() >= 2);
  CHECK_THAT(tables[0].title, Catch::Contains("Warnings"));
  CHECK(tables[0].rows[0][0].text == back.warnings[0]);
}
