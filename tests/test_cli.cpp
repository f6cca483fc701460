// The rths executable, run as a user would: output formats, help, and bad input.
#include <catch2/catch.hpp>
#include <array>
#include <cstring>
#include <filesystem>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <fmt/core.h>
#include <fstream>
#include <sstream>
#include <sched.h>
#include <sys/wait.h>

#include "campaign_fixture.hpp"
#include "child_process.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/stability/stability_study.hpp"
#include "test_util.hpp"
#include "util/available_cpus.hpp"

namespace {

struct Output {
  int exit_code;
  std::string text;  // stdout and stderr
};

/// Runs `env rths args` through the shell (env: "NAME=value ..." or empty).
Output run_with(const std::string& env, const std::string& args) {
  const std::string cmd = env + " " + std::string(RTHS_EXECUTABLE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string text;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) text.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

Output run(const std::string& args) { return run_with("", args); }

}  // namespace

TEST_CASE("simulate --format json prints J1-J9, status and force_saturated") {
  const auto out = run("simulate --controller pi-p --case 1 --motion el-centro --fidelity simulink --format json");
  REQUIRE(out.exit_code == 0);
  const auto j = nlohmann::json::parse(out.text);
  for (int i = 1; i <= 9; ++i) REQUIRE(j.at("J" + std::to_string(i)).is_number());
  CHECK(j.at("J1").get<double>() == 4.6);
  CHECK(j.at("J2").get<double>() == Approx(10.38).epsilon(0.02));
  CHECK(j.at("status") == "ok");
  CHECK(j.at("force_saturated") == false);
}

TEST_CASE("simulate --history writes the time histories") {
  rths::test::TempDir dir;
  const auto h5 = dir.path() / "run.h5";
  const auto out = run("simulate --controller smc --case 2 --motion el-centro --history " + h5.string());
  REQUIRE(out.exit_code == 0);
  CHECK_THAT(out.text, Catch::Contains("J2 %"));
  CHECK(std::filesystem::file_size(h5) > 100000);
}

TEST_CASE("help documents every option with units and defaults") {
  const auto top = run("--help");
  CHECK(top.exit_code == 0);
  CHECK_THAT(top.text, Catch::Contains("simulate") && Catch::Contains("reproduce"));
  const auto sim = run("simulate --help");
  CHECK(sim.exit_code == 0);
  for (const char* opt : {"--controller", "--case", "--motion", "--intensity", "--a3", "--beta1", "--beta2",
                          "--ke", "--plant-gain", "--fidelity", "--tracking-signal", "--seed", "--kalman-q",
                          "--no-boundary-layer", "--lambda", "--eta", "--history", "--format"}) {
    CHECK_THAT(sim.text, Catch::Contains(opt));
  }
  CHECK_THAT(sim.text, Catch::Contains("N/m") && Catch::Contains("1/s^2") && Catch::Contains("1/s"));
  // Plant parameters with underscores: the help shows the hyphens every other option uses, and
  // both spellings give the same run; the two at once are refused.
  CHECK_THAT(sim.text, Catch::Contains("--zeta-e") && Catch::Contains("--command-delay-ms"));
  CHECK_THAT(sim.text, !Catch::Contains("--zeta_e") && !Catch::Contains("--command_delay_ms"));
  const std::string base = "simulate --controller pi-p --motion chirp --format json";
  const auto hyphen = run(base + " --zeta-e 0.1 --command-delay-ms 1");
  const auto underscore = run(base + " --zeta_e 0.1 --command_delay_ms 1");
  REQUIRE(hyphen.exit_code == 0);
  CHECK(hyphen.text == underscore.text);
  CHECK(hyphen.text != run(base).text);  // the values took effect
  CHECK(run(base + " --zeta-e 0.1 --zeta_e 0.2").exit_code != 0);
}

TEST_CASE("bad input gives a message naming the problem and exit status 2") {
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"simulate --controller lqg", "lqg"},
      {"simulate --controller pi-p --case 9", "unknown benchmark case 9"},
      {"simulate --controller pi-p --motion loma-prieta", "unknown motion 'loma-prieta'"},
      {"simulate --controller pi-p --a3 fast", "--a3"},
      {"simulate --controller pi-p --ke inf", "finite"},
      {"simulate --controller pi-p --beta2 nan", "finite"},
      {"simulate --controller pi-p --intensity 1e999", "--intensity"},
      {"simulate --controller pi-p --ke -5", "--ke: plant parameter 'ke' = -5: expected a finite number > 0"},
      {"simulate --controller pi-p --me 0", "'me' = 0"},
      {"simulate --controller pi-p --format latex", "--format: 'latex': this command does not write latex; expected text or json"},
      {"controllers --format json", "expected text or markdown"},
      {"summary nothing.h5 --format xml", "--format: 'xml': expected text, markdown, latex, csv, json or html"},
      {"export nothing.h5 --format latex", "expected csv or json"},
      {"parameters --format csv", "expected text, markdown or json"},
      {"simulate --controller pi-p --fidelity best", "--fidelity"},
      {"simulate --controller pi-p --tracking-signal estimate", "reports no tracking estimate"},
      {"simulate --controller smc --kalman-q -1", "kalman_q"},
      {"simulate --controller pi-p --speed 2", "--speed"},
      {"run", "study is required"},
      {"run " RTHS_SOURCE_DIR "/studies/robustness-full.toml --progress plain", "--progress: plain not in"},
      {"frobnicate", "frobnicate"},
  };
  for (const auto& c : cases) {
    const auto out = run(c.args);
    INFO(c.args << "\n" << out.text);
    CHECK(out.exit_code == 2);  // the documented status of bad input, command line or file alike
    CHECK_THAT(out.text, Catch::Contains(c.message));
  }
}

TEST_CASE("a malformed motion file is named, and no history file is left behind") {
  rths::test::TempDir dir;
  const auto motion = dir.file("quake.csv", "time,accel\n0,0\n0.01,0.5\n0.02,oops\n");
  const auto h5 = dir.path() / "out.h5";
  const auto out = run("simulate --controller pi-p --motion " + motion.string() + " --history " + h5.string());
  CHECK(out.exit_code == 2);
  CHECK_THAT(out.text, Catch::Contains("quake.csv") && Catch::Contains("line 4"));
  CHECK_FALSE(std::filesystem::exists(h5));
}

// HDF5 and matio live in librths_formats.so, loaded on first use (src/io/formats_module.hpp):
// glibc's LD_DEBUG=libs names every library a process initialises.
TEST_CASE("only commands that read or write HDF5 or .mat files load HDF5") {
  rths::test::TempDir dir;
  const auto loaded = [](const std::string& args) { return run_with("LD_DEBUG=libs", args).text; };
  for (const std::string args : {"--version", "controllers", "simulate --controller smc --case 2"}) {
    INFO(args);
    const auto text = loaded(args);
    CHECK_THAT(text, Catch::Contains("calling init:") && Catch::Contains("libtbb"));
    CHECK_THAT(text, !Catch::Contains("libhdf5") && !Catch::Contains("librths_formats") && !Catch::Contains("libcurl"));
  }
  const auto h5 = dir.path() / "run.h5";
  const auto text = loaded("simulate --controller pi-p --history " + h5.string());
  CHECK_THAT(text, Catch::Contains("librths_formats.so") && Catch::Contains("libhdf5"));
  CHECK(std::filesystem::file_size(h5) > 100000);
}

TEST_CASE("without its HDF5 module rths says so and writes no file") {
  rths::test::TempDir dir;
  // librths alone in a directory: it looks for the module beside itself.
  const auto exe_dir = std::filesystem::path(RTHS_EXECUTABLE).parent_path();
  std::filesystem::copy_file(std::filesystem::canonical(exe_dir / "librths.so.0"), dir.path() / "librths.so.0");
  const auto h5 = dir.path() / "run.h5";
  const auto out = run_with("LD_LIBRARY_PATH=" + dir.path().string(), "simulate --controller pi-p --history " + h5.string());
  CHECK(out.exit_code == 1);
  CHECK_THAT(out.text, Catch::Contains("cannot write") && Catch::Contains(h5.string()) &&
                           Catch::Contains((dir.path() / "librths_formats.so").string()) &&
                           Catch::Contains("does not load"));
  CHECK_FALSE(std::filesystem::exists(h5));
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("every --format takes the same names: md and markdown alike, and export honours json") {
  const auto study = std::string(RTHS_SOURCE_DIR) + "/studies/quickstart.toml";
  rths::test::TempDir dir;
  const std::string out = (dir.path() / "q.h5").string();
  // A small slice of the quickstart: 3 plants.
  {
    std::ifstream in(study);
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const auto at = text.find("samples = ");
    REQUIRE(at != std::string::npos);
    text.replace(at, text.find("\n", at) - at, "samples = 2");
    std::ofstream(dir.path() / "q.toml") << text;
  }
  REQUIRE(run("run " + (dir.path() / "q.toml").string() + " --progress none --output " + out).exit_code == 0);
  for (const std::string& command : {"summary " + out, "sensitivity " + out + " --bootstrap 20", std::string("controllers"),
                                    std::string("parameters")}) {
    INFO(command);
    const auto md = run(command + " --format md"), markdown = run(command + " --format markdown");
    CHECK(md.exit_code == 0);
    CHECK(md.text == markdown.text);
    CHECK_THAT(md.text, Catch::Contains("|---") || Catch::Contains("| --"));
  }
  const auto csv = run("export " + out + " --format csv");
  const auto json = run("export " + out + " --format json");
  REQUIRE(csv.exit_code == 0);
  REQUIRE(json.exit_code == 0);
  const auto rows = nlohmann::json::parse(json.text);
  std::vector<std::string> lines;
  std::stringstream in(csv.text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == rows.size() + 1);
  CHECK(lines[0] == "sample,controller,case,motion,a3,beta1,beta2,ke,J1,J2,J3,J4,J5,J6,J7,J8,J9,status,force_margin,"
                    "peak_command,command_margin,stability_margin,delay_margin_ms,margin_basis,delay_tolerance_ms,"
                    "delay_tolerance_capped");
  // `rths export --help` names the columns after J9 as the file has them (from the one list).
  const auto help = run("export --help");
  CHECK_THAT(help.text, Catch::Contains("J1-J9," + lines[0].substr(lines[0].find("status,")) + ", sorted by"));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    std::string line = fmt::format("{},{},{},{}", r["sample"].get<int>(), r["controller"].get<std::string>(),
                                   r["case"].get<std::string>(), r["motion"].get<std::string>());
    for (const char* key : {"a3", "beta1", "beta2", "ke", "J1", "J2", "J3", "J4", "J5", "J6", "J7", "J8", "J9"}) {
      line += r[key].is_null() ? std::string(",nan") : fmt::format(",{}", r[key].get<double>());
    }
    line += "," + r["status"].get<std::string>();
    for (const char* key : {"force_margin", "peak_command", "command_margin", "stability_margin", "delay_margin_ms"}) {
      if (r[key].is_string()) {  // an infinite margin
        line += "," + r[key].get<std::string>();
      } else {
        line += r[key].is_null() ? std::string(",nan") : fmt::format(",{}", r[key].get<double>());
      }
    }
    line += "," + r["margin_basis"].get<std::string>();
    line += r["delay_tolerance_ms"].is_null() ? std::string(",nan") : fmt::format(",{}", r["delay_tolerance_ms"].get<double>());
    line += fmt::format(",{}", r["delay_tolerance_capped"].get<int>());
    CHECK(line == lines[i + 1]);  // the same values, to the bit
  }
}

TEST_CASE("rths stability: a stability file, its JSON rows with exactly the documented keys, the same for any thread count") {
  const rths::test::TempDir dir;
  const auto study = (dir.path() / "s.toml").string();
  std::ofstream(study) << "name = \"stab\"\nseed = 4\nsamples = 2\ncases = [1, 4]\nmotions = [\"el-centro\"]\n"
                          "output = \"" + (dir.path() / "s.h5").string() + "\"\n"
                          "[controllers.PI-P]\ntype = \"pi-p\"\n[controllers.tuned]\ntype = \"pi-p\"\nkp = 3.505\nki = 175.5\n";
  const auto one = (dir.path() / "one.h5").string(), two = (dir.path() / "two.h5").string();
  // Plants per group: the sanitizer build (several times slower) analyses 100, the same code.
  const std::size_t n = rths::test::kSanitized ? 100 : 400;
  const std::string samples = " --samples " + std::to_string(n);
  REQUIRE(run("stability " + study + samples + " --threads 1 --progress none --output " + one).exit_code == 0);
  REQUIRE(run("stability " + study + samples + " --threads 2 --progress none --output " + two).exit_code == 0);
  const auto a = rths::StabilityFile::read(one), b = rths::StabilityFile::read(two);
  REQUIRE(a.groups.size() == 4);
  CHECK(a.parameter_values == b.parameter_values);
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    CHECK(std::memcmp(a.groups[g].stability_margin_per_s.data(), b.groups[g].stability_margin_per_s.data(), n * 8) == 0);
    CHECK(std::memcmp(a.groups[g].delay_margin_ms.data(), b.groups[g].delay_margin_ms.data(), n * 8) == 0);
  }
  // Plant i is the study's own Monte Carlo sample i + 1 (after the nominal), for the same seed.
  const rths::Campaign campaign(rths::Study::from_file(study));
  CHECK(campaign.plant(1).specimen_stiffness_N_per_m == a.parameter_values[0 * 4 + 3]);
  CHECK(campaign.plant(2).a3_per_s == a.parameter_values[1 * 4 + 0]);
  const auto json = run("summary " + one + " --format json");
  REQUIRE(json.exit_code == 0);
  const auto tables = nlohmann::ordered_json::parse(json.text);  // keys in the file's order
  const auto& rows = tables.at(0).at("rows");
  REQUIRE(rows.size() == 4);
  std::vector<std::string> keys;
  for (const auto& [k, v] : rows[0].items()) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"controller", "case", "plants", "analysis failed", "unstable", "P unstable",
                                         "CI95 low", "CI95 high", "median stability_margin", "median delay_margin_ms",
                                         "margin basis"});
  CHECK(rows[0].at("analysis failed") == 0);
  CHECK(rows[0].at("margin basis") == "exact");
  CHECK(rows[0].at("plants") == n);
  CHECK(rows[0].at("unstable") == 0);  // the benchmark's gains: none of them
  // The least stable plants carry the study's sample numbers: each row's ke is that sample's (the
  // same study with as many samples as plants analysed holds every number).
  CHECK(a.first_study_sample == 1);
  std::string larger = rths::test::slurp(study);
  larger.replace(larger.find("samples = 2"), 11, "samples = " + std::to_string(n));
  const rths::Campaign all_samples(rths::Study::from_text(larger, "larger.toml", dir.path()));
  const auto& least = tables.at(1).at("rows");
  REQUIRE_FALSE(least.empty());
  for (const auto& r : least) {
    const auto sample = r.at("sample").get<std::uint64_t>();
    INFO("sample " << sample);
    CHECK(r.at("ke").get<double>() == Approx(all_samples.plant(sample).specimen_stiffness_N_per_m).epsilon(1e-6));
  }
  for (const char* format : {"text", "markdown", "latex"}) CHECK(run("summary " + one + " --format " + format).exit_code == 0);
  // Bad input: the option and the range named, nothing written.
  const auto bad = run("stability " + study + " --samples 0 --output " + (dir.path() / "bad.h5").string());
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.text, Catch::Contains("--samples"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "bad.h5"));
  // The report: tables, the boundary and margin figures of each controller and case, index.html.
  const auto rep = dir.path() / "rep";
  const auto report = run("report " + one + " --out " + rep.string());
  INFO(report.text);
  REQUIRE(report.exit_code == 0);
  for (const char* file : {"stability.md", "stability.tex", "stability.csv", "index.html", "figures/stability_boundary_PI-P_case1.png",
                           "figures/stability_boundary_tuned_case4.pdf", "figures/stability_margins_tuned.png"}) {
    CHECK(std::filesystem::exists(rep / file));
  }
}

TEST_CASE("the default thread count is the CPUs the process may use: its affinity mask, not the machine's cores") {
  cpu_set_t original;
  REQUIRE(sched_getaffinity(0, sizeof original, &original) == 0);
  const int allowed = CPU_COUNT(&original);
  CHECK(rths::available_cpus() <= allowed);
  CHECK(rths::available_cpus() >= 1);
  CHECK(rths::threads_or_available(3) == 3);
  int first = 0;
  while (!CPU_ISSET(first, &original)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  REQUIRE(sched_setaffinity(0, sizeof one, &one) == 0);
  const int with_one = rths::available_cpus();
  REQUIRE(sched_setaffinity(0, sizeof original, &original) == 0);
  CHECK(with_one == 1);
  // taskset -c FIRST rths ...: the command's first line and --version say 1 thread.
  rths::test::TempDir dir;
  std::ofstream(dir.path() / "study.toml") << rths::test::small_study(dir, 1, 4.0);
  const auto err = dir.path() / "err.txt";
  const pid_t run = rths::test::spawn_program(
      "/usr/bin/taskset", {"-c", std::to_string(first), RTHS_EXECUTABLE, "run", (dir.path() / "study.toml").string(),
                           "--progress", "none", "--output", (dir.path() / "one.h5").string()},
      {}, RLIM_INFINITY, err);
  REQUIRE(rths::test::wait_exit(run) == 0);
  CHECK_THAT(rths::test::slurp(err), Catch::Contains(") on 1 thread; preparing"));
  const auto version = dir.path() / "version.txt";
  REQUIRE(std::system(fmt::format("/usr/bin/taskset -c {} {} --version > {}", first, RTHS_EXECUTABLE, version.string())
                          .c_str()) == 0);
  CHECK_THAT(rths::test::slurp(version), Catch::Contains("threads: 1 by default"));
}
