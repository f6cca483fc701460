#include "rths/tune/tune_journal.hpp"

#include "io/journal_file.hpp"
#include "rths/error.hpp"
#include "rths/simulation/numerics_version.hpp"

namespace rths {
namespace {

using journal::get;
using journal::put;

constexpr std::string_view kTuneJournalKind = "TUN";  // magic "RTHSTUN" + the layout version
/// Version 2: the same records, no numerics version in the header (numerics version 1).
constexpr int kTuneJournalLayout = 3;
/// magic, study hash (hex), parameters u16, constraints u16, budget u64; version 3 adds the
/// numerics version u32.
constexpr std::size_t kTuneIdentityBytes = 8 + 16 + 2 + 2 + 8;
constexpr std::size_t kTuneNumericsBytes = 4;
/// The recorded statistics (stats/statistic.hpp) of J1..J9, in their declared order.
constexpr std::size_t kStatistics = kRecordedStatistics * kNumCriteria;

/// The header's identity part, after `magic`.
std::string identity(int version, const std::string& hash, std::size_t parameters, std::size_t constraints,
                     std::uint64_t budget) {
  std::string h = journal::magic(kTuneJournalKind, version);
  std::string hex = hash;
  hex.resize(16, '0');
  h += hex;
  put(h, static_cast<std::uint16_t>(parameters));
  put(h, static_cast<std::uint16_t>(constraints));
  put(h, budget);
  return h;
}

std::size_t record_bytes(std::size_t parameters, std::size_t constraints) {
  return 4 + 1 + 1 + 8 + 8 + 8 + 8 * parameters + 8 + 8 * constraints + 8 * kStatistics + 4;
}

std::string encode(const TuneEvaluation& e) {
  std::string out;
  put(out, e.index);
  put(out, e.stage);
  put(out, static_cast<std::uint8_t>(e.feasible ? 1 : 0));
  put(out, e.runs);
  put(out, e.runs_not_ok);
  put(out, e.objective);
  for (double x : e.parameters) put(out, x);
  put(out, e.violation);
  for (double x : e.constraint_values) put(out, x);
  for (const auto& statistic : e.statistics.values) {
    for (double v : statistic) put(out, v);
  }
  journal::seal(out);
  return out;
}

}  // namespace

TuneJournal::TuneJournal(const std::filesystem::path& path, const std::string& study_hash, std::size_t parameters,
                         std::size_t constraints, std::uint64_t budget, std::vector<TuneEvaluation>& existing,
                         bool overwrite)
    : file_(std::make_unique<journal::JournalFile>(path, journal::LockedOutput{"tuning file", "--output"})) {
  std::string head = identity(kTuneJournalLayout, study_hash, parameters, constraints, budget);
  put(head, static_cast<std::uint32_t>(kNumericsVersion));
  std::uint64_t good = 0;
  const std::string& data = file_->contents();
  const std::optional<int> version = journal::layout_version(data, kTuneJournalKind);
  if (!overwrite && !version && data.size() >= 8) {
    throw InputError("tuning journal '" + path.string() + "' belongs to another study (or another version of this "
                     "study file); use --overwrite to discard it");
  }
  if (!overwrite && version) {
    if (*version != 2 && *version != kTuneJournalLayout) {
      throw InputError("tuning journal '" + path.string() + "' was written by another rths version (its records "
                       "have another layout); use --overwrite to discard it");
    }
    const bool v2 = *version == 2;
    const std::size_t header_bytes = kTuneIdentityBytes + (v2 ? 0 : kTuneNumericsBytes);
    if (data.size() >= header_bytes) {
      if (data.compare(0, kTuneIdentityBytes, identity(*version, study_hash, parameters, constraints, budget)) != 0) {
        throw InputError("tuning journal '" + path.string() + "' belongs to another study (or another version of "
                         "this study file); use --overwrite to discard it");
      }
      const char* numerics_at = data.data() + kTuneIdentityBytes;
      require_numerics_version(v2 ? kUnrecordedNumericsVersion : get<std::uint32_t>(numerics_at), "",
                               "tuning journal '" + path.string() + "'",
                               "its evaluations cannot be resumed with new ones; use --overwrite to tune again");
      const std::size_t bytes = record_bytes(parameters, constraints);
      std::size_t pos = header_bytes;
      while (journal::sealed(data, pos, bytes)) {
        const char* p = data.data() + pos;
        TuneEvaluation e;
        e.index = get<std::uint32_t>(p);
        e.stage = get<std::uint8_t>(p);
        e.feasible = get<std::uint8_t>(p) != 0;
        e.runs = get<std::uint64_t>(p);
        e.runs_not_ok = get<std::uint64_t>(p);
        e.objective = get<double>(p);
        e.parameters.resize(parameters);
        for (auto& x : e.parameters) x = get<double>(p);
        e.violation = get<double>(p);
        e.constraint_values.resize(constraints);
        for (auto& x : e.constraint_values) x = get<double>(p);
        for (auto& statistic : e.statistics.values) {
          for (auto& v : statistic) v = get<double>(p);
        }
        if (e.index != existing.size()) break;  // records are written in order
        existing.push_back(std::move(e));
        pos += bytes;
      }
      good = pos;
    }
  }
  file_->start(good, head);
}

TuneJournal::~TuneJournal() = default;

void TuneJournal::append(const TuneEvaluation& evaluation) { file_->append(encode(evaluation), "tune-commit"); }

void TuneJournal::remove() { file_->remove(); }

}  // namespace rths
