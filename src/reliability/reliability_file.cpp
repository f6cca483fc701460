#include "rths/reliability/reliability_file.hpp"

#include <algorithm>
#include <cmath>

#include <cmath>
#include <fmt/core.h>
#include <system_error>

#include "rths/error.hpp"
#include "io/file_provenance.hpp"
#include "rths/io/hdf5_file.hpp"

namespace rths {
namespace {

constexpr const char* kReliabilityFormat = "rths-reliability";
// Version 2: the replicates of subset simulation (replicate_probability, replicate_cov,
// replicate_spread, warning); a version 1 file reads as one replicate without a warning.
constexpr std::int64_t kReliabilityFormatVersion = 2;

template <class F>
std::vector<double> column(const ReliabilityFile& f, F field) {
  std::vector<double> out;
  for (const auto& e : f.estimates) out.push_back(static_cast<double>(field(e)));
  return out;
}

void write_estimates(h5::Id root, const ReliabilityFile& f) {
  h5::Handle g = h5::create_group(root, "estimates");
  std::vector<std::string> controller, case_label, motion, method, message, status;
  for (const auto& e : f.estimates) {
    controller.push_back(e.controller);
    case_label.push_back(e.case_label);
    motion.push_back(e.motion);
    method.push_back(e.method);
    message.push_back(e.message.empty() ? " " : e.message);
    status.push_back(e.point_status.empty() ? "-" : e.point_status);
  }
  h5::write_string_vector(g.id(), "controller", controller, "controller entry");
  h5::write_string_vector(g.id(), "case", case_label, "case label");
  h5::write_string_vector(g.id(), "motion", motion, "motion label");
  h5::write_string_vector(g.id(), "method", method, "monte-carlo, subset, form or worst-case");
  h5::write_vector(g.id(), "failure_probability", column(f, [](const auto& e) { return e.probability; }), "1",
                   "P_f (form: Phi(-beta)); NaN for worst-case");
  h5::write_vector(g.id(), "cov", column(f, [](const auto& e) { return e.cov; }), "1", "coefficient of variation of P_f");
  h5::write_vector(g.id(), "ci95_low", column(f, [](const auto& e) { return e.ci95_low; }), "1", "monte-carlo: exact 95 % interval");
  h5::write_vector(g.id(), "ci95_high", column(f, [](const auto& e) { return e.ci95_high; }), "1", "monte-carlo: exact 95 % interval");
  h5::write_vector(g.id(), "runs", column(f, [](const auto& e) { return e.runs; }), "1", "evaluations of the limit state");
  h5::write_vector(g.id(), "levels", column(f, [](const auto& e) { return e.levels; }), "1", "subset: levels");
  h5::write_vector(g.id(), "beta", column(f, [](const auto& e) { return e.beta; }), "1",
                   "reliability index: form, +-|u*|; others, -Phi^-1(P_f)");
  h5::write_vector(g.id(), "converged", column(f, [](const auto& e) { return e.converged ? 1 : 0; }), "1", "1 when the method converged");
  h5::write_string_vector(g.id(), "message", message, "how the estimate ended");
  std::size_t k = 1;
  for (const auto& e : f.estimates) k = std::max(k, e.replicate_probability.size());
  std::vector<double> rp, rc;
  std::vector<std::string> warning;
  for (const auto& e : f.estimates) {
    for (std::size_t i = 0; i < k; ++i) {
      rp.push_back(i < e.replicate_probability.size() ? e.replicate_probability[i] : std::nan(""));
      rc.push_back(i < e.replicate_cov.size() ? e.replicate_cov[i] : std::nan(""));
    }
    warning.push_back(e.warning.empty() ? " " : e.warning);
  }
  h5::write_matrix(g.id(), "replicate_probability", rp, f.estimates.size(), k, "1",
                   "subset: each replicate's P_f (NaN beyond an estimate's replicates)");
  h5::write_matrix(g.id(), "replicate_cov", rc, f.estimates.size(), k, "1", "subset: each replicate's CoV");
  h5::write_vector(g.id(), "replicate_spread", column(f, [](const auto& e) { return e.replicate_spread; }), "1",
                   "sample CoV of the replicates' P_f (NaN for one)");
  h5::write_string_vector(g.id(), "warning", warning, "when replicates disagree (\" \" when they agree)");
  const std::size_t d = f.parameter_names.size();
  std::vector<double> u, x, criteria, point_g;
  for (const auto& e : f.estimates) {
    for (std::size_t k = 0; k < d; ++k) {
      u.push_back(k < e.point_u.size() ? e.point_u[k] : std::nan(""));
      x.push_back(k < e.point.size() ? e.point[k] : std::nan(""));
    }
    criteria.insert(criteria.end(), e.point_criteria.j.begin(), e.point_criteria.j.end());
    point_g.push_back(e.point_g);
  }
  h5::write_matrix(g.id(), "point_u", u, f.estimates.size(), d, "1",
                   "form: the design point, worst-case: the worst point, in standard normal coordinates; NaN otherwise");
  h5::write_matrix(g.id(), "point", x, f.estimates.size(), d, "parameters' units (index/parameter_units)",
                   "the same point in the parameters' units");
  h5::write_vector(g.id(), "point_g", point_g, "1", "the limit-state value there");
  h5::write_string_vector(g.id(), "point_status", status, "the run there: ok, force_limit, diverged, error, or -");
  h5::write_matrix(g.id(), "point_J", criteria, f.estimates.size(), kNumCriteria, criteria_units_text(),
                   "the run there: " + criteria_span_text());
}

void write_levels(h5::Id root, const ReliabilityFile& f) {
  h5::Handle g = h5::create_group(root, "levels");
  const std::size_t d = f.parameter_names.size();
  for (std::size_t i = 0; i < f.estimates.size(); ++i) {
    const auto& e = f.estimates[i];
    if (e.level_threshold.empty()) continue;
    h5::Handle row = h5::create_group(g.id(), fmt::format("estimate_{}", i));
    h5::write_vector(row.id(), "threshold", e.level_threshold, "1", "b_j, the last 0");
    h5::write_vector(row.id(), "conditional_probability", e.level_probability, "1", "p_j");
    h5::write_vector(row.id(), "acceptance_rate", e.level_acceptance, "1", "of the chains' candidates");
    h5::write_vector(row.id(), "gamma", e.level_gamma, "1", "chain correlation factor");
    for (std::size_t j = 0; j < e.level_u.size(); ++j) {
      const std::size_t n = e.level_g[j].size();
      h5::write_matrix(row.id(), fmt::format("u_{}", j), e.level_u[j], n, d, "1", "the level's points, standard normal");
      h5::write_vector(row.id(), fmt::format("g_{}", j), e.level_g[j], "1", "their limit-state values");
    }
  }
}

void write_contents(h5::Id root, const ReliabilityFile& f) {
  h5::write_attribute(root, "format", std::string(kReliabilityFormat));
  h5::write_attribute(root, "format_version", kReliabilityFormatVersion);
  h5::write_attribute(root, "study_name", f.study_name);
  h5::write_attribute(root, "study_hash", f.study_hash);
  h5::write_attribute(root, "method", f.method);
  h5::write_attribute(root, "seed", static_cast<std::int64_t>(f.seed));
  h5::write_provenance(root, f);
  h5::Handle index = h5::create_group(root, "index");
  h5::write_string_vector(index.id(), "failure", f.failure, "failure events: any is a failure");
  h5::write_string_vector(index.id(), "parameter_names", f.parameter_names, "the varying parameters, in order");
  h5::write_string_vector(index.id(), "parameter_units", f.parameter_units, "their units");
  h5::write_string_vector(index.id(), "parameter_distributions", f.parameter_distributions, "their distributions");
  write_estimates(root, f);
  write_levels(root, f);
}

}  // namespace

void ReliabilityFile::write(const std::filesystem::path& path) const {
  h5::write_file_atomically(path, "reliability file", "reliability-tmp", [&](h5::Id root) { write_contents(root, *this); });
}

bool ReliabilityFile::is_reliability_file(const std::filesystem::path& path) {
  return h5::file_format(path) == kReliabilityFormat;
}

namespace {

void read_identity(h5::Id root, ReliabilityFile& f) {
  if (h5::read_string_attribute(root, "format") != kReliabilityFormat) throw InputError("not a reliability file");
  f.study_name = h5::read_string_attribute(root, "study_name");
  f.study_hash = h5::read_string_attribute(root, "study_hash");
  f.method = h5::read_string_attribute(root, "method");
  f.seed = static_cast<std::uint64_t>(h5::read_int_attribute(root, "seed"));
  h5::read_provenance(root, f);
  f.failure = h5::read_string_vector(root, "index/failure");
  f.parameter_names = h5::read_string_vector(root, "index/parameter_names");
  f.parameter_units = h5::read_string_vector(root, "index/parameter_units");
  f.parameter_distributions = h5::read_string_vector(root, "index/parameter_distributions");
}

/// /estimates: the columns, checked to have one length and the file's dimensions.
void read_estimates(h5::Id root, ReliabilityFile& f) {
  const auto text = [&](const char* name) { return h5::read_string_vector(root, std::string("estimates/") + name); };
  const auto number = [&](const char* name) { return h5::read_vector(root, std::string("estimates/") + name); };
  const auto controller = text("controller"), case_label = text("case"), motion = text("motion"), method = text("method"),
             message = text("message"), status = text("point_status");
  const auto p = number("failure_probability"), cov = number("cov"), lo = number("ci95_low"), hi = number("ci95_high"),
             runs = number("runs"), levels = number("levels"), beta = number("beta"), converged = number("converged"),
             point_g = number("point_g");
  std::size_t rows = 0, cols = 0, jr = 0, jc = 0, xr = 0, xc = 0;
  const auto u = h5::read_matrix(root, "estimates/point_u", rows, cols);
  const auto x = h5::read_matrix(root, "estimates/point", xr, xc);
  const auto criteria = h5::read_matrix(root, "estimates/point_J", jr, jc);
  const std::size_t n = controller.size();
  for (const std::size_t size : {case_label.size(), motion.size(), method.size(), message.size(), status.size(), p.size(),
                                 cov.size(), lo.size(), hi.size(), runs.size(), levels.size(), beta.size(),
                                 converged.size(), point_g.size(), rows, xr, jr}) {
    if (size != n) throw InputError("the /estimates datasets differ in length");
  }
  if (jc != kNumCriteria || cols != f.parameter_names.size() || xc != cols) throw InputError("/estimates has the wrong shape");
  for (std::size_t i = 0; i < n; ++i) {
    ReliabilityEstimate e;
    e.controller = controller[i];
    e.case_label = case_label[i];
    e.motion = motion[i];
    e.method = method[i];
    e.message = message[i] == " " ? "" : message[i];
    e.point_status = status[i] == "-" ? "" : status[i];
    e.probability = p[i];
    e.cov = cov[i];
    e.ci95_low = lo[i];
    e.ci95_high = hi[i];
    e.runs = static_cast<std::uint64_t>(runs[i]);
    e.levels = static_cast<std::uint32_t>(levels[i]);
    e.beta = beta[i];
    e.converged = converged[i] != 0.0;
    e.point_g = point_g[i];
    if (e.method == "form" || e.method == "worst-case") {
      e.point_u.assign(u.begin() + static_cast<long>(i * cols), u.begin() + static_cast<long>((i + 1) * cols));
      e.point.assign(x.begin() + static_cast<long>(i * cols), x.begin() + static_cast<long>((i + 1) * cols));
    }
    std::copy_n(criteria.begin() + static_cast<long>(i * kNumCriteria), kNumCriteria, e.point_criteria.j.begin());
    f.estimates.push_back(std::move(e));
  }
  if (!h5::exists(root, "estimates/replicate_probability")) {  // format version 1: one replicate each
    for (auto& e : f.estimates) {
      e.replicate_probability = {e.probability};
      e.replicate_cov = {e.cov};
    }
    return;
  }
  std::size_t rr = 0, rk = 0, cr = 0, ck = 0;
  const auto rp = h5::read_matrix(root, "estimates/replicate_probability", rr, rk);
  const auto rc = h5::read_matrix(root, "estimates/replicate_cov", cr, ck);
  const auto spread = number("replicate_spread");
  const auto warning = text("warning");
  if (rr != n || cr != n || ck != rk || spread.size() != n || warning.size() != n) {
    throw InputError("the replicate datasets of /estimates have the wrong shape");
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto& e = f.estimates[i];
    for (std::size_t j = 0; j < rk; ++j) {
      if (j > 0 && std::isnan(rp[i * rk + j])) break;
      e.replicate_probability.push_back(rp[i * rk + j]);
      e.replicate_cov.push_back(rc[i * rk + j]);
    }
    e.replicate_spread = spread[i];
    e.warning = warning[i] == " " ? "" : warning[i];
  }
}

/// /levels/estimate_<i>: subset simulation's levels.
void read_levels(h5::Id root, ReliabilityFile& f) {
  for (std::size_t i = 0; i < f.estimates.size(); ++i) {
    auto& e = f.estimates[i];
    const std::string group = fmt::format("levels/estimate_{}", i);
    if (!h5::exists(root, group)) continue;
    e.level_threshold = h5::read_vector(root, group + "/threshold");
    e.level_probability = h5::read_vector(root, group + "/conditional_probability");
    e.level_acceptance = h5::read_vector(root, group + "/acceptance_rate");
    e.level_gamma = h5::read_vector(root, group + "/gamma");
    for (std::size_t j = 0; j < e.level_threshold.size(); ++j) {
      std::size_t r = 0, c = 0;
      e.level_u.push_back(h5::read_matrix(root, fmt::format("{}/u_{}", group, j), r, c));
      e.level_g.push_back(h5::read_vector(root, fmt::format("{}/g_{}", group, j)));
    }
  }
}

}  // namespace

ReliabilityFile ReliabilityFile::read(const std::filesystem::path& path) {
  h5::Handle file = h5::open_file_read(path);
  ReliabilityFile f;
  try {
    read_identity(file.id(), f);
    read_estimates(file.id(), f);
    read_levels(file.id(), f);
  } catch (const InputError& e) {
    throw InputError("reliability file '" + path.string() + "': " + e.what());
  }
  return f;
}

}  // namespace rths
