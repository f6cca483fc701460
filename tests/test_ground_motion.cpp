#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"
#include "rths/model/ground_motion.hpp"
#include "rths/types.hpp"
#include "test_util.hpp"

using namespace rths;

TEST_CASE("the shipped records have the durations and rates of docs/model.md §3") {
  const auto el = GroundMotion::benchmark("el-centro");
  CHECK(el.duration_s() == Approx(41.18));
  CHECK(el.record_time_s()[1] - el.record_time_s()[0] == Approx(0.02));
  CHECK(el.num_ticks(kDt_s) == 168674);  // floor(41.18·4096) + 1
  CHECK(GroundMotion::benchmark("kobe").duration_s() == Approx(50.94));
  CHECK(GroundMotion::benchmark("morgan-hill").duration_s() == Approx(39.97));
  CHECK(GroundMotion::benchmark("chirp").duration_s() == 90.0);
  CHECK_THROWS_WITH(GroundMotion::benchmark("loma-prieta"), Catch::Contains("unknown motion 'loma-prieta'"));
}

TEST_CASE("the benchmark's .mat files hold the same records as the CSV files") {
  const auto dir = data_directory() / "benchmark";
  const std::pair<const char*, const char*> pairs[] = {{"ElCentroAccelNoScaling.mat", "el-centro"},
                                                       {"KobeAccelNoScaling.mat", "kobe"},
                                                       {"MorganAccelNoScaling.mat", "morgan-hill"}};
  for (const auto& [mat, name] : pairs) {
    const auto a = GroundMotion::from_file(dir / mat);
    const auto b = GroundMotion::benchmark(name);
    INFO(mat);
    REQUIRE(a.record_time_s().size() == b.record_time_s().size());
    for (std::size_t i = 0; i < a.record_time_s().size(); ++i) {
      REQUIRE(a.record_time_s()[i] == Approx(b.record_time_s()[i]).margin(1e-12));
      REQUIRE(a.record_accel_mps2()[i] == Approx(b.record_accel_mps2()[i]).margin(1e-12));
    }
  }
}

TEST_CASE("half-step sampling interpolates linearly and scales by the intensity") {
  const auto g = GroundMotion::from_record("ramp", {0.0, 1.0, 2.0}, {0.0, 2.0, -2.0}, "test");
  const double dt = 0.25;
  const auto s = g.sample_half_steps(0.5, dt);
  REQUIRE(g.num_ticks(dt) == 9);  // 9 ticks → 17 half steps
  REQUIRE(s.size() == 17);
  CHECK(s[0] == 0.0);
  CHECK(s[1] == Approx(0.5 * 0.25));   // t = 0.125: a = 0.25
  CHECK(s[8] == Approx(0.5 * 2.0));    // t = 1.0
  CHECK(s[12] == Approx(0.5 * 0.0));   // t = 1.5: midway between 2 and −2
  CHECK(s[16] == Approx(0.5 * -2.0));  // t = 2.0
}

TEST_CASE("the chirp follows sin(2π(f0 t + (f1 − f0) t²/(2T)))") {
  const auto c = GroundMotion::chirp();
  for (double t : {0.0, 1.3, 45.0, 89.9}) {
    const double phase = 0.1 * t + (40.0 - 0.1) * t * t / 180.0;
    CHECK(c.at(t) == Approx(std::sin(2.0 * std::numbers::pi * phase)).margin(1e-12));
  }
  CHECK(c.num_ticks(kDt_s) == 90 * 4096 + 1);
}

TEST_CASE("text motion files: header, separators, comments") {
  test::TempDir dir;
  const auto p = dir.file("m.csv", "time,accel\n# comment\n0, 0\n0.01;1.5\n0.02\t-1e-1\n\n0.03 0\n");
  const auto g = GroundMotion::from_file(p);
  REQUIRE(g.record_time_s().size() == 4);
  CHECK(g.record_accel_mps2()[1] == 1.5);
  CHECK(g.record_accel_mps2()[2] == -0.1);
  CHECK(g.duration_s() == Approx(0.03));
}

TEST_CASE("a text motion file never loses a line: a header only with a letter and said once, decimal commas an error") {
  test::TempDir dir;
  // One header line with a letter: skipped, and said once (CRLF line ends are no part of it).
  const auto header = GroundMotion::from_file(dir.file("h.csv", "time,accel\r\n0,0\r\n0.01,1.5\r\n"));
  REQUIRE(header.record_time_s().size() == 2);
  REQUIRE(header.notes().size() == 1);
  CHECK_THAT(header.notes()[0], Catch::Contains("h.csv") && Catch::EndsWith("skipped header line 1: 'time,accel'"));
  // Comments and blank lines before it change nothing but its number; no header, no note.
  const auto later = GroundMotion::from_file(dir.file("c.csv", "# from the lab\n\ntime s;accel m/s2\n0;0\n0.01;1\n"));
  REQUIRE(later.notes().size() == 1);
  CHECK_THAT(later.notes()[0], Catch::EndsWith("skipped header line 3: 'time s;accel m/s2'"));
  CHECK(GroundMotion::from_file(dir.file("plain.csv", "0,0\n0.01,1\n")).notes().empty());
  // Numbers a locale reads are no header: exponents are data, nan is an error at line 1.
  const auto exponent = GroundMotion::from_file(dir.file("e.csv", "0e0,1e-3\n1e-2,2E-3\n"));
  CHECK(exponent.record_time_s().size() == 2);
  CHECK(exponent.notes().empty());
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("nan.csv", "nan,nan\n0,0\n0.01,1\n")),
                    Catch::Contains("line 1") && Catch::Contains("'nan,nan'"));
  // Decimal commas are an error naming the line and the cause: after a header (it was skipped,
  // J4 moved), alone on the first line, with tabs, and in a file of commas only.
  const std::vector<std::pair<std::string, std::string>> commas = {
      {"t;a\n0,00;0,00\n0,01;1,5\n", "line 2"},
      {"0,00;0,00\n0,01;1,5\n", "line 1"},
      {"0,00\t0,00\n0,01\t1,5\n", "line 1"},
      {"0,00 0,00\n", "line 1"},
      {"0,00,0,00\n0,01,1,50\n", "line 1"},
      {"0.00,0.00\n0,01;-1,5\n", "line 2"}};
  for (const auto& [text, line] : commas) {
    INFO(text);
    CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("comma.csv", text)),
                      Catch::Contains(line) && Catch::Contains("decimal commas"));
  }
  // A second header line, text among the data, a line of three numbers: each its own cause.
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("two.csv", "time,accel\nseconds,m/s2\n0,0\n0.01,1\n")),
                    Catch::Contains("line 2") && Catch::Contains("a second header line") &&
                        Catch::Contains("line 1 was skipped as the header"));
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("mid.csv", "0,0\nend of data,here\n")),
                    Catch::Contains("line 2") && Catch::Contains("text among the data"));
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("three.csv", "0,0,0\n0.01,1,1\n")),
                    Catch::Contains("line 1") && Catch::Contains("(3 fields)"));
  // A first line without a letter is no header: "---" is an error, not a skipped line.
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("dash.csv", "---\n0,0\n0.01,1\n")), Catch::Contains("line 1"));
}

TEST_CASE("an AT2 file with decimal commas is an error naming the line, in the header and in the data") {
  test::TempDir dir;
  const std::string head = "PEER NGA STRONG MOTION DATABASE RECORD\nTEST, STATION, 000\nACCELERATION IN G\n";
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("d.AT2", head + "NPTS=    3, DT=   .0100 SEC\n 0,1 0,2 -0,1\n")),
                    Catch::Contains("line 5") && Catch::Contains("decimal commas"));
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("h.AT2", head + "NPTS=    3, DT=   0,0100 SEC\n 0.1 0.2 -0.1\n")),
                    Catch::Contains("line 4") && Catch::Contains("decimal commas"));
  CHECK_THROWS_WITH(GroundMotion::from_file(dir.file("s.AT2", head + "NPTS=    3, DT=   .0100 SEC\n 0.1,x 0.2\n")),
                    Catch::Contains("line 5") && Catch::Contains("separated by blanks"));
  // NGA's own line 4 has a comma before DT: no decimal comma there.
  const auto ok = GroundMotion::from_file(dir.file("ok.AT2", head + "NPTS=    3, DT=   .0100 SEC\n 0.1 0.2 -0.1\n"));
  CHECK(ok.record_time_s().size() == 3);
  CHECK(ok.notes().empty());
}

TEST_CASE("a missing motion file names the path looked for") {
  test::TempDir dir;
  const std::string missing = (dir.path() / "data" / "elcentro.csv").string();
  CHECK_THROWS_WITH(GroundMotion::from_name_or_file(missing),
                    Catch::Contains("unknown motion '" + missing + "': no benchmark motion, and no file at " + missing));
}

TEST_CASE("a malformed motion row is an error naming the file and the line") {
  test::TempDir dir;
  const auto p = dir.file("bad.csv", "t,a\n0,0\n0.01,abc\n");
  REQUIRE_THROWS_WITH(GroundMotion::from_file(p), Catch::Contains("bad.csv") && Catch::Contains("line 3"));
  const auto q = dir.file("three.csv", "0,0\n0.01,1,2\n");
  REQUIRE_THROWS_WITH(GroundMotion::from_file(q), Catch::Contains("line 2"));
  const auto r = dir.file("nan.csv", "0,0\n0.01,nan\n");
  REQUIRE_THROWS_WITH(GroundMotion::from_file(r), Catch::Contains("line 2"));
  const auto s = dir.file("back.csv", "0,0\n0.02,1\n0.01,1\n");
  REQUIRE_THROWS_WITH(GroundMotion::from_file(s), Catch::Contains("increase strictly"));
  const auto e = dir.file("empty.csv", "");
  REQUIRE_THROWS_WITH(GroundMotion::from_file(e), Catch::Contains("at least 2 samples"));
  REQUIRE_THROWS_WITH(GroundMotion::from_file(dir.path() / "missing.csv"), Catch::Contains("does not exist"));
}

TEST_CASE("PEER NGA .AT2 files are read in g and converted to m/s²") {
  test::TempDir dir;
  const auto p = dir.file("rec.AT2",
                          "PEER NGA STRONG MOTION DATABASE RECORD\n"
                          "TEST 1/1/00, STATION, 000\n"
                          "ACCELERATION TIME HISTORY IN UNITS OF G\n"
                          "NPTS=    5, DT=   .0100 SEC\n"
                          "  .1000000E+00  -.2000000E+00   .0\n"
                          "  .5E-01  0.0\n");
  const auto g = GroundMotion::from_file(p);
  REQUIRE(g.record_time_s().size() == 5);
  CHECK(g.record_time_s()[4] == Approx(0.04));
  CHECK(g.record_accel_mps2()[0] == Approx(0.1 * kGravity_mps2));
  CHECK(g.record_accel_mps2()[1] == Approx(-0.2 * kGravity_mps2));
  CHECK(g.record_accel_mps2()[3] == Approx(0.05 * kGravity_mps2));

  const auto old_style = dir.file("old.at2", "a\nb\nc\n3   0.005   NPTS, DT\n0.1 0.2 0.3\n");
  CHECK(GroundMotion::from_file(old_style).duration_s() == Approx(0.01));

  const auto short_file = dir.file("short.AT2", "a\nb\nc\nNPTS=  10, DT= .01 SEC\n0.1 0.2\n");
  CHECK_THROWS_WITH(GroundMotion::from_file(short_file), Catch::Contains("NPTS = 10 but 2 values"));
  const auto bad_header = dir.file("hdr.AT2", "a\nb\nc\nno counts here\n0.1 0.2\n");
  CHECK_THROWS_WITH(GroundMotion::from_file(bad_header), Catch::Contains("line 4"));
}

TEST_CASE("a file that is not a MATLAB file is rejected with its name") {
  test::TempDir dir;
  const auto p = dir.file("fake.mat", "this is not a mat file\n");
  CHECK_THROWS_WITH(GroundMotion::from_file(p), Catch::Contains("fake.mat"));
}
