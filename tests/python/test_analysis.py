#!/usr/bin/python3
"""Tests of the analysis scripts on a small results file made here with rths: every figure is
written, and its artists hold the data of the file (not only a file on disk).

    RTHS_EXECUTABLE=build/rths /usr/bin/python3 tests/python/test_analysis.py
"""

import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYSIS = os.path.join(HERE, "..", "..", "analysis")
sys.path.insert(0, ANALYSIS)

import plot_convergence  # noqa: E402
import plot_delay_tolerance  # noqa: E402
import plot_distributions  # noqa: E402
import plot_history  # noqa: E402
import plot_parameters  # noqa: E402
import plot_reliability  # noqa: E402
import plot_tune  # noqa: E402
from rths_io import History, Results  # noqa: E402

RTHS = os.environ.get("RTHS_EXECUTABLE", os.path.join(HERE, "..", "..", "build", "rths"))
DATA = os.path.join(HERE, "..", "..", "data", "benchmark", "el_centro_1940.csv")


def setUpModule():
    global TMP, RESULTS, HISTORY
    TMP = tempfile.TemporaryDirectory()
    rows = [line for line in open(DATA).read().splitlines()[1:] if float(line.split(",")[0]) <= 8.0]
    with open(os.path.join(TMP.name, "quake.csv"), "w") as f:
        f.write("time_s,accel\n" + "\n".join(rows) + "\n")
    with open(os.path.join(TMP.name, "study.toml"), "w") as f:
        f.write('name = "analysis-test"\nseed = 5\nsamples = 7\ncases = [1, 2]\nmotions = ["quake.csv"]\n'
                'output = "%s"\n[controllers.PI-P]\ntype = "pi-p"\n[controllers.SMC]\ntype = "smc"\n'
                '[histories]\nkeep = "nominal"\n' % os.path.join(TMP.name, "r.h5"))
    subprocess.run([RTHS, "run", os.path.join(TMP.name, "study.toml"), "--progress", "none"], check=True)
    RESULTS = os.path.join(TMP.name, "r.h5")
    HISTORY = os.path.join(TMP.name, "h.h5")
    subprocess.run([RTHS, "simulate", "--controller", "smc", "--case", "2", "--motion",
                    os.path.join(TMP.name, "quake.csv"), "--history", HISTORY], check=True, stdout=subprocess.DEVNULL)


def tearDownModule():
    TMP.cleanup()


def lines_by_gid(fig):
    return {l.get_gid(): l for ax in fig.axes for l in ax.get_lines() if l.get_gid()}


class Distributions(unittest.TestCase):
    def test_box_plot_medians_and_nominal_marks(self):
        r = Results(RESULTS)
        fig = plot_distributions.box_figure(r, "J4")
        with h5py.File(RESULTS) as f:
            j = f["runs/SMC/case2/quake/J"][:, 3]
        nominal = lines_by_gid(fig)["nominal:SMC:quake"]
        self.assertAlmostEqual(nominal.get_ydata()[1], j[0])  # second group = case 2
        # Medians: boxplot draws one median line per box; find SMC's for case 2 by value.
        medians = [l.get_ydata()[0] for l in fig.axes[0].get_lines() if len(l.get_ydata()) == 2
                   and l.get_ydata()[0] == l.get_ydata()[1]]
        self.assertTrue(any(abs(m - np.median(j)) < 1e-12 for m in medians))

    def test_ecdf_lines_hold_the_sorted_values(self):
        r = Results(RESULTS)
        fig = plot_distributions.ecdf_figure(r, "J2")
        line = lines_by_gid(fig)["ecdf:PI-P:1:quake"]
        with h5py.File(RESULTS) as f:
            j2 = f["runs/PI-P/case1/quake/J"][:, 1]
        np.testing.assert_array_equal(line.get_xdata(), np.sort(j2))
        np.testing.assert_allclose(line.get_ydata(), np.arange(1, 9) / 8)
        self.assertEqual(lines_by_gid(fig)["nominal:PI-P:1:quake"].get_xdata()[0], j2[0])  # sample 0 is nominal

    def test_main_writes_png_and_pdf(self):
        out = os.path.join(TMP.name, "dist")
        self.assertEqual(plot_distributions.main([RESULTS, "--out", out, "--criteria", "J1,J9"]), 0)
        for name in ("box_J1.png", "box_J9.pdf", "ecdf_J1.png", "ecdf_J9.pdf"):
            self.assertGreater(os.path.getsize(os.path.join(out, name)), 1000, name)


class Parameters(unittest.TestCase):
    def test_scatter_points_are_the_samples(self):
        r = Results(RESULTS)
        fig = plot_parameters.scatter_figure(r, "J4")
        coll = [c for ax in fig.axes for c in ax.collections if c.get_gid() == "scatter:SMC:1:quake:ke"]
        self.assertEqual(len(coll), 1)
        with h5py.File(RESULTS) as f:
            ke = f["samples/ke"][1:]
            j = f["runs/SMC/case1/quake/J"][1:, 3]
        np.testing.assert_allclose(coll[0].get_offsets(), np.column_stack([ke, j]))
        nominal = lines_by_gid(fig)["nominal:SMC:1:quake:ke"]
        self.assertEqual(nominal.get_xdata()[0], 1.19e6)

    def test_main_writes_files(self):
        out = os.path.join(TMP.name, "par")
        self.assertEqual(plot_parameters.main([RESULTS, "--out", out, "--criteria", "J2"]), 0)
        self.assertTrue(os.path.exists(os.path.join(out, "parameters_J2.pdf")))


class Histories(unittest.TestCase):
    def assert_envelope_of(self, line, t, y):
        """The line is drawn through samples of (t, y) (envelope): the points are the data's own,
        in time order, with the first, last, largest and smallest sample among them."""
        xs, ys = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
        self.assertLessEqual(len(xs), 2 * plot_history.ENVELOPE_BINS + 2)
        at = np.searchsorted(t, xs)
        np.testing.assert_array_equal(t[at], xs)
        np.testing.assert_allclose(ys, y[at])
        self.assertTrue(np.all(np.diff(xs) > 0))
        for i in (0, len(y) - 1, int(np.argmax(y)), int(np.argmin(y))):
            self.assertIn(t[i], xs)

    def test_envelope_keeps_each_bins_extremes(self):
        rng = np.random.default_rng(3)
        t = np.arange(10007) * 0.5
        y = rng.standard_normal(10007)
        xs, ys = plot_history.envelope(t, y, bins=100)
        width = -(-10007 // 100)
        for b in range(0, 10007, width):
            chunk = slice(b, min(b + width, 10007))
            self.assertIn(t[chunk][np.argmax(y[chunk])], xs)
            self.assertIn(t[chunk][np.argmin(y[chunk])], xs)
        self.assertLessEqual(len(xs), 2 * 100 + 2)
        short_t, short_y = plot_history.envelope(t[:150], y[:150], bins=100)
        np.testing.assert_array_equal(short_y, y[:150])  # short series are drawn as they are

    def test_history_file_figures(self):
        h = History(HISTORY)
        figs = plot_history.figures(h)
        self.assertEqual(set(figs), {"floors", "tracking", "smc"})
        with h5py.File(HISTORY) as f:
            t = f["t"][()]
            self.assertGreater(len(t), 2 * plot_history.ENVELOPE_BINS + 2)  # the envelope is exercised
            self.assert_envelope_of(lines_by_gid(figs["floors"])["reference:2"], t, 1e3 * f["x2_ref"][()])
            self.assert_envelope_of(lines_by_gid(figs["floors"])["rths:3"], t, 1e3 * f["x3"][()])
            self.assert_envelope_of(lines_by_gid(figs["tracking"])["measured"], t, 1e3 * f["x_m"][()])
            self.assert_envelope_of(lines_by_gid(figs["tracking"])["error"], t, 1e3 * (f["x_m"][()] - f["x1"][()]))
            t0, t1 = plot_history.strongest_window(h)
            sel = (t >= t0) & (t <= t1)
            smc = lines_by_gid(figs["smc"])
            self.assert_envelope_of(smc["E"], t[sel], f["controller/e"][()][sel])
            self.assert_envelope_of(smc["-phi"], t[sel], -f["controller/phi"][()][sel])
            self.assert_envelope_of(smc["u"], t[sel], f["controller/u"][()][sel])
            self.assert_envelope_of(smc["y_gc"], t[sel], 1e3 * f["y_gc"][()][sel])

    def test_a_history_reads_only_the_series_it_is_asked_for(self):
        h = History(HISTORY)
        self.assertIn("u", h.signals)
        self.assertEqual(h._series._read, {})  # nothing read yet
        with h5py.File(HISTORY) as f:
            np.testing.assert_array_equal(h.x_m, f["x_m"][()])
            np.testing.assert_array_equal(h.signals["phi"], f["controller/phi"][()])
        self.assertEqual(set(h._series._read), {"x_m"})
        self.assertEqual(set(h.signals._read), {"phi"})

    def test_kept_histories_of_a_results_file(self):
        out = os.path.join(TMP.name, "hist")
        self.assertEqual(plot_history.main([RESULTS, "--all", "--out", out, "--formats", "png"]), 0)
        names = sorted(os.listdir(out))
        self.assertIn("PI-P_case1_quake_sample_0_floors.png", names)
        self.assertIn("SMC_case2_quake_sample_0_smc.png", names)
        self.assertNotIn("PI-P_case1_quake_sample_0_smc.png", names)  # PI-P logs no u, E, Phi


class CommandLine(unittest.TestCase):
    def test_every_script_has_help(self):
        for script in ("plot_distributions.py", "plot_parameters.py", "plot_history.py", "plot_reliability.py"):
            p = subprocess.run([sys.executable, os.path.join(ANALYSIS, script), "--help"], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, script)
            self.assertIn("--out", p.stdout)

    def test_report_figures_draws_the_same_files_with_any_number_of_workers(self):
        import report_figures
        names = {}
        for jobs in (1, 3):
            out = os.path.join(TMP.name, "figures-%d" % jobs)
            self.assertEqual(report_figures.main([RESULTS, "--out", out, "--jobs", str(jobs), "--histories",
                                                  "--formats", "png"]), 0)
            names[jobs] = sorted(os.listdir(out))
        self.assertEqual(names[1], names[3])
        r = Results(RESULTS)
        self.assertEqual(len(names[1]), 2 * 9 + 9 + sum(3 if "SMC" in h else 2 for h in r.histories))
        self.assertIn("PI-P_case2_quake_sample_0_tracking.png", names[1])
        self.assertIn("parameters_J9.png", names[1])

    def test_report_figures_names_the_figure_that_failed(self):
        import shutil
        broken = os.path.join(TMP.name, "broken.h5")
        shutil.copy(RESULTS, broken)
        with h5py.File(broken, "a") as f:
            del f["histories/SMC/case2/quake/sample_0/x_m"]
        p = subprocess.run([sys.executable, os.path.join(ANALYSIS, "report_figures.py"), broken, "--out",
                            os.path.join(TMP.name, "broken-figures"), "--jobs", "2", "--histories", "--formats", "png"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("history histories/SMC/case2/quake/sample_0", p.stderr)
        self.assertIn("KeyError", p.stderr)
        self.assertTrue(os.path.exists(os.path.join(TMP.name, "broken-figures", "box_J4.png")))  # the rest drawn

    def test_rths_report_writes_tables_and_figures(self):
        out = os.path.join(TMP.name, "report")
        subprocess.run([RTHS, "report", RESULTS, "--out", out, "--bootstrap", "50"], check=True,
                       env=dict(os.environ, RTHS_PYTHON=sys.executable))
        for name in ("summary.md", "summary.tex", "sensitivity.md", "sensitivity.tex", "README.md", "convergence.csv",
                     "figures/box_J2.png", "figures/parameters_J4.pdf", "figures/SMC_case1_quake_sample_0_smc.pdf",
                     "figures/convergence_J4.png", "figures/convergence_J2.pdf"):
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)
        self.assertIn("\\toprule", open(os.path.join(out, "summary.tex")).read())


class ReliabilityFigures(unittest.TestCase):
    """rths reliability's file: P_f with its uncertainty, the subset levels, the report."""

    @classmethod
    def setUpClass(cls):
        with open(os.path.join(TMP.name, "rel.toml"), "w") as f:
            f.write('name = "rel-test"\nseed = 5\nsamples = 0\ncases = [1]\nmotions = ["%s"]\noutput = "%s"\n'
                    '[controllers.PI-P]\ntype = "pi-p"\n[reliability]\nfailure = ["not-ok", "J4 > 24"]\n'
                    'samples_per_level = 100\nmax_levels = 3\nseed = 3\n'
                    % (os.path.join(TMP.name, "quake.csv"), os.path.join(TMP.name, "rel.h5")))
        cls.path = os.path.join(TMP.name, "rel.reliability.h5")
        subprocess.run([RTHS, "reliability", os.path.join(TMP.name, "rel.toml"), "--progress", "none", "--output",
                        cls.path], check=True, stdout=subprocess.DEVNULL)

    def test_probability_and_levels_hold_the_file(self):
        r = plot_reliability.Reliability(self.path)
        fig = plot_reliability.probability_figure(r)
        with h5py.File(self.path, "r") as f:
            p = f["estimates/failure_probability"][0]
            levels = len(f["levels/estimate_0/threshold"][()])
            u0 = f["levels/estimate_0/u_0"][()]
        self.assertGreater(p, 0)  # J4 > 24 % fails on about 2 % of of the benchmark's plants here
        line = lines_by_gid(fig)["estimate:PI-P"]
        self.assertEqual(list(line.get_ydata()), [p])
        fig = plot_reliability.levels_figure(r, 0)
        lines = lines_by_gid(fig)
        self.assertEqual(len([g for g in lines if g.startswith("level:")]), levels)
        self.assertEqual(len(lines["level:0"].get_xdata()), len(u0))

    def test_rths_report_of_a_reliability_file(self):
        out = os.path.join(TMP.name, "rel-report")
        subprocess.run([RTHS, "report", self.path, "--out", out], check=True,
                       env=dict(os.environ, RTHS_PYTHON=sys.executable), stderr=subprocess.DEVNULL)
        for name in ("reliability.md", "reliability.tex", "README.md", "figures/reliability_probability.png",
                     "figures/reliability_levels_0.pdf"):
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)


class CaseNames(unittest.TestCase):
    """The results file's case groups: one rule in C++ (case_group_name) and in rths_io."""

    def test_rule(self):
        from rths_io import case_group
        self.assertEqual(case_group("1"), "case1")
        self.assertEqual(case_group("10"), "case10")
        self.assertEqual(case_group("stiff-frame"), "stiff-frame")

    def test_a_case_file_named_with_digits_reads_and_reports(self):
        d = os.path.join(TMP.name, "digits")
        os.makedirs(d, exist_ok=True)
        import json
        cases = json.load(open(os.path.join(os.path.dirname(DATA), "cases.json")))
        with open(os.path.join(d, "10.json"), "w") as f:
            json.dump(cases["case2"], f)
        with open(os.path.join(d, "study.toml"), "w") as f:
            f.write('name = "digits"\nsamples = 2\ncases = [1, "10.json"]\nmotions = ["%s"]\noutput = "%s"\n'
                    '[controllers.PI-P]\ntype = "pi-p"\n' % (os.path.join(TMP.name, "quake.csv"),
                                                           os.path.join(d, "r.h5")))
        subprocess.run([RTHS, "run", os.path.join(d, "study.toml"), "--progress", "none"], check=True)
        with h5py.File(os.path.join(d, "r.h5"), "r") as f:
            self.assertIn("case10", f["runs/PI-P"])
        r = Results(os.path.join(d, "r.h5"))
        self.assertEqual(len(r.values("PI-P", "10", "quake", "J4")[0]), 3)
        out = os.path.join(d, "report")
        p = subprocess.run([RTHS, "report", os.path.join(d, "r.h5"), "--out", out, "--bootstrap", "20"],
                           capture_output=True, text=True, env=dict(os.environ, RTHS_PYTHON=sys.executable))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "figures", "box_J4.png")))

    def test_a_failing_figure_script_is_reported_with_its_own_error(self):
        fake = os.path.join(TMP.name, "fake_python")
        with open(fake, "w") as f:
            f.write("#!/bin/sh\necho 'Traceback (most recent call last):' >&2\n"
                    "echo 'ValueError: the figure went wrong' >&2\nexit 1\n")
        os.chmod(fake, 0o755)
        p = subprocess.run([RTHS, "report", RESULTS, "--out", os.path.join(TMP.name, "bad-report")],
                           capture_output=True, text=True, env=dict(os.environ, RTHS_PYTHON=fake))
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("ValueError: the figure went wrong", p.stderr)
        self.assertNotIn("apt-get", p.stderr)  # not blamed on missing packages
        with open(fake, "w") as f:
            f.write("#!/bin/sh\necho \"ModuleNotFoundError: No module named 'h5py'\" >&2\nexit 1\n")
        p = subprocess.run([RTHS, "report", RESULTS, "--out", os.path.join(TMP.name, "bad-report")],
                           capture_output=True, text=True, env=dict(os.environ, RTHS_PYTHON=fake))
        self.assertIn("No module named 'h5py'", p.stderr)
        self.assertIn("apt-get install python3-h5py", p.stderr)


def overlapping_labels(fig):
    """Pairs of tick labels (x or y, per axes) whose drawn extents overlap."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pairs = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for labels in (ax.get_xticklabels(), ax.get_yticklabels()):
            boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in labels
                     if t.get_visible() and t.get_text()]
            for i in range(len(boxes)):
                for j in range(i + 1, len(boxes)):
                    if boxes[i][1].overlaps(boxes[j][1]):
                        pairs.append((boxes[i][0], boxes[j][0]))
    return pairs


class SevenControllers(unittest.TestCase):
    """Seven controller entries with long labels: every figure's legend fits inside the figure,
    below its panels (four controllers already cut the box plot's legend at both edges)."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        study = os.path.join(cls.dir.name, "seven.toml")
        cls.results = os.path.join(cls.dir.name, "seven.h5")
        entries = "".join('[controllers.PI-P-with-kp-%d]\ntype = "pi-p"\nkp = %g\n' % (k, k / 10.0)
                          for k in (15, 20, 25, 30, 35, 40, 45))
        with open(study, "w") as f:
            f.write('name = "seven"\nseed = 3\nsamples = 3\ncases = [1, 3]\nmotions = ["%s"]\noutput = "%s"\n%s'
                    % (os.path.join(TMP.name, "quake.csv"), cls.results, entries))
        subprocess.run([RTHS, "run", study, "--progress", "none"], check=True, stderr=subprocess.DEVNULL)
        cls.r = Results(cls.results)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def assert_legend_fits(self, fig, names_controllers=True):
        self.assertEqual(len(fig.legends), 1)
        fig.canvas.draw()
        box = fig.legends[0].get_window_extent()
        self.assertGreaterEqual(box.x0, 0.0)
        self.assertLessEqual(box.x1, fig.bbox.width)
        lowest = min(ax.get_tightbbox(fig.canvas.get_renderer()).y0 for ax in fig.axes if ax.get_visible())
        self.assertLessEqual(box.y1, lowest + 1.0)  # below the panels, their tick labels included
        if names_controllers:
            texts = [t.get_text() for t in fig.legends[0].get_texts()]
            self.assertEqual(sum(any(c + " " in t for t in texts) for c in self.r.controllers), 7)

    def test_every_legend_fits_the_figure(self):
        self.assertEqual(len(self.r.controllers), 7)
        self.assert_legend_fits(plot_distributions.box_figure(self.r, "J4"))
        self.assert_legend_fits(plot_parameters.scatter_figure(self.r, "J4"), names_controllers=False)


class AtScale(unittest.TestCase):
    """A 4 cases x 4 motions study with runs that reach the force limit or diverge: the report's
    figures stay readable (no overlapping tick labels) and mark the runs that were not ok."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        study = os.path.join(cls.dir.name, "grid.toml")
        cls.results = os.path.join(cls.dir.name, "grid.h5")
        with open(study, "w") as f:
            f.write('name = "grid"\nseed = 3\nsamples = 9\ncases = [1, 2, 3, 4]\n'
                    'motions = ["el-centro", "kobe", "morgan-hill", "chirp"]\noutput = "%s"\n'
                    '[controllers.PI-P]\ntype = "pi-p"\n[controllers.soft]\ntype = "pi-p"\nkp = 1.2\n' % cls.results)
        subprocess.run([RTHS, "run", study, "--progress", "none"], check=True, stderr=subprocess.DEVNULL)
        cls.r = Results(cls.results)
        cls.not_ok = {}
        for key, run in cls.r.runs.items():
            cls.not_ok[key] = (int(np.count_nonzero(run["status"] == 1)), int(np.count_nonzero(run["status"] >= 2)))
        assert sum(a + b for a, b in cls.not_ok.values()) > 0, "the study should have runs that are not ok"

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def marked(self, fig, kind, controller, motion):
        """Number of points in the figure's `kind` markers for a controller and motion."""
        return sum(len(l.get_xdata()) for ax in fig.axes for l in ax.get_lines()
                   if (l.get_gid() or "").startswith("%s:%s:" % (kind, controller)) and (l.get_gid() or "").split(":")[-1] == motion
                   or l.get_gid() == "%s:%s:%s" % (kind, controller, motion))

    def test_box_plots_facet_by_motion_and_mark_runs_not_ok(self):
        for criterion in ("J4", "J1"):
            fig = plot_distributions.box_figure(self.r, criterion)
            self.assertEqual(len([ax for ax in fig.axes if ax.get_visible()]), 4)
            self.assertEqual(overlapping_labels(fig), [])
            for c in self.r.controllers:
                for m in self.r.motions:
                    limit = sum(self.not_ok[(c, k, m)][0] for k in self.r.cases)
                    stopped = sum(self.not_ok[(c, k, m)][1] for k in self.r.cases)
                    self.assertEqual(len(lines_by_gid(fig)["force-limit:%s:%s" % (c, m)].get_xdata()), limit)
                    self.assertEqual(len(lines_by_gid(fig)["stopped:%s:%s" % (c, m)].get_xdata()), stopped)
            legend = " ".join(t.get_text() for t in fig.legends[0].get_texts())
            total_limit = sum(a for a, _ in self.not_ok.values())
            total_stopped = sum(b for _, b in self.not_ok.values())
            if total_limit:
                self.assertIn("force limit reached: %d runs" % total_limit, legend)
            if total_stopped:
                self.assertIn("diverged or error (no J): %d runs" % total_stopped, legend)
            style_close(fig)

    def test_ecdf_lines_hold_the_ok_runs_only(self):
        """The rule of every table: J over the runs that finished ok; force-limit runs, which have
        J values, are not in the CDF."""
        fig = plot_distributions.ecdf_figure(self.r, "J4")
        lines = lines_by_gid(fig)
        checked_limit = False
        for (c, k, m), run in self.r.runs.items():
            ok = np.sort(run["J"][(run["status"] == 0) & np.isfinite(run["J"][:, 3]), 3])
            np.testing.assert_array_equal(lines["ecdf:%s:%s:%s" % (c, k, m)].get_xdata(), ok)
            checked_limit = checked_limit or self.not_ok[(c, k, m)][0] > 0
        self.assertTrue(checked_limit, "some combination should have force-limit runs")
        style_close(fig)

    def test_a_panel_spanning_decades_gets_a_log_axis(self):
        fig = plot_distributions.box_figure(self.r, "J4")
        for ax, m in zip(fig.axes, self.r.motions):
            values = np.concatenate([np.concatenate([s["ok"], s["force_limit"]]) for s in
                                     (self.r.split_by_status(c, k, m, "J4") for c in self.r.controllers for k in self.r.cases)])
            wide = len(values) and values.min() > 0 and np.log10(values.max() / values.min()) > 1
            self.assertEqual(ax.get_yscale(), "log" if wide else "linear", m)
        style_close(fig)

    def test_parameter_figures_one_per_motion_with_runs_not_ok_marked(self):
        figs = plot_parameters.figures(self.r, "J4")
        self.assertEqual(set(figs), {"parameters_J4_" + m for m in self.r.motions})
        for m in self.r.motions:
            fig = figs["parameters_J4_" + m]
            self.assertEqual(overlapping_labels(fig), [])
            for c in self.r.controllers:
                for k in self.r.cases:
                    g = lines_by_gid(fig)
                    self.assertEqual(len(g["force-limit:%s:%s:%s:ke" % (c, k, m)].get_xdata()), self.not_ok[(c, k, m)][0])
                    self.assertEqual(len(g["stopped:%s:%s:%s:ke" % (c, k, m)].get_xdata()), self.not_ok[(c, k, m)][1])
                    ok = [col for ax in fig.axes for col in ax.collections if col.get_gid() == "scatter:%s:%s:%s:ke" % (c, k, m)]
                    status = self.r.runs[(c, k, m)]["status"]
                    self.assertEqual(len(ok[0].get_offsets()), int(np.count_nonzero((status == 0) & ~self.r.nominal)))
            style_close(fig)

    def test_convergence_table_and_figure(self):
        csv_path = os.path.join(self.dir.name, "convergence.csv")
        with open(csv_path, "w") as f:
            subprocess.run([RTHS, "summary", self.results, "--convergence", "J4", "--format", "csv"], check=True,
                           stdout=f, stderr=subprocess.DEVNULL)
        # rths summary writes the statistics table first, then the convergence table.
        text = open(csv_path).read()
        with open(csv_path, "w") as f:
            f.write(text[text.index("# Convergence"):])
        table = plot_convergence.read_table(csv_path)
        n, mean, half = table[("PI-P", "1", "kobe", "J4")]
        np.testing.assert_array_equal(n, [8, 9])  # 9 random samples (the nominal one is left out): n = 8, then all
        self.assertTrue(np.all(half > 0))
        fig = plot_convergence.convergence_figure(table, "J4")
        self.assertEqual(len([ax for ax in fig.axes if ax.get_visible()]), 4)
        self.assertEqual(overlapping_labels(fig), [])
        style_close(fig)


def style_close(fig):
    import matplotlib.pyplot as plt

    plt.close(fig)


class Tuning(unittest.TestCase):
    """rths tune on a tiny study (without the validation's P_f, which no figure draws), then its figures
    and `rths report TUNE.h5`."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        study = os.path.join(cls.dir.name, "tune.toml")
        with open(study, "w") as f:
            f.write('name = "tune-test"\nseed = 5\nsamples = 3\ncases = [1]\nmotions = ["%s"]\n'
                    'output = "%s"\n[controllers.PI-P]\ntype = "pi-p"\n[controllers.SMC]\ntype = "smc"\n'
                    '[tune]\ncontroller = "PI-P"\nobjective = "p95(J4)"\nbudget = 16\nvalidation_samples = 4\nvalidation_reliability = false\n'
                    '[tune.parameters.kp]\nlower = 1.0\nupper = 6.0\n[tune.parameters.ki]\nlower = 20.0\n'
                    'upper = 500.0\nlog = true\n' % (os.path.join(TMP.name, "quake.csv"), os.path.join(cls.dir.name, "r.h5")))
        cls.tuning = os.path.join(cls.dir.name, "t.tune.h5")
        subprocess.run([RTHS, "tune", study, "--progress", "none", "--output", cls.tuning], check=True,
                       stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_objective_figure_marks_infeasible_sets_and_the_running_best(self):
        t = plot_tune.Tuning(self.tuning)
        lines = lines_by_gid(plot_tune.objective_figure(t))
        with h5py.File(self.tuning) as f:
            objective = f["evaluations/objective"][()]
            feasible = f["evaluations/feasible"][()].astype(bool)
            best = int(f.attrs["best_evaluation"])
        self.assertEqual(len(objective), 16)
        shown = sum(len(lines[g].get_xdata()) for g in ("feasible:global", "feasible:local") if g in lines)
        self.assertEqual(shown, feasible.sum())
        if (~feasible).any():
            self.assertEqual(len(lines["infeasible"].get_xdata()), (~feasible).sum())
        self.assertAlmostEqual(lines["running-best"].get_ydata()[-1], objective[best])

    def test_parameter_plane_shows_best_and_original(self):
        t = plot_tune.Tuning(self.tuning)
        lines = lines_by_gid(plot_tune.plane_figure(t))
        with h5py.File(self.tuning) as f:
            best = f["best/parameters"][()]
            original = f["parameters/original"][()]
        self.assertAlmostEqual(lines["best"].get_xdata()[0], best[0])
        self.assertAlmostEqual(lines["best"].get_ydata()[0], best[1])
        self.assertEqual(list(lines["original"].get_xdata()), [original[0]])

    def test_rths_report_of_a_tuning_file(self):
        out = os.path.join(self.dir.name, "report")
        subprocess.run([RTHS, "report", self.tuning, "--out", out], check=True, stderr=subprocess.DEVNULL)
        for name in ("tune.md", "tune.tex", "tune.csv", "README.md", "figures/tune_objective.png",
                     "figures/tune_parameters.pdf"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)
        self.assertIn("Validation on 4 fresh plants", open(os.path.join(out, "tune.md")).read())


class DelayTolerance(unittest.TestCase):
    """plot_delay_tolerance.py: per controller, per case, the ECDFs of the runs' simulated
    delay_tolerance_ms and linearised delay_margin_ms hold exactly the file's values."""

    def test_ecdfs_hold_the_tolerances_and_margins(self):
        with tempfile.TemporaryDirectory() as d:
            study, results = os.path.join(d, "tol.toml"), os.path.join(d, "tol.h5")
            with open(study, "w") as f:
                f.write('name = "tol"\nseed = 5\nsamples = 3\ncases = [1, 3]\nmotions = ["el-centro"]\noutput = "%s"\n'
                        '[controllers.PI-P]\ntype = "pi-p"\n[controllers.SMC]\ntype = "smc"\n'
                        '[stability]\ndelay_tolerance = true\n' % results)
            subprocess.run([RTHS, "run", study, "--progress", "none"], check=True, stderr=subprocess.DEVNULL)
            r = Results(results)
            self.assertTrue(plot_delay_tolerance.has_tolerance(r))
            figs = plot_delay_tolerance.figures(r)
            self.assertEqual(sorted(figs), ["delay_tolerance_0", "delay_tolerance_1"])
            for ci, c in enumerate(r.controllers):
                axes = [ax for ax in figs["delay_tolerance_%d" % ci].axes if ax.get_visible()]
                self.assertEqual(len(axes), 2)
                for ax, k in zip(axes, r.cases):
                    with h5py.File(results, "r") as f:
                        g = f["runs/%s/case%s/el-centro" % (c, k)]
                        tol, margin = np.sort(g["delay_tolerance_ms"][()]), np.sort(g["delay_margin_ms"][()])
                    lines = ax.get_lines()
                    np.testing.assert_array_equal(np.asarray(lines[0].get_xdata()), tol)
                    np.testing.assert_array_equal(np.asarray(lines[1].get_xdata()), margin)
            self.assertEqual(plot_delay_tolerance.main([results, "--out", os.path.join(d, "fig"), "--formats", "png"]), 0)
            self.assertTrue(os.path.exists(os.path.join(d, "fig", "delay_tolerance_1.png")))


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=1).result
    failed = len(result.failures) + len(result.errors)
    print("%d passed, %d failed" % (result.testsRun - failed, failed))
    sys.exit(1 if failed else 0)
