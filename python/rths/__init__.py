"""rths: Monte Carlo robustness studies of controllers for real-time hybrid simulation (RTHS).

The engine of the `rths` command for Python: single runs with their time histories, many plants
at once through the batched kernel (a model function for OpenTURNS, SALib, UQpy), studies and
their results files as pandas DataFrames. Every run is bit for bit the run `rths simulate` and
`rths run` make. See docs/python.md.

    >>> import rths
    >>> r = rths.simulate(controller="smc", case=2, motion="kobe", plant={"a3": 2.1})
    >>> r.status, r.criteria["J4"]
"""

import io
import json
import os

from . import _rths
from ._rths import InputError, Result

__version__ = _rths.__version__
#: The numerics version of this build (docs/model.md §12): files record theirs as the root
#: attribute `numerics_version` (absent: 1).
numerics_version = _rths.numerics_version
__all__ = ["simulate", "evaluate", "Study", "stability", "reliability", "read_results", "summary", "controllers",
           "parameters", "interrupt",
           "InputError", "Result", "__version__", "numerics_version"]


def simulate(controller, case=1, motion="el-centro", plant=None, params=None, seed=1, history=False,
             fidelity="exact", intensity=0.4, tracking_signal="measured", plant_gain=None, study=None, sample=0):
    """One virtual RTHS run, as `rths simulate` runs it.

    With study= (an rths.Study or a study file's path): one run of that study replayed exactly as
    `rths run` ran it, as `rths simulate --study` does: controller, case and motion are then the
    study's labels ("PI-P", 1 or a case file's name, "el-centro"), sample its sample index (0 is
    the nominal plant when the study has one); plant, noise and settings come from the study.

    controller: a type name ("pi-p", "smc", "blocks" needs a study), or a dict: {"type": "smc",
        "lambda": 150}, {"plugin": "path/libname.so", ...its parameters}, or a study file's entry
        {"study": "study.toml", "label": "PI-P"} (with that entry's settings), or an object with
        update() and `states`: a controller written in Python (docs/python.md).
    case: 1..4 or a case file (JSON). motion: "el-centro", "kobe", "morgan-hill", "chirp" or a
        motion file. plant: plant parameters by name (`rths.parameters()`), the others nominal.
    params: controller parameters (`rths.controllers()`). seed: the sensor-noise seed.
    history: keep the time histories (Result.history: read-only NumPy arrays viewing the engine's
        buffers, no copy). fidelity: "exact" or "simulink". intensity: scale on the record.

    Returns a Result (.status, .criteria J1..J9, .force_margin, .plant, .history). Bad input
    raises rths.InputError (a ValueError) with the engine's message; a diverging plant is a
    status, never an exception.
    """
    if study is not None:
        defaults = (plant, params, seed, fidelity, intensity, tracking_signal, plant_gain)
        if defaults != (None, None, 1, "exact", 0.4, "measured", None):
            raise InputError("simulate(study=...) replays the study's run exactly: plant, params, seed, fidelity, "
                             "intensity, tracking_signal and plant_gain come from the study (edit the study instead)")
        if not isinstance(controller, str):
            raise InputError("simulate(study=...): controller is a label of the study's [controllers] (a str), got %r"
                             % (controller,))
        return _rths.replay(_study_of(study, "simulate"), int(sample), controller, str(case), str(motion), history)
    if sample != 0:
        raise InputError("simulate(sample=%r): a sample index needs study= (the study whose plant it is)" % (sample,))
    _check_controller_argument(controller)
    return _rths.simulate(controller, case, motion, dict(plant or {}), dict(params or {}), seed, history,
                          fidelity, intensity, tracking_signal, plant_gain)


def _study_of(study, caller):
    """The _rths.Study of an rths.Study or a study file's path."""
    if isinstance(study, Study):
        return study._study
    if isinstance(study, (str, os.PathLike)):
        return _rths.Study.from_file(os.fspath(study))
    raise InputError("%s(study=...): expected an rths.Study or a study file's path, got %r" % (caller, study))


def _check_controller_argument(controller):
    """Mistakes the engine would report as internals: a class for an instance, an object without
    update()."""
    if isinstance(controller, (str, dict)):
        return
    if isinstance(controller, type):
        raise InputError("controller: got the class %s; pass an instance, controller=%s()"
                         % (controller.__name__, controller.__name__))
    if not callable(getattr(controller, "update", None)):
        raise InputError("controller: %r has no update() method; a controller written in Python defines "
                         "update(t_s, x_d_m, v_d_mps, a_d_mps2, x_m_m, f_m_N, state) (docs/python.md), or pass a "
                         "type name (\"smc\") or a dict ({\"type\": \"smc\", ...})" % (controller,))


def _frames(tables_json):
    """`rths ... --format json` tables as {title: DataFrame}, in their order."""
    import pandas as pd
    return {t["title"]: pd.DataFrame(t.get("rows", []), columns=t.get("columns", [])) for t in json.loads(tables_json)}


def stability(study, samples=1000, threads=0, seed=None, delay_margin=True, output=None):
    """The linear stability analysis of `samples` plants per controller entry and case, as
    `rths stability` runs it (docs/model.md section 13): no simulation. study: an rths.Study or a
    study file's path (controllers written in Python included). Writes the stability file
    (output, default the study's output with .stability.h5) and returns its tables as
    {title: DataFrame}, the tables `rths stability --format json` prints."""
    tables = _rths.stability_json(_study_of(study, "stability"), int(samples), int(threads), seed, bool(delay_margin),
                                     None if output is None else os.fspath(output))
    return _frames(tables)


def reliability(study, threads=0, output=None, overwrite=False):
    """The probability of failure of each controller, case and motion by the study's
    [reliability] table, as `rths reliability` runs it: resumable from its journal (Ctrl-C stops
    it; running it again resumes). Writes the reliability file (output, default the study's
    output with .reliability.h5) and returns its tables as {title: DataFrame}, those `rths
    summary FILE.reliability.h5 --format json` prints."""
    tables = _rths.reliability_json(_study_of(study, "reliability"), int(threads),
                                       None if output is None else os.fspath(output), bool(overwrite))
    return _frames(tables)


def evaluate(X, parameters, controller, case=1, motion="el-centro", outputs=("J2", "J4"), threads=0,
             params=None, seed=1, fidelity="exact", intensity=0.4, tracking_signal="measured", plant_gain=None):
    """Runs N plants in parallel through the batched kernel: the model function of a UQ library.

    X: (N, len(parameters)) real array, one plant per row, the values of `parameters` (plant
        parameter names) in their units; the others stay nominal.
    outputs: any of "J1".."J9", "force_margin", "command_margin", "stability_margin",
    "delay_margin_ms", "status" (0 ok, 1 force
        limit, 2 diverged, 3 error). threads: 0 = all the CPUs this process may use.

    Returns an (N, len(outputs)) float64 array; row i is bit for bit what simulate() gives for
    plant i (NaN where a run has no such value, e.g. J of a diverged run). The GIL is released
    while the engine runs; Ctrl-C stops it within about a second (KeyboardInterrupt).
    """
    _check_controller_argument(controller)
    return _rths.evaluate(X, list(parameters), controller, case, motion, list(outputs), threads, dict(params or {}),
                          seed, fidelity, intensity, tracking_signal, plant_gain)


class Study:
    """A study, read and checked exactly as `rths run` reads a study file.

    rths.Study.from_file("studies/quickstart.toml") or rths.Study({...}) with the keys of a study
    file (docs/study-format.md): {"name": "s", "samples": 8, "cases": [1, 2], "controllers":
    {"PI-P": {"type": "pi-p"}}, ...}; relative file names are relative to `base_dir` (default: the
    working directory).
    """

    def __init__(self, keys, base_dir=None):
        if isinstance(keys, _rths.Study):
            self._study = keys
        elif isinstance(keys, dict):
            self._study = _rths.Study.from_dict(keys, os.fspath(base_dir or os.getcwd()))
        else:
            raise TypeError("rths.Study: expected a dict of study keys, or use rths.Study.from_file(path)")

    @classmethod
    def from_file(cls, path):
        return cls(_rths.Study.from_file(os.fspath(path)))

    name = property(lambda self: self._study.name)
    text = property(lambda self: self._study.text, doc="the study's TOML text (stored in its results file)")
    hash = property(lambda self: self._study.hash, doc="the study's identity (16 hex digits)")
    output = property(lambda self: self._study.output, doc="the results file `run` writes")
    num_runs = property(lambda self: self._study.num_runs)
    warnings = property(lambda self: self._study.warnings)
    notes = property(lambda self: self._study.notes,
                     doc="what the reader passed over, said once (a motion file's skipped header line)")

    def run(self, threads=0, progress=True, output=None, overwrite=False):
        """Runs the study as `rths run` does: the same results file, resumable from its journal
        (a killed or interrupted run goes on where it stopped). Ctrl-C stops it after the commit
        in progress and raises KeyboardInterrupt; running it again resumes. Returns a dict: runs,
        runs_already_done, runs_done_now, runs_not_ok, seconds, complete, output."""
        return self._study.run(threads, progress, None if output is None else os.fspath(output), overwrite)

    def __repr__(self):
        return "<rths.Study %r: %d runs -> %s>" % (self.name, self.num_runs, self.output)


def read_results(path):
    """Every run of a results file as a pandas DataFrame, one row per run: sample, controller,
    case, motion, the study's plant parameters, J1..J9, status, force_margin, peak_command,
    command_margin, stability_margin, delay_margin_ms (the columns of `rths export`, every double
    to the bit; the stability margins NaN in files written before they were recorded). A study still running
    gives the runs done so far."""
    import pandas as pd
    text = _rths.export_csv(os.fspath(path))
    labels = {"controller": str, "case": str, "motion": str, "status": str}
    return pd.read_csv(io.StringIO(text), dtype=labels, float_precision="round_trip", keep_default_na=False,
                       na_values={c: ["nan"] for c in _float_columns(text)})


def _float_columns(csv_text):
    header = csv_text.split("\n", 1)[0].split(",")
    return [c for c in header if c not in ("sample", "controller", "case", "motion", "status")]


def summary(path, include_not_ok=False, every_table=False):
    """The statistics table `rths summary` prints, as a pandas DataFrame: one row per controller,
    case, motion and J (n, not ok, mean, std, min, p5, p50, p95, max, CI95 low, CI95 high), over
    the runs that finished ok (include_not_ok=True pools the force-limit runs).

    every_table=True: every table `rths summary --format json` prints (the share of runs not ok,
    the stability margins and delay tolerances, warnings, ...) as {title: DataFrame}, in order."""
    frames = _frames(_rths.summary_json(os.fspath(path), include_not_ok))
    if every_table:
        return frames
    for frame in frames.values():
        if "mean" in frame.columns and "J" in frame.columns:
            return frame
    raise InputError("%s: no statistics table (no run has finished yet?)" % os.fspath(path))


def controllers():
    """The controller types (`rths controllers`): list of dicts with type, summary and
    parameters (name, kind, default, range, unit, description)."""
    return _rths.controllers()


def parameters():
    """The plant parameters (`rths parameters`): list of dicts with name, symbol, unit, nominal
    value, the benchmark's distribution and what each is."""
    return json.loads(_rths.parameters_json())


def interrupt():
    """Asks the running evaluate() or Study.run() to stop, as Ctrl-C does, from any thread (Ctrl-C
    reaches only a call on the main thread). That call raises KeyboardInterrupt; a study's journal
    stays resumable."""
    _rths.interrupt()
