// The numerics version (numerics_version.hpp, docs/model.md §12): recorded in every results,
// history, tuning and reliability file and journal; resuming, merging, replaying a run and the
// best study refuse values of another version with a message naming both; files of the previous
// version (no attribute, older journal layouts) are still read.
#include <catch2/catch.hpp>
#include <fmt/core.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <zlib.h>

#include <cstdlib>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "campaign_fixture.hpp"
#include "rths/campaign/history_replay.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/campaign/shard_merge.hpp"
#include "rths/error.hpp"
#include "rths/io/results_file.hpp"
#include "rths/io/run_export.hpp"
#include "rths/io/run_journal.hpp"
#include "rths/reliability/reliability_file.hpp"
#include "rths/reliability/reliability_study.hpp"
#include "rths/simulation/numerics_version.hpp"
#include "rths/tune/tune_file.hpp"
#include "rths/tune/tune_journal.hpp"
#include "rths/tune/best_study.hpp"
#include "rths/tune/tuner.hpp"
#include "rths/version.hpp"

using namespace rths;
using Catch::Matchers::Contains;

namespace {

/// A numerics version this build does not compute.
constexpr std::int64_t kOther = kNumericsVersion + 1;

CampaignRunOptions quiet_options(const std::filesystem::path& out, std::uint32_t shard = 0, std::uint32_t shards = 1) {
  CampaignRunOptions o;
  o.output = out;
  o.threads = 2;
  o.shard_index = shard;
  o.shard_count = shards;
  o.progress = CampaignRunOptions::Progress::kNone;
  return o;
}

using rths::test::slurp;

void spit(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

std::uint32_t crc_of(const std::string& bytes, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
}

using rths::test::put_u32;

/// Checks that the journal at `j` starts with `magic` and records this build's numerics version
/// (u32) at byte `at`, then rewrites that field as kOther. Returns the journal's bytes as they were.
std::string rewrite_numerics_field(const std::filesystem::path& j, const char* magic, std::size_t at) {
  const std::string bytes = slurp(j);
  REQUIRE(bytes.compare(0, 8, magic) == 0);
  std::uint32_t recorded = 0;
  std::memcpy(&recorded, bytes.data() + at, 4);
  CHECK(recorded == kNumericsVersion);
  std::string other = bytes;
  put_u32(other, at, kOther);
  spit(j, other);
  return bytes;
}

/// The header length of a version 5 or 6 run journal: prefix, numerics, path and text, CRC.
std::size_t run_journal_header_bytes(const std::string& j) {
  std::size_t pos = 32 + 4;
  for (int field = 0; field < 2; ++field) {
    std::uint32_t n = 0;
    std::memcpy(&n, j.data() + pos, 4);
    pos += 4 + n;
  }
  return pos + 4;
}

/// A version 6 run journal with its numerics version set to `v` (header CRC recomputed).
std::string with_numerics(std::string j, std::uint32_t v) {
  const std::size_t header = run_journal_header_bytes(j);
  put_u32(j, 32, v);
  put_u32(j, header - 4, crc_of(j, header - 4));
  return j;
}

/// The same journal in the layout before the stability margins ("RTHSJNL5"): each record
/// without its two doubles after the command margin, its CRC recomputed.
/// The journal `j` (layout 7) in an older layout `version`: each record's `strip` bytes after its
/// first `keep` fixed bytes left out, the header's version digit and check sum rewritten.
std::string as_older_layout(const std::string& j, char version, std::size_t keep, std::size_t strip) {
  const std::size_t header = run_journal_header_bytes(j);
  constexpr std::size_t kV7Fixed = 124 + 16 + 10;  // index .. command margin; stability, delay; basis, tolerance, capped
  std::string out = j.substr(0, header);
  out.replace(7, 1, std::string(1, version));
  put_u32(out, header - 4, crc_of(out, header - 4));
  for (std::size_t pos = header; pos + kV7Fixed + 4 <= j.size();) {
    std::uint16_t msg = 0;
    std::memcpy(&msg, j.data() + pos + 10, 2);
    const std::size_t body = kV7Fixed + msg;
    if (pos + body + 4 > j.size()) break;  // a torn tail stays out
    std::string record = j.substr(pos, keep) + j.substr(pos + keep + strip, kV7Fixed - keep - strip + msg);
    const std::uint32_t crc = crc_of(record, record.size());
    record.append(reinterpret_cast<const char*>(&crc), 4);
    out += record;
    pos += body + 4;
  }
  return out;
}

/// The layout before the delay tolerance ("RTHSJNL6": no margin basis, tolerance or capped flag).
std::string as_version6(const std::string& j) { return as_older_layout(j, '6', 124 + 16, 10); }
/// The layout before the stability margins ("RTHSJNL5").
std::string as_version5(const std::string& j) { return as_older_layout(j, '5', 124, 16 + 10); }

/// The same journal in the layout of the previous numerics version ("RTHSJNL4": no numerics
/// field; numerics version 1).
std::string as_version4(std::string j) {
  j = as_version5(j);
  const std::size_t header = run_journal_header_bytes(j);
  j.replace(7, 1, "4");
  j.erase(32, 4);
  put_u32(j, header - 8, crc_of(j, header - 8));
  return j;
}

/// Deletes the root attribute `numerics_version`, as in a file written before it was recorded.
void drop_numerics_attribute(const std::filesystem::path& p) {
  const hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(file >= 0);
  CHECK(H5Adelete(file, "numerics_version") >= 0);
  H5Fclose(file);
}

std::int64_t numerics_attribute(const std::filesystem::path& p) {
  const hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  std::int64_t v = -1;
  const hid_t attr = H5Aopen(file, "numerics_version", H5P_DEFAULT);
  REQUIRE(attr >= 0);
  CHECK(H5Aread(attr, H5T_NATIVE_INT64, &v) >= 0);
  H5Aclose(attr);
  H5Fclose(file);
  return v;
}

/// Rewrites a results file with another numerics version, as another rths would have written it.
void rewrite_as(const std::filesystem::path& p, std::int64_t version) {
  ResultsFile f = ResultsFile::read(p);
  f.numerics_version = version;
  f.rths_version = "9.9.9";
  f.write(p);
}

/// A message naming both versions: "... numerics version <found> ... computes numerics version
/// <this build's> ...". (A class: Catch2's `&&` of matchers keeps references to its operands.)
class NamesBoth : public Catch::MatcherBase<std::string> {
 public:
  explicit NamesBoth(std::int64_t found)
      : found_(fmt::format("numerics version {}", found)),
        ours_(fmt::format("computes numerics version {}", kNumericsVersion)) {}
  bool match(const std::string& m) const override {
    return m.find(found_) != std::string::npos && m.find(ours_) != std::string::npos;
  }
  std::string describe() const override { return "names \"" + found_ + "\" and \"" + ours_ + "\""; }

 private:
  std::string found_, ours_;
};
NamesBoth names_both(std::int64_t found) { return NamesBoth(found); }

int run_cli_logged(const std::string& args, const std::filesystem::path& log) {
  const int status = std::system((std::string(RTHS_EXECUTABLE) + " " + args + " >/dev/null 2>" + log.string()).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("every file records the numerics version, and one without it reads as version 1") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 1), "small.toml", dir.path()));
  const auto out = dir.path() / "r.h5";
  run_campaign(campaign, quiet_options(out));
  CHECK(numerics_attribute(out) == kNumericsVersion);
  CHECK(ResultsFile::read(out).numerics_version == kNumericsVersion);
  CHECK(ResultsFile::read_numerics(out) == std::pair<std::int64_t, std::string>{kNumericsVersion, kVersion});
  drop_numerics_attribute(out);
  CHECK(ResultsFile::read(out).numerics_version == kUnrecordedNumericsVersion);
  CHECK(ResultsFile::read_numerics(out).first == 1);
  // rths simulate --history records it too.
  const auto history = dir.path() / "h.h5";
  REQUIRE(run_cli_logged("simulate --controller pi-p --motion " + (dir.path() / "quake.csv").string() + " --history " +
                      history.string(),
                  dir.path() / "log") == 0);
  CHECK(numerics_attribute(history) == kNumericsVersion);
}

TEST_CASE("a results file of another numerics version is not resumed, but still read") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 2), "small.toml", dir.path()));
  const auto out = dir.path() / "r.h5";
  run_campaign(campaign, quiet_options(out));
  const std::string expected_csv = export_csv(ResultsFile::read(out));
  rewrite_as(out, kOther);
  const std::string before = slurp(out);
  CHECK_THROWS_WITH(run_campaign(campaign, quiet_options(out)),
                    names_both(kOther) && Contains("(rths 9.9.9)") && Contains("r.h5") && Contains("--overwrite"));
  CHECK(slurp(out) == before);  // untouched
  CHECK_FALSE(std::filesystem::exists(journal_path(out)));
  // Reading is not resuming: export (and so summary and report) read it as before.
  CHECK(export_csv(ResultsFile::read(out)) == expected_csv);
  auto o = quiet_options(out);
  o.overwrite = true;
  CHECK(run_campaign(campaign, o).complete);
  CHECK(ResultsFile::read(out).numerics_version == kNumericsVersion);
  CHECK(export_csv(ResultsFile::read(out)) == expected_csv);
  // A file of the previous layout, without the attribute: version 1.
  drop_numerics_attribute(out);
  if (kNumericsVersion == kUnrecordedNumericsVersion) {
    CHECK(run_campaign(campaign, quiet_options(out)).complete);
  } else {
    CHECK_THROWS_WITH(run_campaign(campaign, quiet_options(out)), names_both(kUnrecordedNumericsVersion));
  }
}

TEST_CASE("a run journal records the numerics version, and one of another version is not resumed") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 3), "small.toml", dir.path()));
  run_campaign(campaign, quiet_options(dir.path() / "ref.h5"));
  const std::string reference = export_csv(ResultsFile::read(dir.path() / "ref.h5"));
  const auto out = dir.path() / "cut.h5";
  auto o = quiet_options(out);
  o.batch_runs = 4;
  o.stop_after_runs = 8;
  run_campaign(campaign, o);
  const auto j = journal_path(out);
  const std::string journal = slurp(j);
  REQUIRE(journal.compare(0, 8, "RTHSJNL7") == 0);
  int layout = 0;
  std::int64_t numerics = 0;
  const auto records = RunJournal::read(j, campaign.study().hash(), campaign.num_runs(), nullptr, &layout, &numerics);
  CHECK(layout == 7);
  CHECK(numerics == kNumericsVersion);
  for (const auto& r : records) {
    CHECK(std::isfinite(r.run.stability_margin_per_s));
    CHECK(r.run.margin_basis != margin_basis::kUnknown);
  }
  REQUIRE(records.size() >= 8);
  CHECK(RunJournal::read_study(j)->numerics_version == kNumericsVersion);

  SECTION("another version: refused naming both, the journal kept") {
    spit(j, with_numerics(journal, kOther));
    o.stop_after_runs = 0;
    CHECK_THROWS_WITH(run_campaign(campaign, o), names_both(kOther) && Contains("cut.h5.journal"));
    CHECK(std::filesystem::file_size(j) == journal.size());
    CHECK_FALSE(std::filesystem::exists(out));
    // Still read as it is (rths summary of a running study).
    CHECK(RunJournal::read(j, campaign.study().hash(), campaign.num_runs()).size() == records.size());
    o.overwrite = true;
    CHECK(run_campaign(campaign, o).complete);
    CHECK(export_csv(ResultsFile::read(out)) == reference);
  }
  SECTION("the layout before the delay tolerance (RTHSJNL6): read with an unknown basis, resumed in its layout") {
    spit(j, as_version6(journal));
    const auto old = RunJournal::read(j, campaign.study().hash(), campaign.num_runs(), nullptr, &layout, &numerics);
    CHECK(layout == 6);
    REQUIRE(old.size() == records.size());
    for (std::size_t i = 0; i < old.size(); ++i) {
      CHECK(same_bits(old[i].run.stability_margin_per_s, records[i].run.stability_margin_per_s));
      CHECK(old[i].run.margin_basis == margin_basis::kUnknown);
      CHECK(std::isnan(old[i].run.delay_tolerance_ms));
    }
    o.stop_after_runs = 0;
    CHECK(run_campaign(campaign, o).complete);
    const auto resumed = ResultsFile::read(out);
    const auto ref = ResultsFile::read(dir.path() / "ref.h5");
    for (std::size_t c = 0; c < ref.combinations.size(); ++c) CHECK(resumed.combinations[c].criteria == ref.combinations[c].criteria);
  }
  SECTION("the layout before the stability margins (RTHSJNL5): read with NaN margins, resumed in its layout") {
    spit(j, as_version5(journal));
    const auto old = RunJournal::read(j, campaign.study().hash(), campaign.num_runs(), nullptr, &layout, &numerics);
    CHECK(layout == 5);
    CHECK(numerics == kNumericsVersion);
    REQUIRE(old.size() == records.size());
    for (std::size_t i = 0; i < old.size(); ++i) {
      CHECK(std::isnan(old[i].run.stability_margin_per_s));
      CHECK(std::isnan(old[i].run.delay_margin_ms));
      CHECK(old[i].run.criteria.j == records[i].run.criteria.j);
      CHECK(old[i].run.command_margin == records[i].run.command_margin);
    }
    o.stop_after_runs = 0;
    const auto done = run_campaign(campaign, o);
    CHECK(done.complete);
    // The runs from the old journal keep NaN margins; every J is the uninterrupted run's.
    const auto resumed = ResultsFile::read(out);
    const auto ref = ResultsFile::read(dir.path() / "ref.h5");
    for (std::size_t c = 0; c < ref.combinations.size(); ++c) CHECK(resumed.combinations[c].criteria == ref.combinations[c].criteria);
  }
  SECTION("the layout before numerics versions (RTHSJNL4): numerics version 1") {
    spit(j, as_version4(journal));
    const auto old = RunJournal::read(j, campaign.study().hash(), campaign.num_runs(), nullptr, &layout, &numerics);
    CHECK(layout == 4);
    CHECK(numerics == 1);
    CHECK(old.size() == records.size());
    o.stop_after_runs = 0;
    if (kNumericsVersion == 1) {
      CHECK(run_campaign(campaign, o).complete);
      CHECK(export_csv(ResultsFile::read(out)) == reference);
    } else {
      CHECK_THROWS_WITH(run_campaign(campaign, o), names_both(1));
    }
  }
}

TEST_CASE("merge refuses shards of two numerics versions, and replays histories only of its own") {
  test::TempDir dir;
  const Campaign campaign(Study::from_text(test::small_study(dir, 3, 6.0, "[histories]\nkeep = \"nominal\"\n"),
                                           "small.toml", dir.path()));
  const auto s0 = dir.path() / "s0.h5", s1 = dir.path() / "s1.h5";
  run_campaign(campaign, quiet_options(s0, 0, 2));
  run_campaign(campaign, quiet_options(s1, 1, 2));
  rewrite_as(s1, kOther);
  CHECK_THROWS_WITH(merge_shards({s0, s1}), Contains("s0.h5") && Contains("s1.h5") &&
                                                Contains(fmt::format("numerics version {}", kOther)) &&
                                                Contains(fmt::format("numerics version {}", kNumericsVersion)));
  rewrite_as(s0, kOther);
  const ResultsFile merged = merge_shards({s0, s1});  // the values alone merge as they are
  CHECK(merged.numerics_version == kOther);
  CHECK_THROWS_WITH(history_source(campaign, merged), names_both(kOther) && Contains("without --study"));
  // The command line: refused before anything is written.
  const auto log = dir.path() / "merge.log";
  const auto merged_path = dir.path() / "m.h5";
  std::ofstream(dir.path() / "small.toml") << campaign.study().text;
  CHECK(run_cli_logged("merge " + merged_path.string() + " " + s0.string() + " " + s1.string() + " --study " +
                    (dir.path() / "small.toml").string(),
                log) == 2);
  CHECK_THAT(slurp(log), names_both(kOther));
  CHECK_FALSE(std::filesystem::exists(merged_path));
  CHECK(run_cli_logged("merge " + merged_path.string() + " " + s0.string() + " " + s1.string(), log) == 0);
  CHECK(ResultsFile::read(merged_path).numerics_version == kOther);
}

TEST_CASE("rths simulate --study refuses to replay a run whose results file is of another numerics version") {
  test::TempDir dir;
  const auto study = dir.path() / "small.toml";
  std::string text = test::small_study(dir, 1);
  text.replace(text.find("output = \"small.h5\""), 19, "output = \"" + (dir.path() / "small.h5").string() + "\"");
  std::ofstream(study) << text;
  const Campaign campaign(Study::from_file(study));
  const auto log = dir.path() / "log";
  const std::string replay = "simulate --study " + study.string() + " --controller SMC --case 3 --motion quake --sample 1";
  CHECK(run_cli_logged(replay, log) == 0);  // no results yet: nothing to mix with
  run_campaign(campaign, quiet_options(campaign.study().output));
  CHECK(run_cli_logged(replay, log) == 0);
  rewrite_as(campaign.study().output, kOther);
  CHECK(run_cli_logged(replay, log) == 2);
  CHECK_THAT(slurp(log), names_both(kOther) && Contains("small.h5"));
}

TEST_CASE("tuning and reliability journals of another numerics version are not resumed") {
  test::TempDir dir;
  SECTION("tuning journal") {
    const auto j = dir.path() / "t.journal";
    std::vector<TuneEvaluation> existing;
    { TuneJournal journal(j, "0123456789abcdef", 2, 0, 10, existing); }
    std::string bytes = rewrite_numerics_field(j, "RTHSTUN3", 36);
    CHECK_THROWS_WITH(TuneJournal(j, "0123456789abcdef", 2, 0, 10, existing), names_both(kOther) && Contains("t.journal"));
    // Version 2 (no numerics version): numerics version 1.
    bytes.replace(7, 1, "2");
    bytes.erase(36, 4);
    spit(j, bytes);
    if (kNumericsVersion == 1) {
      CHECK_NOTHROW(TuneJournal(j, "0123456789abcdef", 2, 0, 10, existing));
    } else {
      CHECK_THROWS_WITH(TuneJournal(j, "0123456789abcdef", 2, 0, 10, existing), names_both(1));
    }
  }
  SECTION("reliability journal") {
    std::string text = test::small_study(dir, 0);
    text.replace(text.find("cases = [1, 3]"), 14, "cases = [1]");
    text += "[reliability]\nfailure = [\"not-ok\", \"J4 > 28.75\"]\nseed = 11\nmethod = \"monte-carlo\"\nsamples = 64\n";
    const auto path = dir.path() / "rel.toml";
    std::ofstream(path) << text;
    const Study study = Study::from_file(path);
    ReliabilityOptions o;
    o.threads = 2;
    o.output = dir.path() / "rel.h5";
    o.progress = [](const ReliabilityProgress& p) {
      if (p.runs > 0) throw std::runtime_error("stop here");
    };
    CHECK_THROWS_WITH(run_reliability(study, o), Contains("stop here"));
    const auto j = dir.path() / "rel.h5.journal";
    const std::string bytes = rewrite_numerics_field(j, "RTHSREL3", 40);
    o.progress = {};
    CHECK_THROWS_WITH(run_reliability(study, o), names_both(kOther) && Contains("rel.h5.journal"));
    // A journal of the layout before (other limit states and streams) is refused, not replayed.
    std::string older = bytes;
    older[7] = '2';
    spit(j, older);
    CHECK_THROWS_WITH(run_reliability(study, o), Contains("older rths") && Contains("--overwrite"));
    CHECK_FALSE(std::filesystem::exists(o.output));
    o.overwrite = true;
    const ReliabilityFile f = run_reliability(study, o);
    CHECK(f.numerics_version == kNumericsVersion);
    CHECK(ReliabilityFile::read(o.output).numerics_version == kNumericsVersion);
    drop_numerics_attribute(o.output);
    CHECK(ReliabilityFile::read(o.output).numerics_version == 1);
  }
}

TEST_CASE("the best study is not written from a tuning of another numerics version") {
  test::TempDir dir;
  std::string text = test::small_study(dir, 2);
  text += "[tune]\ncontroller = \"PI-P\"\nobjective = \"mean(J4)\"\nbudget = 3\nvalidation_samples = 2\nvalidation_reliability = false\n"
          "[tune.parameters.kp]\nlower = 1.0\nupper = 3.0\n";
  const auto path = dir.path() / "tune.toml";
  std::ofstream(path) << text;
  const Study study = Study::from_file(path);
  TuneOptions o;
  o.threads = 2;
  o.output = dir.path() / "t.h5";
  o.progress = ProgressMode::kNone;
  TuneFile tuning = run_tune(study, o);
  CHECK(tuning.numerics_version == kNumericsVersion);
  CHECK(TuneFile::read(o.output).numerics_version == kNumericsVersion);
  CHECK_NOTHROW(best_study_text(study, tuning, dir.path() / "best.h5"));
  tuning.numerics_version = kOther;
  tuning.rths_version = "9.9.9";
  CHECK_THROWS_WITH(best_study_text(study, tuning, dir.path() / "best.h5"),
                    names_both(kOther) && Contains("(rths 9.9.9)") && Contains("tune again"));
  drop_numerics_attribute(o.output);
  CHECK(TuneFile::read(o.output).numerics_version == 1);
}
