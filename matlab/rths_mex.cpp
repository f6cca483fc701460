// The MEX gateway of rths for MATLAB and GNU Octave: the C MEX API the two share (interleaved
// complex, R2018a; no C++ MEX API). The +rths package's functions call it as
//
//   rths_mex('simulate', options)            -> struct: J1..J9, status, message, margins, plant[, history]
//   rths_mex('evaluate', X, options)         -> N x k double matrix
//   rths_mex('run', study_file, options)     -> struct: runs, runs_done_now, runs_not_ok, seconds, output
//   rths_mex('read_results', results_file)   -> struct of columns (numbers as double, labels as cellstr)
//
// where options is a struct of the name/value pairs the wrappers took (controller, case, motion,
// plant, params, seed, history, fidelity, intensity, tracking_signal, plant_gain, parameters,
// outputs, threads, overwrite). Every run goes through rths::api::Engine or the campaign runner,
// so MATLAB gets the bits `rths simulate` and `rths run` get. No C++ exception leaves
// mexFunction: errors become error('rths:input', msg) for bad input and error('rths:engine', msg)
// otherwise, raised after every C++ object of the call is destroyed.
#include "mex.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "rths/api/engine.hpp"
#include "rths/campaign/campaign.hpp"
#include "rths/campaign/campaign_runner.hpp"
#include "rths/campaign/results_so_far.hpp"
#include "rths/error.hpp"
#include "rths/io/run_export.hpp"
#include "rths/plant/plant_parameter_schema.hpp"
#include "rths/study/study.hpp"

namespace {

using namespace rths;

std::string text_of(const mxArray* a, const std::string& what) {
  if (!a || !mxIsChar(a)) throw InputError(what + ": expected a character vector");
  char* s = mxArrayToString(a);
  std::string out(s ? s : "");
  mxFree(s);
  return out;
}

double number_of(const mxArray* a, const std::string& what) {
  if (!a || !(mxIsDouble(a) || mxIsLogical(a) || mxIsInt32(a) || mxIsInt64(a)) || mxIsComplex(a) ||
      mxGetNumberOfElements(a) != 1) {
    throw InputError(what + ": expected a real scalar");
  }
  return mxGetScalar(a);
}

const mxArray* field(const mxArray* options, const char* name) {
  return options && mxIsStruct(options) ? mxGetField(options, 0, name) : nullptr;
}

std::vector<std::string> names_of(const mxArray* a, const std::string& what) {
  std::vector<std::string> out;
  if (!a) return out;
  if (mxIsChar(a)) return {text_of(a, what)};
  if (!mxIsCell(a)) throw InputError(what + ": expected a cell array of names, e.g. {'a3', 'ke'}");
  for (std::size_t i = 0; i < mxGetNumberOfElements(a); ++i) out.push_back(text_of(mxGetCell(a, static_cast<mwIndex>(i)), what));
  return out;
}

ControllerParameters::Value parameter_value(const std::string& name, const mxArray* v) {
  if (mxIsChar(v)) return text_of(v, "params." + name);
  if (mxIsLogical(v) && mxGetNumberOfElements(v) == 1) return mxIsLogicalScalarTrue(v);
  if (mxIsInt32(v) || mxIsInt64(v)) return static_cast<long long>(number_of(v, "params." + name));
  return number_of(v, "params." + name);
}

/// controller: 'smc', or a struct with type / plugin / study + label and parameters.
api::ControllerChoice controller_choice(const mxArray* options) {
  api::ControllerChoice c;
  const mxArray* controller = field(options, "controller");
  if (!controller) throw InputError("controller: required, e.g. 'controller', 'smc'");
  if (mxIsChar(controller)) {
    c.type = text_of(controller, "controller");
  } else if (mxIsStruct(controller)) {
    for (int k = 0; k < mxGetNumberOfFields(controller); ++k) {
      const std::string key = mxGetFieldNameByNumber(controller, k);
      const mxArray* v = mxGetFieldByNumber(controller, 0, k);
      if (key == "type") c.type = text_of(v, "controller.type");
      else if (key == "plugin") c.plugin = text_of(v, "controller.plugin");
      else if (key == "study") c.study = text_of(v, "controller.study");
      else if (key == "label") c.label = text_of(v, "controller.label");
      else c.parameters.emplace_back(key, parameter_value(key, v));
    }
  } else {
    throw InputError("controller: expected a type name such as 'smc' or a struct (plugin, or study and label)");
  }
  if (const mxArray* params = field(options, "params")) {
    if (!mxIsStruct(params)) throw InputError("params: expected a struct, e.g. struct('lambda', 150)");
    for (int k = 0; k < mxGetNumberOfFields(params); ++k) {
      const std::string key = mxGetFieldNameByNumber(params, k);
      c.parameters.emplace_back(key, parameter_value(key, mxGetFieldByNumber(params, 0, k)));
    }
  }
  return c;
}

api::RunSettings settings_of(const mxArray* options) {
  api::RunSettings s;
  s.controller = controller_choice(options);
  if (const mxArray* v = field(options, "case")) {
    s.case_name = mxIsChar(v) ? text_of(v, "case") : std::to_string(static_cast<long long>(number_of(v, "case")));
  }
  if (const mxArray* v = field(options, "motion")) s.motion = text_of(v, "motion");
  if (const mxArray* v = field(options, "fidelity")) s.fidelity = text_of(v, "fidelity");
  if (const mxArray* v = field(options, "tracking_signal")) s.tracking_signal = text_of(v, "tracking_signal");
  if (const mxArray* v = field(options, "intensity")) s.intensity = number_of(v, "intensity");
  if (const mxArray* v = field(options, "plant_gain")) s.plant_gain = number_of(v, "plant_gain");
  return s;
}

std::uint64_t seed_of(const mxArray* options) {
  const mxArray* v = field(options, "seed");
  if (!v) return 1;
  const double s = number_of(v, "seed");
  if (!(s >= 0) || s != std::floor(s) || s > 9.007199254740992e15) throw InputError("seed: expected a whole number >= 0");
  return static_cast<std::uint64_t>(s);
}

mxArray* scalar(double v) { return mxCreateDoubleScalar(v); }

mxArray* column(const double* data, std::size_t n) {
  mxArray* a = mxCreateDoubleMatrix(n, 1, mxREAL);
  if (n) std::memcpy(mxGetDoubles(a), data, n * sizeof(double));
  return a;
}

mxArray* plant_struct(const PlantParameters& p) {
  std::vector<const char*> names;
  for (const auto& info : plant_parameter_schema()) names.push_back(info.name.c_str());
  names.push_back("plant_gain");
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(names.size()), names.data());
  int k = 0;
  for (const auto& info : plant_parameter_schema()) mxSetFieldByNumber(s, 0, k++, scalar(info.value_in(p)));
  mxSetFieldByNumber(s, 0, k, scalar(p.command_gain));
  return s;
}

mxArray* history_struct(const TimeHistory& h) {
  std::vector<std::string> names = {"t_s", "x1_m", "x2_m", "x3_m", "x_m_m", "f_m_N", "y_gc_m"};
  std::vector<const TickSeries*> series = {&h.t_s, &h.x1_m, &h.x2_m, &h.x3_m, &h.x_m_m, &h.f_m_N, &h.y_gc_m};
  for (std::size_t i = 0; i < h.signal_info.size() && i < h.signals.size(); ++i) {
    names.push_back(h.signal_info[i].name);
    series.push_back(&h.signals[i]);
  }
  std::vector<const char*> c_names;
  for (const auto& n : names) c_names.push_back(n.c_str());
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(c_names.size()), c_names.data());
  for (std::size_t i = 0; i < series.size(); ++i) {
    mxSetFieldByNumber(s, 0, static_cast<int>(i), column(series[i]->data(), series[i]->size()));
  }
  return s;
}

mxArray* simulate(const mxArray* options) {
  const auto engine = api::shared_engine(settings_of(options));
  std::vector<std::pair<std::string, double>> values;
  if (const mxArray* plant = field(options, "plant")) {
    if (!mxIsStruct(plant)) throw InputError("plant: expected a struct, e.g. struct('a3', 2.1)");
    for (int k = 0; k < mxGetNumberOfFields(plant); ++k) {
      const std::string name = mxGetFieldNameByNumber(plant, k);
      values.emplace_back(name, number_of(mxGetFieldByNumber(plant, 0, k), "plant." + name));
    }
  }
  const mxArray* h = field(options, "history");
  const bool history = h && number_of(h, "history") != 0.0;
  const PlantParameters plant = engine->plant(values);
  const mxArray* t = field(options, "delay_tolerance");
  const bool tolerance = t && number_of(t, "delay_tolerance") != 0.0;
  const SimulationResult r = engine->simulate(plant, seed_of(options), history, tolerance);
  std::vector<std::string> names;
  for (int j = 1; j <= kNumCriteria; ++j) names.push_back("J" + std::to_string(j));
  for (const char* n : {"status", "message", "force_margin", "command_margin", "stability_margin", "delay_margin_ms",
                        "margin_basis", "delay_tolerance_ms", "delay_tolerance_capped", "peak_force_N", "ticks", "plant"}) {
    names.push_back(n);
  }
  if (history) names.push_back("history");
  std::vector<const char*> c_names;
  for (const auto& n : names) c_names.push_back(n.c_str());
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(c_names.size()), c_names.data());
  int k = 0;
  for (int j = 0; j < kNumCriteria; ++j) mxSetFieldByNumber(s, 0, k++, scalar(r.criteria[j]));
  mxSetFieldByNumber(s, 0, k++, mxCreateString(std::string(to_string(r.status)).c_str()));
  mxSetFieldByNumber(s, 0, k++, mxCreateString(r.message.c_str()));
  mxSetFieldByNumber(s, 0, k++, scalar(r.force_margin));
  mxSetFieldByNumber(s, 0, k++, scalar(r.command_margin));
  mxSetFieldByNumber(s, 0, k++, scalar(r.stability_margin_per_s));
  mxSetFieldByNumber(s, 0, k++, scalar(r.delay_margin_ms));
  mxSetFieldByNumber(s, 0, k++, mxCreateString(margin_basis_text(r.margin_basis).c_str()));
  mxSetFieldByNumber(s, 0, k++, scalar(r.delay_tolerance_ms));
  mxSetFieldByNumber(s, 0, k++, mxCreateLogicalScalar(r.delay_tolerance_capped));
  mxSetFieldByNumber(s, 0, k++, scalar(r.peak_force_N));
  mxSetFieldByNumber(s, 0, k++, scalar(r.ticks));
  mxSetFieldByNumber(s, 0, k++, plant_struct(plant));
  if (history && r.history) mxSetFieldByNumber(s, 0, k, history_struct(*r.history));
  return s;
}

/// The 'threads' option: a whole number 0..4096 (0: all the CPUs the process may use); a NaN,
/// a fraction or a negative number is refused (a cast to int of NaN is undefined).
int threads_of(const mxArray* options) {
  const mxArray* t = field(options, "threads");
  if (!t) return 0;
  const double v = number_of(t, "threads");
  if (!(v >= 0.0 && v <= 4096.0) || v != std::floor(v)) {
    throw InputError(fmt::format("threads = {}: expected a whole number, 0 (all the CPUs this process may use) .. 4096", v));
  }
  return static_cast<int>(v);
}

mxArray* evaluate(const mxArray* x, const mxArray* options) {
  if (!x || !mxIsDouble(x) || mxIsComplex(x) || mxGetNumberOfDimensions(x) != 2) {
    throw InputError("X: expected a real double matrix, one plant per row");
  }
  const auto parameters = names_of(field(options, "parameters"), "parameters");
  const std::size_t rows = mxGetM(x), cols = mxGetN(x);
  if (cols != parameters.size()) {
    throw InputError("X: " + std::to_string(cols) + " columns for " + std::to_string(parameters.size()) +
                     " parameters (one column per name in 'parameters')");
  }
  std::vector<std::string> output_names = names_of(field(options, "outputs"), "outputs");
  if (output_names.empty()) output_names = {"J2", "J4"};
  const auto outputs = api::parse_outputs(output_names);
  const int threads = threads_of(options);
  const auto engine = api::shared_engine(settings_of(options));
  // MATLAB is column-major: plant i is row i.
  const double* data = mxGetDoubles(x);
  std::vector<double> plants(rows * cols);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t k = 0; k < cols; ++k) plants[i * cols + k] = data[k * rows + i];
  }
  const std::vector<double> y = engine->evaluate(plants, rows, parameters, outputs, seed_of(options), threads);
  mxArray* out = mxCreateDoubleMatrix(rows, outputs.size(), mxREAL);
  double* o = mxGetDoubles(out);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t k = 0; k < outputs.size(); ++k) o[k * rows + i] = y[i * outputs.size() + k];
  }
  return out;
}

mxArray* run(const mxArray* file, const mxArray* options) {
  const Study study = Study::from_file(text_of(file, "study file"));
  CampaignRunOptions o;
  o.threads = threads_of(options);
  if (const mxArray* v = field(options, "overwrite")) o.overwrite = number_of(v, "overwrite") != 0.0;
  if (const mxArray* v = field(options, "output")) o.output = text_of(v, "output");
  o.progress = ProgressMode::kNone;
  if (const mxArray* v = field(options, "progress")) {
    if (number_of(v, "progress") != 0.0) o.progress = ProgressMode::kLog;
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError("run: " + why);
  const Campaign campaign(study);
  const CampaignRunSummary r = run_campaign(campaign, o);
  const char* names[] = {"runs", "runs_already_done", "runs_done_now", "runs_not_ok", "seconds", "complete", "output"};
  mxArray* s = mxCreateStructMatrix(1, 1, 7, names);
  mxSetFieldByNumber(s, 0, 0, scalar(static_cast<double>(r.runs_total)));
  mxSetFieldByNumber(s, 0, 1, scalar(static_cast<double>(r.runs_already_done)));
  mxSetFieldByNumber(s, 0, 2, scalar(static_cast<double>(r.runs_done_now)));
  mxSetFieldByNumber(s, 0, 3, scalar(static_cast<double>(r.runs_not_ok)));
  mxSetFieldByNumber(s, 0, 4, scalar(r.seconds));
  mxSetFieldByNumber(s, 0, 5, mxCreateLogicalScalar(r.complete));
  mxSetFieldByNumber(s, 0, 6, mxCreateString(r.output.string().c_str()));
  return s;
}

/// The columns of `rths export`, read from the results directly: labels as cellstr, numbers as
/// double (NaN where a run has none, ±Inf for an infinite margin).
mxArray* read_results(const mxArray* file) {
  const std::vector<ExportColumn> columns = export_columns(read_results_so_far(text_of(file, "results file")));
  std::vector<const char*> names;
  for (const auto& c : columns) names.push_back(c.name.c_str());
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(names.size()), names.data());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const ExportColumn& c = columns[k];
    if (c.kind == ExportColumn::Kind::kLabel) {
      mxArray* cell = mxCreateCellMatrix(c.labels.size(), 1);
      for (std::size_t i = 0; i < c.labels.size(); ++i) mxSetCell(cell, i, mxCreateString(c.labels[i].c_str()));
      mxSetFieldByNumber(s, 0, static_cast<int>(k), cell);
    } else {
      mxSetFieldByNumber(s, 0, static_cast<int>(k), column(c.numbers.data(), c.numbers.size()));
    }
  }
  return s;
}

mxArray* dispatch(int nrhs, const mxArray* prhs[]) {
  if (nrhs < 1 || !mxIsChar(prhs[0])) throw InputError("rths_mex: the first argument names the call (simulate, evaluate, run, read_results)");
  const std::string call = text_of(prhs[0], "call");
  const auto arg = [&](int i) -> const mxArray* { return i < nrhs ? prhs[i] : nullptr; };
  if (call == "simulate") return simulate(arg(1));
  if (call == "evaluate") return evaluate(arg(1), arg(2));
  if (call == "run") return run(arg(1), arg(2));
  if (call == "read_results") return read_results(arg(1));
  throw InputError("rths_mex: unknown call '" + call + "'; expected simulate, evaluate, run or read_results");
}

}  // namespace

extern "C" void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  (void)nlhs;
  // error() does not return (it unwinds through the interpreter): every C++ object of the call
  // is gone before it is raised.
  static std::string message;
  const char* id = nullptr;
  try {
    plhs[0] = dispatch(nrhs, prhs);
    return;
  } catch (const InputError& e) {
    message = e.what();
    id = "rths:input";
  } catch (const std::exception& e) {
    message = e.what();
    id = "rths:engine";
  } catch (...) {
    message = "unknown error";
    id = "rths:engine";
  }
  mexErrMsgIdAndTxt(id, "%s", message.c_str());
}
