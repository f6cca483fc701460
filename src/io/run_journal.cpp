#include "rths/io/run_journal.hpp"

#include <limits>
#include <stdexcept>

#include "rths/error.hpp"
#include "io/journal_file.hpp"
#include "rths/simulation/numerics_version.hpp"

namespace rths {
namespace {

using journal::get;
using journal::put;

constexpr std::string_view kKind = "JNL";  // magic "RTHSJNL" + the layout version
constexpr int kRunJournalLayout = 7;
constexpr std::size_t kPrefixBytes = 8 + 16 + 8;  // magic, study hash (hex), runs
constexpr std::size_t kFixedRecordBytesV3 = 8 + 1 + 1 + 2 + 8 + 8 + 8 * kNumCriteria;
constexpr std::size_t kMarginBytes = 3 * 8;  // version 4: force margin, peak command, command margin
constexpr std::size_t kNumericsBytes = 4;    // version 5: the numerics version, after the run count
constexpr std::size_t kStabilityBytes = 2 * 8;  // version 6: stability margin, delay margin
constexpr std::size_t kToleranceBytes = 1 + 8 + 1;  // version 7: margin basis, delay tolerance, capped
std::size_t fixed_record_bytes(int version) {
  return kFixedRecordBytesV3 + (version >= 4 ? kMarginBytes : 0) + (version >= 6 ? kStabilityBytes : 0) +
         (version >= 7 ? kToleranceBytes : 0);
}
constexpr std::size_t kMaxMessage = 1000;

/// Magic, study hash and run count: the part of the header a journal must match.
std::string prefix(int version, const std::string& hash, std::uint64_t runs) {
  std::string h = journal::magic(kKind, version);
  std::string hex = hash;
  hex.resize(16, '0');
  h += hex;
  put(h, runs);
  return h;
}

std::string header(const std::string& hash, std::uint64_t runs, const std::string& study_path, const std::string& text) {
  std::string h = prefix(kRunJournalLayout, hash, runs);
  put(h, static_cast<std::uint32_t>(kNumericsVersion));
  put(h, static_cast<std::uint32_t>(study_path.size()));
  h += study_path;
  put(h, static_cast<std::uint32_t>(text.size()));
  h += text;
  put(h, journal::crc(h.data(), h.size()));
  return h;
}

/// The parsed header: its length (0 while it is not complete), the study it names (v3 and later), the
/// version of its layout (2, 3: records without margins; 4; 5: the numerics version recorded;
/// 6: records with the stability margins; 7: with the margins' basis and the delay tolerance) and
/// the numerics version of its records.
struct Header {
  std::size_t bytes = 0;
  std::optional<JournalStudy> study;
  int version = 7;
  std::int64_t numerics_version = kUnrecordedNumericsVersion;
};

Header parse_header(const std::string& data, const std::filesystem::path& path) {
  Header h;
  if (data.size() < kPrefixBytes) return h;  // killed before the header was complete: empty journal
  const std::optional<int> version = journal::layout_version(data, kKind);
  if (version == 1) {
    throw InputError("journal '" + path.string() + "' was written by an older rths that numbered runs otherwise; "
                     "finish it with that version, or use --overwrite to start again");
  }
  if (!version || *version < 2 || *version > kRunJournalLayout) throw InputError("'" + path.string() + "' is not an rths journal");
  h.version = *version;
  const bool v2 = h.version == 2;
  const char* p = data.data() + 24;
  JournalStudy study;
  study.study_hash = data.substr(8, 16);
  study.num_runs = get<std::uint64_t>(p);
  if (v2) {
    h.bytes = kPrefixBytes;
    return h;
  }
  std::size_t pos = kPrefixBytes;
  if (h.version >= 5) {
    if (pos + kNumericsBytes > data.size()) return h;
    h.numerics_version = get<std::uint32_t>(p);
    pos += kNumericsBytes;
  }
  study.numerics_version = h.numerics_version;
  for (std::string* field : {&study.study_path, &study.study_text}) {
    if (pos + 4 > data.size()) return h;
    p = data.data() + pos;
    const auto n = get<std::uint32_t>(p);
    if (pos + 4 + n > data.size()) return h;
    field->assign(data, pos + 4, n);
    pos += 4 + n;
  }
  if (pos + 4 > data.size()) return h;
  p = data.data() + pos;
  if (get<std::uint32_t>(p) != journal::crc(data.data(), pos)) {
    throw InputError("journal '" + path.string() + "': its header is corrupted; use --overwrite to start again");
  }
  h.bytes = pos + 4;
  h.study = std::move(study);
  return h;
}

std::string encode(const JournalRecord& record, int version) {
  const RunRecord& r = record.run;
  const std::string_view message = std::string_view(r.message).substr(0, kMaxMessage);
  std::string out;
  put(out, record.run_index);
  put(out, static_cast<std::uint8_t>(r.status));
  put(out, static_cast<std::uint8_t>(r.force_saturated ? 1 : 0));
  put(out, static_cast<std::uint16_t>(message.size()));
  put(out, r.stop_time_s);
  put(out, r.peak_force_N);
  for (double j : r.criteria.j) put(out, j);
  if (version >= 4) {
    put(out, r.force_margin);
    put(out, r.peak_command_m);
    put(out, r.command_margin);
  }
  if (version >= 6) {
    put(out, r.stability_margin_per_s);
    put(out, r.delay_margin_ms);
  }
  if (version >= 7) {
    put(out, r.margin_basis);
    put(out, r.delay_tolerance_ms);
    put(out, static_cast<std::uint8_t>(r.delay_tolerance_capped ? 1 : 0));
  }
  out += message;
  journal::seal(out);
  return out;
}

/// The records of a journal's bytes `data` (header checked as RunJournal::read says).
std::vector<JournalRecord> read_records(const std::string& data, const std::filesystem::path& path,
                                        const std::string& study_hash, std::uint64_t num_runs,
                                        std::uint64_t* good_bytes, int* version, std::int64_t* numerics_version) {
  std::vector<JournalRecord> out;
  const Header h = parse_header(data, path);
  if (h.bytes == 0) {
    if (good_bytes) *good_bytes = 0;
    return out;
  }
  if (version) *version = h.version;
  if (numerics_version) *numerics_version = h.numerics_version;
  if (data.compare(8, 24, prefix(kRunJournalLayout, study_hash, num_runs), 8, 24) != 0) {
    throw InputError("journal '" + path.string() + "' belongs to another study (or another version of "
                     "this study file); use --overwrite to discard it");
  }
  std::size_t pos = h.bytes;
  const std::size_t fixed = fixed_record_bytes(h.version);
  while (pos + fixed + 4 <= data.size()) {
    const char* p = data.data() + pos;
    JournalRecord record;
    RunRecord& r = record.run;
    record.run_index = get<std::uint64_t>(p);
    const auto status = get<std::uint8_t>(p);
    r.force_saturated = get<std::uint8_t>(p) != 0;
    const auto msg_len = get<std::uint16_t>(p);
    if (msg_len > kMaxMessage || !journal::sealed(data, pos, fixed + msg_len + 4)) break;
    if (status > static_cast<std::uint8_t>(RunStatus::kError) || record.run_index >= num_runs) break;
    r.stop_time_s = get<double>(p);
    r.peak_force_N = get<double>(p);
    for (auto& j : r.criteria.j) j = get<double>(p);
    if (h.version >= 4) {
      r.force_margin = get<double>(p);
      r.peak_command_m = get<double>(p);
      r.command_margin = get<double>(p);
    } else {  // journaled before margins were recorded
      r.force_margin = r.peak_command_m = r.command_margin = std::numeric_limits<double>::quiet_NaN();
    }
    if (h.version >= 6) {
      r.stability_margin_per_s = get<double>(p);
      r.delay_margin_ms = get<double>(p);
    }  // else NaN, RunRecord's default
    if (h.version >= 7) {
      r.margin_basis = get<std::uint8_t>(p);
      r.delay_tolerance_ms = get<double>(p);
      r.delay_tolerance_capped = get<std::uint8_t>(p) != 0;
    }  // else unknown and NaN, RunRecord's defaults
    r.message.assign(p, msg_len);
    r.status = static_cast<RunStatus>(status);
    out.push_back(std::move(record));
    pos += fixed + msg_len + 4;
  }
  if (good_bytes) *good_bytes = pos;
  return out;
}

}  // namespace

std::vector<JournalRecord> RunJournal::read(const std::filesystem::path& path, const std::string& study_hash,
                                            std::uint64_t num_runs, std::uint64_t* good_bytes, int* version,
                                            std::int64_t* numerics_version) {
  return read_records(journal::read_all(path), path, study_hash, num_runs, good_bytes, version, numerics_version);
}

RunJournal::RunJournal(const std::filesystem::path& path, const std::string& study_hash, std::uint64_t num_runs,
                       std::vector<JournalRecord>& existing, const std::string& study_path,
                       const std::string& study_text, bool overwrite)
    : file_(std::make_unique<journal::JournalFile>(path)) {
  std::uint64_t good = 0;
  std::int64_t numerics = kNumericsVersion;
  existing.clear();
  if (!overwrite) existing = read_records(file_->contents(), path, study_hash, num_runs, &good, &version_, &numerics);
  if (good == 0) {
    existing.clear();
    version_ = kRunJournalLayout;  // a new journal: the current layout
  } else {
    require_numerics_version(numerics, "", "journal '" + path.string() + "'",
                             "its runs cannot be resumed with new ones; finish the study with the rths that "
                             "started it, or use --overwrite to run it again");
  }
  file_->start(good, header(study_hash, num_runs, study_path, study_text));
}

std::optional<JournalStudy> RunJournal::read_study(const std::filesystem::path& path) {
  return parse_header(journal::read_all(path), path).study;
}

RunJournal::~RunJournal() = default;

const std::filesystem::path& RunJournal::path() const { return file_->path(); }

void RunJournal::remove() { file_->remove(); }

void RunJournal::append(std::span<const JournalRecord> records) {
  std::string data;
  for (const auto& r : records) data += encode(r, version_);
  file_->append(std::move(data), "commit");
}

}  // namespace rths
