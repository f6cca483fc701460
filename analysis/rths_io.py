"""Reading rths files with h5py: results files (rths run) and time-history files (rths simulate
--history, or the histories kept inside a results file). Layouts: docs/results-format.md and
docs/history-format.md."""

from collections.abc import Mapping

import h5py
import numpy as np

CRITERIA = ["J%d" % j for j in range(1, 10)]
UNITS = {"J1": "ms"}


def criterion_label(name):
    """'J4' -> 'J4 (%)', 'J1' -> 'J1 (ms)'."""
    return "%s (%s)" % (name, UNITS.get(name, "%"))


def _latex_unit(unit):
    """'1/s^2' -> '1/s$^2$' for matplotlib's mathtext."""
    if "^" in unit:
        base, power = unit.split("^", 1)
        return "%s$^{%s}$" % (base, power)
    return unit


def _strings(dataset):
    return [s.decode() if isinstance(s, bytes) else str(s) for s in dataset[()]]


def case_group(label):
    return "case" + label if label.isdigit() else label


class Results:
    """An rths results file in memory: runs[(controller, case, motion)] = dict(J=(N, 9), status=(N,))."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") not in (b"rths-results", "rths-results"):
                raise ValueError("%s is not an rths results file" % path)
            self.path = path
            self.study_name = _attr(f, "study_name")
            self.controllers = _strings(f["index/controllers"])
            self.cases = _strings(f["index/cases"])
            self.motions = _strings(f["index/motions"])
            self.parameter_names = _strings(f["index/parameters"])
            units = _strings(f["index/parameter_units"])
            # The symbols are in files of rths 0.3 and later; older files are labelled by name.
            symbols = _strings(f["index/parameter_symbols"]) if "index/parameter_symbols" in f else self.parameter_names
            self.parameter_labels = {
                p: "%s (%s)" % (sym, _latex_unit(u)) for p, sym, u in zip(self.parameter_names, symbols, units)
            }
            self.parameters = {p: f["samples/" + p][()] for p in self.parameter_names}
            self.nominal = f["samples/nominal"][()].astype(bool)
            self.runs = {}
            for c in self.controllers:
                for k in self.cases:
                    for m in self.motions:
                        g = f["runs/%s/%s/%s" % (c, case_group(k), m)]
                        run = {"J": g["J"][()], "status": g["status"][()]}
                        # Format 5 and later: the delay each run tolerates (NaN unless computed).
                        for name in ("delay_margin_ms", "delay_tolerance_ms", "delay_tolerance_capped"):
                            if name in g:
                                run[name] = g[name][()]
                        self.runs[(c, k, m)] = run
            self.histories = []
            if "histories" in f:
                f["histories"].visititems(lambda name, obj: self._collect(name, obj))

    def _collect(self, name, obj):
        if isinstance(obj, h5py.Group) and name.split("/")[-1].startswith("sample_"):
            self.histories.append("histories/" + name)

    def split_by_status(self, controller, case, motion, criterion):
        """The run's J split by status (codes of docs/results-format.md): `ok` (finished within the
        force limit), `force_limit` (finished, J values of those runs), and `stopped` (diverged or
        error: no J, only their number); pending runs are left out."""
        j = CRITERIA.index(criterion)
        run = self.runs[(controller, case, motion)]
        col, status = run["J"][:, j], run["status"]
        return {"ok": col[(status == 0) & np.isfinite(col)],
                "force_limit": col[(status == 1) & np.isfinite(col)],
                "stopped": int(np.count_nonzero(status >= 2))}

    def values(self, controller, case, motion, criterion):
        """J values of the runs that finished ok (the rule of every table: runs not ok are counted
        apart) and the nominal run's value when it finished ok (or None)."""
        j = CRITERIA.index(criterion)
        run = self.runs[(controller, case, motion)]
        col = run["J"][:, j]
        ok = np.isfinite(col) & (run["status"] == 0)
        nominal = None
        if self.nominal.any() and ok[self.nominal].all():
            nominal = float(col[self.nominal][0])
        return col[ok], nominal


def _attr(f, name):
    v = f.attrs.get(name)
    return v.decode() if isinstance(v, bytes) else str(v)


class History:
    """One run's time histories: from a history file, or a results file and a group path. Each
    series is read when first used (t, x[i], x_ref[i], x_m, f_m, y_gc, signals[name]), so a
    figure reads only the series it draws."""

    def __init__(self, path, group=None):
        self.path, self.group = path, group or "/"
        with h5py.File(path, "r") as f:
            g = f[self.group]
            names = list(g["controller"].keys()) if "controller" in g else []
            if group:  # histories/<controller>/<case>/<motion>/sample_<i>
                parts = group.strip("/").split("/")[-4:]
                self.title = "%s, %s, %s, sample %s" % (parts[0], parts[1].replace("case", "case "), parts[2],
                                                         parts[3].replace("sample_", ""))
            else:
                self.title = "%s, case %s, %s" % (_attr(f, "controller"), _attr(f, "case"), _attr(f, "motion"))
        self.signals = _Series(self, names, prefix="controller/")
        self._series = _Series(self, ["t", "x_m", "f_m", "y_gc"] + ["x%d" % i for i in (1, 2, 3)] +
                               ["x%d_ref" % i for i in (1, 2, 3)])

    def read(self, name):
        """The series `name` (a dataset path inside the run's group) as a NumPy array."""
        with h5py.File(self.path, "r") as f:
            return f[self.group][name][()]

    t = property(lambda self: self._series["t"])
    x_m = property(lambda self: self._series["x_m"])
    f_m = property(lambda self: self._series["f_m"])
    y_gc = property(lambda self: self._series["y_gc"])
    x = property(lambda self: [self._series["x%d" % i] for i in (1, 2, 3)])
    x_ref = property(lambda self: [self._series["x%d_ref" % i] for i in (1, 2, 3)])


class _Series(Mapping):
    """name -> array, each read from the history on first access and kept."""

    def __init__(self, history, names, prefix=""):
        self._history, self._prefix, self._names = history, prefix, list(names)
        self._read = {}

    def __getitem__(self, name):
        if name not in self._names:
            raise KeyError(name)
        if name not in self._read:
            self._read[name] = self._history.read(self._prefix + name)
        return self._read[name]

    def __contains__(self, name):
        return name in self._names

    def __iter__(self):
        return iter(self._names)

    def __len__(self):
        return len(self._names)
