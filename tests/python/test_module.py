"""The Python module rths (pytest): the same bits as the command line for the same runs, the
checks and messages of bad arguments, the GIL released during engine calls, and Ctrl-C (SIGINT
sent at a held point of progress, never after a sleep) leaving a study resumable.

Run by ctest with PYTHONPATH=build/python and RTHS_EXECUTABLE=build/rths.
"""

import json
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import textwrap
import threading
import time

import h5py
import numpy as np
import pandas as pd
import pytest

import rths

RTHS = os.environ.get("RTHS_EXECUTABLE", "rths")


def bits(x):
    return struct.pack("<d", float(x))


def cli_simulate(*args):
    out = subprocess.run([RTHS, "simulate", "--format", "json", *args], check=False, capture_output=True, text=True)
    return json.loads(out.stdout)


def wait_for(path, process, what):
    """Waits on progress: until `path` exists (the process reached its held point) or it ended."""
    while not os.path.exists(path):
        if process.poll() is not None:
            raise AssertionError("%s ended (%s) before %s:\n%s" % (process.args, process.returncode, what,
                                                                     process.stderr.read()))
        time.sleep(0.02)


@pytest.fixture(scope="module")
def quake(tmp_path_factory):
    """The first 8 s of El Centro: runs of a few milliseconds."""
    d = tmp_path_factory.mktemp("quake")
    data = os.path.join(os.path.dirname(RTHS), "..", "data", "benchmark", "el_centro_1940.csv")
    if not os.path.exists(data):
        data = os.path.join(os.path.dirname(__file__), "..", "..", "data", "benchmark", "el_centro_1940.csv")
    lines = open(data).read().splitlines()
    path = d / "quake8.csv"
    path.write_text("\n".join([lines[0]] + [l for l in lines[1:] if float(l.split(",")[0]) <= 8.0]) + "\n")
    return str(path)


def test_simulate_gives_the_command_lines_bits():
    r = rths.simulate(controller="smc", case=2, motion="kobe", plant={"a3": 2.1}, params={"lambda": 150}, seed=3)
    cli = cli_simulate("--controller", "smc", "--case", "2", "--motion", "kobe", "--a3", "2.1", "--param",
                       "lambda=150", "--seed", "3")
    assert r.status == cli["status"] == "ok"
    for j in range(1, 10):
        assert bits(r.criteria["J%d" % j]) == bits(cli["J%d" % j]), "J%d" % j
    assert r.plant["a3"] == 2.1 and r.plant["ke"] == cli["ke"]
    assert r.history is None
    assert "smc" in repr(r)


def test_history_views_the_engines_buffers_and_outlives_the_result(quake):
    r = rths.simulate(controller="pi-p", motion=quake, history=True)
    h = r.history
    assert set(["t_s", "x1_m", "x_m_m", "f_m_N", "y_gc_m"]) <= set(h)
    assert h["t_s"].shape == (r.ticks,)
    assert not h["x_m_m"].flags.writeable and not h["x_m_m"].flags.owndata  # a view, not a copy
    x = h["x_m_m"]
    expected = x.copy()
    del r, h
    again = rths.simulate(controller="pi-p", motion=quake, history=True)
    np.testing.assert_array_equal(x, expected)  # still valid: the array holds the result
    np.testing.assert_array_equal(again.history["x_m_m"], expected)
    # Histories do not change the run: the same criteria as without.
    plain = rths.simulate(controller="pi-p", motion=quake)
    assert [bits(v) for v in plain.criteria.values()] == [bits(v) for v in again.criteria.values()]


def test_evaluate_rows_equal_simulate_bit_for_bit_for_any_thread_count(quake):
    rng = np.random.default_rng(7)
    X = np.column_stack([rng.normal(3.3, 1.3, 21), rng.normal(1.19e6, 5e4, 21)])
    X[5, 1] = -1.0e6  # ke must be > 0: an error row, not an exception
    outputs = ["J2", "J4", "force_margin", "status"]
    Y2 = rths.evaluate(X, ["a3", "ke"], controller={"type": "smc", "lambda": 120}, case=3, motion=quake,
                       outputs=outputs, threads=2)
    Y1 = rths.evaluate(X, ["a3", "ke"], controller="smc", params={"lambda": 120}, case=3, motion=quake,
                       outputs=outputs, threads=1)
    assert Y2.shape == (21, 4) and Y2.dtype == np.float64
    assert Y2.tobytes() == Y1.tobytes()
    for i in (0, 7, 20):
        r = rths.simulate(controller="smc", params={"lambda": 120}, case=3, motion=quake,
                          plant={"a3": X[i, 0], "ke": X[i, 1]})
        assert [bits(Y2[i, 0]), bits(Y2[i, 1]), bits(Y2[i, 2])] == \
               [bits(r.criteria["J2"]), bits(r.criteria["J4"]), bits(r.force_margin)]
        assert Y2[i, 3] == 0.0
    assert Y2[5, 3] == 3.0 and math.isnan(Y2[5, 1])
    # Integer arrays are numbers too.
    Yi = rths.evaluate(np.array([[1, 2]]), ["a3", "ke"], controller="pi-p", motion=quake, outputs=["status"])
    assert Yi.shape == (1, 1)


def test_a_study_file_entry_is_a_controller(tmp_path, quake):
    study = tmp_path / "s.toml"
    study.write_text('name = "s"\nsamples = 1\nmotions = ["%s"]\n[controllers.soft]\ntype = "pi-p"\nkp = 1.5\n' % quake)
    a = rths.simulate(controller={"study": str(study), "label": "soft"}, motion=quake)
    b = rths.simulate(controller="pi-p", params={"kp": 1.5}, motion=quake)
    assert bits(a.criteria["J4"]) == bits(b.criteria["J4"])
    with pytest.raises(rths.InputError, match="has no entry 'hard'; its entries are soft"):
        rths.simulate(controller={"study": str(study), "label": "hard"})


def replace_file(path, write):
    """Writes a new version of `path` as editors and linkers do: a new file renamed over it."""
    tmp = path.with_name(path.name + ".new")
    write(tmp)
    os.replace(tmp, path)


def pi_p_script(kp):
    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "pi_p_controller.py")
    return open(example).read() + "\n\nclass Soft(PiP):\n    def __init__(self):\n        super().__init__(kp=%r)\n" % kp


def state_space_mat(d):
    import scipy.io
    return lambda path: scipy.io.savemat(str(path), {"A": np.zeros((1, 1)), "B": np.zeros((1, 2)),
                                                     "C": np.zeros((1, 1)), "D": np.array([[d, -d]])}, format="5")


def case_json(scale):
    def write(path):
        data = os.path.join(os.path.dirname(__file__), "..", "..", "data", "benchmark", "cases.json")
        case = json.load(open(data))["case1"]
        case["stiffness_N_per_m"] = [[scale * k for k in row] for row in case["stiffness_N_per_m"]]
        path.write_text(json.dumps(case))
    return write


def motion_csv(quake, scale):
    def write(path):
        lines = open(quake).read().splitlines()
        rows = [l.split(",") for l in lines[1:]]
        path.write_text("\n".join([lines[0]] + ["%s,%r" % (t, scale * float(a)) for t, a in rows]) + "\n")
    return write


def blocks_study(mat):
    return ('name = "b"\nsamples = 0\n[controllers.LEAD-PI]\ntype = "blocks"\noutput = "y"\n'
            '[[controllers.LEAD-PI.block]]\nname = "lead"\ntype = "transfer-function"\ndomain = "s"\n'
            'num = [50.83163360273612, 8570.397339444286]\nden = [1.0, 8570.397339444286]\ninput = "x_d"\n'
            '[[controllers.LEAD-PI.block]]\nname = "y"\ntype = "state-space"\nfile = "%s"\n'
            'inputs = ["lead", "x_m"]\n' % mat)


# Each kind of file a run reads, in two versions, and the call that reads it (its path given).
STALE_KINDS = {
    "motion": ("m.csv", lambda q: motion_csv(q, 1.0), lambda q: motion_csv(q, 0.5),
               lambda p, q: rths.simulate("pi-p", motion=str(p))),
    "case": ("c.json", lambda q: case_json(1.0), lambda q: case_json(1.2),
             lambda p, q: rths.simulate("pi-p", case=str(p), motion=q)),
    "study": ("s.toml", lambda q: lambda p: p.write_text('name = "s"\n[controllers.soft]\ntype = "pi-p"\nkp = 1.5\n'),
              lambda q: lambda p: p.write_text('name = "s"\n[controllers.soft]\ntype = "pi-p"\nkp = 2.5\n'),
              lambda p, q: rths.simulate({"study": str(p), "label": "soft"}, motion=q)),
    "python script": ("ctl.py", lambda q: lambda p: p.write_text(pi_p_script(1.5)),
                      lambda q: lambda p: p.write_text(pi_p_script(2.5)),
                      lambda p, q: rths.simulate({"study": str(p.with_suffix(".toml")), "label": "py"}, motion=q)),
    "blocks .mat": ("pi.mat", lambda q: state_space_mat(2.0), lambda q: state_space_mat(3.0),
                    lambda p, q: rths.simulate({"study": str(p.with_suffix(".toml")), "label": "LEAD-PI"}, motion=q)),
    "plug-in": ("ctl.so", lambda q: lambda p: shutil.copyfile(os.environ["RTHS_PLUGIN_FEEDFORWARD"], p),
                lambda q: lambda p: shutil.copyfile(os.environ["RTHS_PLUGIN_BATCHED"], p),
                lambda p, q: rths.simulate({"plugin": str(p)}, motion=q)),
}


@pytest.mark.parametrize("kind", STALE_KINDS)
def test_the_engine_reads_a_file_edited_between_two_calls(tmp_path, quake, kind):
    # A run, the file edited, the same call again in this process: it gives the edited file's
    # result, the one a path never seen before (a new engine) gives.
    name, first, second, call = STALE_KINDS[kind]
    for folder in ("seen", "fresh"):
        (tmp_path / folder).mkdir()
        py = tmp_path / folder / "ctl.toml"  # the study entry of the Python script
        py.write_text('name = "p"\n[controllers.py]\ntype = "python"\nscript = "ctl.py"\nclass = "Soft"\n')
        (tmp_path / folder / "pi.toml").write_text(blocks_study("pi.mat"))
    seen, fresh = tmp_path / "seen" / name, tmp_path / "fresh" / name
    first(quake)(seen)
    before = call(seen, quake).criteria["J4"]
    replace_file(seen, second(quake))
    after = call(seen, quake).criteria["J4"]
    second(quake)(fresh)
    expected = call(fresh, quake).criteria["J4"]
    assert bits(after) == bits(expected), (kind, before, after, expected)
    assert bits(after) != bits(before), (kind, before, after)


def test_a_script_running_a_python_study_entry_exits_cleanly(tmp_path, quake):
    # The cached engine holds the controller written in Python: it must go before the interpreter
    # does (it hung, taking the GIL after the interpreter's end).
    (tmp_path / "ctl.py").write_text(pi_p_script(1.5))
    (tmp_path / "ctl.toml").write_text('name = "p"\n[controllers.py]\ntype = "python"\nscript = "ctl.py"\nclass = "Soft"\n')
    script = "import rths\nr = rths.simulate({'study': 'ctl.toml', 'label': 'py'}, motion=%r)\nprint(r.status)\n" % quake
    out = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok" and out.stderr == ""


@pytest.mark.parametrize("call, message", [
    (lambda: rths.simulate(controller="pid"), "unknown controller type 'pid'"),
    (lambda: rths.simulate(controller="smc", params={"lamda": 2.0}), "unknown parameter 'lamda'"),
    (lambda: rths.simulate(controller="pi-p", params={"kp": "fast"}), "kp"),
    (lambda: rths.simulate(controller="pi-p", plant={"a4": 1.0}), "plant: unknown parameter 'a4'"),
    (lambda: rths.simulate(controller="pi-p", plant={"ke": -1.0}), "plant: ke"),
    (lambda: rths.simulate(controller="pi-p", case=7), "unknown benchmark case 7"),
    (lambda: rths.simulate(controller=3), r"controller: 3 has no update\(\) method"),
    (lambda: rths.evaluate(np.zeros(3), ["a3"], controller="pi-p"), "X: expected a 2-D array"),
    (lambda: rths.evaluate(np.zeros((2, 3)), ["a3", "ke"], controller="pi-p"), "X: 3 columns for 2 parameters"),
    (lambda: rths.evaluate(np.zeros((2, 1), dtype=complex), ["a3"], controller="pi-p"), "X: expected real numbers"),
    (lambda: rths.evaluate(np.array([["a"], ["b"]]), ["a3"], controller="pi-p"), "X: expected real numbers"),
    (lambda: rths.evaluate(np.zeros((2, 1)), ["a33"], controller="pi-p"), "parameters: unknown parameter 'a33'"),
    (lambda: rths.evaluate(np.zeros((2, 1)), ["a3"], controller="pi-p", outputs=["J10"]), "outputs: 'J10'"),
    (lambda: rths.evaluate(np.zeros((2, 1)), ["a3"], controller="pi-p", threads=-1), "threads"),
])
def test_bad_arguments_raise_input_error_naming_the_argument(call, message):
    with pytest.raises(rths.InputError, match=message) as e:
        call()
    assert isinstance(e.value, ValueError)


def study_keys(quake, output):
    return {"name": "py", "seed": 4, "samples": 6, "cases": [1, 3], "motions": [quake], "output": output,
            "controllers": {"PI-P": {"type": "pi-p"}, "SMC": {"type": "smc"}}}


def test_a_study_runs_to_the_results_file_rths_run_writes(tmp_path, quake):
    # The same study by the command line and by Python: the same runs, bit for bit.
    keys = study_keys(quake, str(tmp_path / "py.h5"))
    study = rths.Study(keys)
    assert study.num_runs == 7 * 2 * 2
    summary = study.run(threads=2, progress=False)
    assert summary["complete"] and summary["runs"] == 28 and summary["runs_done_now"] == 28
    (tmp_path / "cli.toml").write_text(study.text.replace(str(tmp_path / "py.h5"), str(tmp_path / "cli.h5")))
    subprocess.run([RTHS, "run", str(tmp_path / "cli.toml"), "--progress", "none"], check=True)
    with h5py.File(tmp_path / "py.h5") as a, h5py.File(tmp_path / "cli.h5") as b:
        assert a.attrs["numerics_version"] == b.attrs["numerics_version"] == rths.numerics_version >= 3
        for c in ("PI-P", "SMC"):
            for k in ("case1", "case3"):
                group = "runs/%s/%s/quake8" % (c, k)
                assert a[group + "/J"][()].tobytes() == b[group + "/J"][()].tobytes()
    # A file of an older numerics version is read as before (but not resumed: test_numerics_version.cpp).
    with h5py.File(tmp_path / "cli.h5", "r+") as f:
        f.attrs["numerics_version"] = 1
    assert rths.read_results(tmp_path / "cli.h5").equals(rths.read_results(tmp_path / "py.h5"))
    # read_results: one row per run, the columns of rths export, the file's doubles.
    df = rths.read_results(tmp_path / "py.h5")
    assert len(df) == 28
    assert list(df.columns[:4]) == ["sample", "controller", "case", "motion"]
    with h5py.File(tmp_path / "py.h5") as f:
        j4 = f["runs/SMC/case3/quake8/J"][:, 3]
    rows = df[(df.controller == "SMC") & (df.case == "3")].sort_values("sample")
    assert rows["J4"].to_numpy().tobytes() == j4.tobytes()
    export = subprocess.run([RTHS, "export", str(tmp_path / "py.h5")], check=True, capture_output=True, text=True).stdout
    assert export.splitlines()[0].split(",") == list(df.columns)
    # summary: the statistics rths summary prints.
    s = rths.summary(tmp_path / "py.h5")
    cli = json.loads(subprocess.run([RTHS, "summary", str(tmp_path / "py.h5"), "--format", "json"], check=True,
                                    capture_output=True, text=True).stdout)
    stats = [t for t in cli if "mean" in t["columns"]][0]
    assert len(s) == len(stats["rows"]) and list(s.columns) == stats["columns"]
    assert s["mean"].tolist() == [r["mean"] for r in stats["rows"]]
    # every_table: each table rths summary prints, in its order, as DataFrames.
    every = rths.summary(tmp_path / "py.h5", every_table=True)
    assert list(every) == [t["title"] for t in cli] and len(every) >= 3
    for t in cli:
        frame = every[t["title"]]
        assert list(frame.columns) == t["columns"] and len(frame) == len(t["rows"]), t["title"]


def test_the_documented_pandas_call_reads_an_export_to_the_bit(tmp_path, quake):
    """docs/results-format.md's pandas call, taken from the doc itself, reads `rths export`'s CSV
    with every double equal to the HDF5 file's, and the labels as text."""
    import re
    doc = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "results-format.md")).read()
    snippet = re.search(r"```python\n(import pandas as pd\nruns = pd.read_csv\(.*?)```", doc, re.S)
    assert snippet, "docs/results-format.md lost its pandas call"
    rths.Study(study_keys(quake, str(tmp_path / "r.h5"))).run(threads=2, progress=False)
    subprocess.run([RTHS, "export", str(tmp_path / "r.h5"), "-o", str(tmp_path / "runs.csv")], check=True)
    scope = {}
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        exec(snippet.group(1), scope)
    finally:
        os.chdir(cwd)
    runs = scope["runs"]
    assert runs["case"].tolist()[:1] == ["1"] and runs["case"].dtype == object
    with h5py.File(tmp_path / "r.h5") as f:
        for case in ("1", "3"):
            rows = runs[(runs.controller == "SMC") & (runs.case == case)].sort_values("sample")
            stored = f["runs/SMC/case%s/quake8/J" % case][:]
            for j in range(9):
                assert rows["J%d" % (j + 1)].to_numpy().tobytes() == stored[:, j].tobytes(), (case, j)
            assert rows["force_margin"].to_numpy().tobytes() == f["runs/SMC/case%s/quake8/force_margin" % case][:].tobytes()
        assert runs.drop_duplicates("sample").sort_values("sample")["ke"].to_numpy().tobytes() == f["samples/ke"][:].tobytes()


def test_study_dicts_are_checked_as_study_files_are(tmp_path, quake):
    keys = study_keys(quake, str(tmp_path / "x.h5"))
    keys["samples"] = -1
    with pytest.raises(rths.InputError, match="samples"):
        rths.Study(keys)
    keys = study_keys(quake, str(tmp_path / "x.h5"))
    keys["controllers"]["PI-P"]["kq"] = 1.0
    with pytest.raises(rths.InputError, match="unknown parameter 'kq'"):
        rths.Study(keys)
    with pytest.raises(rths.InputError):
        rths.Study.from_file(tmp_path / "missing.toml")


def test_registry_and_plant_parameters():
    types = {c["type"]: c for c in rths.controllers()}
    assert {"pi-p", "smc", "blocks"} <= set(types)
    kp = [p for p in types["pi-p"]["parameters"] if p["name"] == "kp"][0]
    assert kp["default"] == "2" and kp["kind"] == "number"
    names = [p["name"] for p in rths.parameters()]
    assert names[:4] == ["a3", "beta1", "beta2", "ke"]


HELD_EVALUATE = textwrap.dedent("""
    import sys, threading, numpy as np, rths
    X = np.tile([[3.3, 1.19e6]], (64, 1))
    if sys.argv[1] == "thread":
        # evaluate on a worker thread; the main thread runs Python while the engine holds, then
        # stops the call with rths.interrupt().
        caught = []
        def work():
            try:
                rths.evaluate(X, ["a3", "ke"], controller="pi-p", motion=sys.argv[2], threads=1)
            except KeyboardInterrupt:
                caught.append("KeyboardInterrupt")
        t = threading.Thread(target=work)
        t.start()
        import os, time
        while not os.path.exists(sys.argv[3]):
            time.sleep(0.01)   # the GIL is free: this loop runs while the engine is held
        print("main thread ran while held", flush=True)
        rths.interrupt()
        t.join()
        print("worker:", caught, flush=True)
    else:
        rths.evaluate(X, ["a3", "ke"], controller="pi-p", motion=sys.argv[2], threads=1)
        print("not interrupted", flush=True)
""")


def held(tmp_path, name, point):
    notify = tmp_path / ("held-" + name)
    env = dict(os.environ, RTHS_TEST_HOLD=point, RTHS_TEST_HOLD_NOTIFY=str(notify))
    return notify, env


def test_the_gil_is_released_and_interrupt_stops_evaluate_on_another_thread(tmp_path, quake):
    notify, env = held(tmp_path, "thread", "evaluate-chunk-1")
    script = tmp_path / "held.py"
    script.write_text(HELD_EVALUATE)
    p = subprocess.run([sys.executable, str(script), "thread", quake, str(notify)], env=env, capture_output=True,
                       text=True, timeout=300)
    assert "main thread ran while held" in p.stdout, p.stderr
    assert "worker: ['KeyboardInterrupt']" in p.stdout, p.stderr


def test_ctrl_c_stops_evaluate_with_keyboard_interrupt(tmp_path, quake):
    notify, env = held(tmp_path, "main", "evaluate-chunk-1")
    script = tmp_path / "held.py"
    script.write_text(HELD_EVALUATE)
    p = subprocess.Popen([sys.executable, str(script), "main", quake, str(notify)], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for(notify, p, "the held point")
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=300)
    assert "KeyboardInterrupt" in err and "not interrupted" not in out


def test_ctrl_c_during_study_run_leaves_it_resumable(tmp_path, quake):
    keys = study_keys(quake, str(tmp_path / "r.h5"))
    keys["samples"] = 40
    script = tmp_path / "run.py"
    script.write_text("import json, sys, rths\nkeys = json.loads(sys.argv[1])\n"
                      "print(rths.Study(keys).run(threads=2, progress=False), flush=True)\n")
    notify, env = held(tmp_path, "run", "commit-1")
    p = subprocess.Popen([sys.executable, str(script), json.dumps(keys)], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    wait_for(notify, p, "its first commit")
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=300)
    assert "KeyboardInterrupt" in err, err
    assert not (tmp_path / "r.h5").exists() and (tmp_path / "r.h5.journal").exists()
    resumed = rths.Study(keys).run(threads=1, progress=False)
    assert resumed["complete"] and resumed["runs_already_done"] > 0
    assert resumed["runs_already_done"] + resumed["runs_done_now"] == 41 * 4
    (tmp_path / "whole.toml").write_text(rths.Study(keys).text.replace(str(tmp_path / "r.h5"), str(tmp_path / "w.h5")))
    subprocess.run([RTHS, "run", str(tmp_path / "whole.toml"), "--progress", "none"], check=True)
    a, b = rths.read_results(tmp_path / "r.h5"), rths.read_results(tmp_path / "w.h5")
    pd.testing.assert_frame_equal(a, b)


class FollowTarget:
    """A controller written in Python: the command is the target displacement, with a gain kept
    in its state (so the state round-trips), one update per tick."""
    states = 2

    def __init__(self, gain=1.0):
        self.gain = gain
        self.calls = 0
        self.commands = []

    def initialize(self):
        return [self.gain, 0.0]

    def update(self, t_s, x_d_m, v_d_mps, a_d_mps2, x_m_m, f_m_N, state):
        self.calls += 1
        state[1] += 1.0  # ticks seen, kept by the engine between calls
        y = state[0] * x_d_m
        self.commands.append(y)
        return y


def test_a_python_controller_runs_one_update_per_tick_and_its_command_is_held(quake):
    c = FollowTarget(1.0)
    r = rths.simulate(controller=c, motion=quake, history=True)
    assert r.status == "ok" and r.controller == "FollowTarget"
    # One update a tick, then those of the stability analysis (docs/model.md section 13), after the run.
    assert c.calls > r.ticks
    # The command the loop applied at each tick is the one update returned for it.
    np.testing.assert_array_equal(r.history["y_gc_m"], np.array(c.commands[:r.ticks]))
    # Its margins, by differences through the Python law: the command x_d without feedback leaves
    # the loop slowly unstable (the record is too short for it to reach the force limit).
    assert -1.0 < r.stability_margin < 0 and r.delay_margin_ms == 0
    assert math.isfinite(r.criteria["J4"])
    # evaluate with the object: one run at a time, rows equal simulate.
    X = np.array([[3.3], [2.0]])
    Y = rths.evaluate(X, ["a3"], controller=FollowTarget(1.0), motion=quake, outputs=["J4"], threads=2)
    for i in range(2):
        s = rths.simulate(controller=FollowTarget(1.0), motion=quake, plant={"a3": X[i, 0]})
        assert bits(Y[i, 0]) == bits(s.criteria["J4"])
    # A different gain changes the run: the state carries it.
    assert rths.simulate(controller=FollowTarget(0.5), motion=quake).criteria["J4"] != r.criteria["J4"]


def test_a_python_controller_that_raises_is_an_error_run_with_its_message(quake):
    class Broken:
        states = 0

        def update(self, *args):
            raise ZeroDivisionError("the controller divided by zero")

    r = rths.simulate(controller=Broken(), motion=quake)
    assert r.status == "error"
    assert "the controller divided by zero" in r.message

    class WrongState:
        states = 1

        def update(self, t, xd, vd, ad, xm, fm, state):
            state.append(1.0)
            return 0.0

    r = rths.simulate(controller=WrongState(), motion=quake)
    assert r.status == "error" and "expected states = 1" in r.message
    with pytest.raises(rths.InputError, match="a controller object takes its parameters itself"):
        rths.simulate(controller=FollowTarget(), params={"kp": 1.0})


FOLLOW_SCRIPT = '''
class Follow:
    """The command is the target scaled by GAIN, plus the error's running sum kept in the state."""
    states = 1
    GAIN = %r

    def update(self, t_s, x_d_m, v_d_mps, a_d_mps2, x_m_m, f_m_N, state):
        state[0] += 1e-3 * (x_d_m - x_m_m)
        return self.GAIN * x_d_m + state[0]
'''


def python_study(tmp_path, quake, gain=1.0, output="py.h5"):
    (tmp_path / "follow.py").write_text(FOLLOW_SCRIPT % gain)
    return {"name": "python-entry", "seed": 4, "samples": 3, "cases": [1, 2], "motions": [quake],
            "output": str(tmp_path / output),
            "controllers": {"PI-P": {"type": "pi-p"},
                            "mine": {"type": "python", "script": str(tmp_path / "follow.py"), "class": "Follow"}}}


PI_P_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "python",
                           "pi_p_controller.py")


def test_a_study_runs_a_python_controller_with_the_bits_of_the_law_it_rewrites(tmp_path, quake):
    """examples/python/pi_p_controller.py does PI-P's operations in PI-P's order: in one study, its
    entry and the built-in's give the same bits in every run, on 1 and 2 threads."""
    keys = {"name": "python-pi-p", "seed": 4, "samples": 3, "cases": [1, 2], "motions": [quake],
            "output": str(tmp_path / "py.h5"),
            "controllers": {"PI-P": {"type": "pi-p"},
                            "PI-P-python": {"type": "python", "script": PI_P_SCRIPT, "class": "PiP"}}}
    assert rths.Study(keys).run(threads=2, progress=False)["runs_not_ok"] == 0
    runs = rths.read_results(tmp_path / "py.h5")
    built_in = runs[runs.controller == "PI-P"].set_index(["case", "sample"]).sort_index()
    python = runs[runs.controller == "PI-P-python"].set_index(["case", "sample"]).sort_index()
    assert len(python) == 4 * 2 and set(python.status) == {"ok"}
    criteria = ["J%d" % j for j in range(1, 10)] + ["force_margin", "command_margin"]
    for column in criteria:
        assert [bits(v) for v in python[column]] == [bits(v) for v in built_in[column]], column
    keys["output"] = str(tmp_path / "py1.h5")
    rths.Study(keys).run(threads=1, progress=False)
    pd.testing.assert_frame_equal(runs, rths.read_results(tmp_path / "py1.h5"))


def test_a_python_entrys_script_is_part_of_the_study_identity(tmp_path, quake):
    a = rths.Study(python_study(tmp_path, quake, gain=1.0))
    b = rths.Study(python_study(tmp_path, quake, gain=0.5))
    assert a.text == b.text and a.hash != b.hash
    a.run(threads=1, progress=False)
    runs = rths.read_results(tmp_path / "py.h5")
    assert set(runs[runs.controller == "mine"].status) == {"ok"}


def pi_p_python_study(tmp_path, quake, output="py.h5"):
    """Built-in PI-P and examples/python/pi_p_controller.py (the same bits) in one study file."""
    text = ('name = "pi-p-python"\nseed = 4\nsamples = 3\ncases = [1, 2]\nmotions = ["%s"]\noutput = "%s"\n'
            '[controllers.PI-P]\ntype = "pi-p"\n[controllers.PI-P-python]\ntype = "python"\nscript = "%s"\n'
            'class = "PiP"\n[reliability]\nfailure = ["not-ok", "J4 > 30"]\nmethod = "monte-carlo"\nsamples = 4\n'
            '[tune]\ncontroller = "PI-P"\nobjective = "p95(J4)"\nbudget = 3\nvalidation_samples = 2\n'
            'validation_reliability = false\n[tune.parameters.kp]\nlower = 1.0\nupper = 3.0\n'
            % (quake, tmp_path / output, PI_P_SCRIPT))
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


def test_the_command_line_runs_a_study_holding_a_python_controller(tmp_path, quake):
    """rths run, simulate --study, stability, reliability and tune embed the interpreter for a
    type = "python" entry: its runs are the Python module's, bit for bit."""
    study = pi_p_python_study(tmp_path, quake)
    p = subprocess.run([RTHS, "run", str(study), "--progress", "none"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    runs = rths.read_results(tmp_path / "py.h5")
    rths.Study.from_file(study).run(threads=1, progress=False, output=tmp_path / "module.h5")
    pd.testing.assert_frame_equal(runs, rths.read_results(tmp_path / "module.h5"))
    built_in = runs[runs.controller == "PI-P"].set_index(["case", "sample"]).sort_index()
    python = runs[runs.controller == "PI-P-python"].set_index(["case", "sample"]).sort_index()
    assert [bits(v) for v in python["J4"]] == [bits(v) for v in built_in["J4"]]
    # One run replayed, on the command line and in Python: the results file's bits.
    row = python.loc[("2", 3)]
    cli = cli_simulate("--study", str(study), "--controller", "PI-P-python", "--case", "2", "--motion", "quake8",
                       "--sample", "3")
    assert cli["status"] == "ok" and bits(cli["J4"]) == bits(row["J4"])
    replayed = rths.simulate("PI-P-python", case=2, motion="quake8", study=study, sample=3)
    assert bits(replayed.criteria["J4"]) == bits(row["J4"]) and replayed.status == "ok"
    # stability: every entry is analysed; the Python one says why it has no margins.
    p = subprocess.run([RTHS, "stability", str(study), "--samples", "4", "--progress", "none", "--format", "json",
                        "--output", str(tmp_path / "s.stability.h5")], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    # reliability and tune: the same study, the same command line.
    for command in (["reliability", str(study), "--output", str(tmp_path / "r.reliability.h5")],
                    ["tune", str(study), "--output", str(tmp_path / "t.tune.h5")]):
        p = subprocess.run([RTHS, *command, "--progress", "none"], capture_output=True, text=True)
        assert p.returncode == 0, (command, p.stderr)
    reliability = rths.reliability(study, output=tmp_path / "py.reliability.h5")
    estimates = [f for f in reliability.values() if "P_f" in f.columns or "probability" in " ".join(f.columns)]
    assert estimates and {"PI-P", "PI-P-python"} <= set(estimates[0].iloc[:, 0]), reliability
    stability = rths.stability(study, samples=4, output=tmp_path / "py.stability.h5")
    assert any("PI-P" in set(f.iloc[:, 0]) for f in stability.values() if len(f)), stability


def test_a_study_replays_one_run_in_python_with_the_bits_of_its_results_file(tmp_path, quake):
    keys = study_keys(quake, str(tmp_path / "r.h5"))
    study = rths.Study(keys)
    study.run(threads=2, progress=False)
    runs = rths.read_results(tmp_path / "r.h5").set_index(["controller", "case", "sample"])
    r = rths.simulate("SMC", case=3, motion="quake8", study=study, sample=4, history=True)
    assert bits(r.criteria["J4"]) == bits(runs.loc[("SMC", "3", 4), "J4"])
    assert bits(r.plant["a3"]) == bits(runs.loc[("SMC", "3", 4), "a3"]) and len(r.history["x_m_m"]) > 0
    with pytest.raises(rths.InputError, match="controller 'SMCC' is not in study 'py' \\(it has PI-P, SMC\\)"):
        rths.simulate("SMCC", case=3, motion="quake8", study=study)
    with pytest.raises(rths.InputError, match="sample 7: study 'py' has samples 0..6"):
        rths.simulate("SMC", case=3, motion="quake8", study=study, sample=7)
    with pytest.raises(rths.InputError, match="replays the study's run exactly"):
        rths.simulate("SMC", case=3, motion="quake8", study=study, seed=2)
    with pytest.raises(rths.InputError, match="a sample index needs study="):
        rths.simulate("smc", sample=3)


def test_python_mistakes_are_named_in_python_terms(tmp_path):
    with pytest.raises(rths.InputError, match=r"got the class FollowTarget; pass an instance, controller=FollowTarget\(\)"):
        rths.simulate(controller=FollowTarget)
    with pytest.raises(rths.InputError, match="has no update\\(\\) method"):
        rths.simulate(controller=object())
    with pytest.raises(rths.InputError, match=r"^controller: unknown controller type 'smcc'.*\{\"plugin\": "):
        rths.simulate(controller="smcc")
    with pytest.raises(rths.InputError, match=r"^motion: ") as e:
        rths.simulate(controller="smc", motion=str(tmp_path / "none.csv"))
    assert "controllers." not in str(e.value)
    with pytest.raises(rths.InputError, match=r"^rths.Study\(dict\): key 'samples'"):
        rths.Study({"name": "x", "samples": -1, "controllers": {"A": {"type": "pi-p"}}})


def test_bad_python_entries_are_named(tmp_path, quake):
    keys = python_study(tmp_path, quake)
    keys["controllers"]["mine"]["class"] = "Missing"
    with pytest.raises(rths.InputError, match=r"class 'Missing' is not defined in .*follow.py \(its classes: Follow\)"):
        rths.Study(keys)
    keys["controllers"]["mine"]["script"] = str(tmp_path / "absent.py")
    with pytest.raises(rths.InputError, match=r"absent.py' is not a file"):
        rths.Study(keys)
    (tmp_path / "broken.py").write_text("class Follow:\n    def update(self\n")
    keys["controllers"]["mine"].update(script=str(tmp_path / "broken.py"), **{"class": "Follow"})
    with pytest.raises(rths.InputError, match="SyntaxError"):
        rths.Study(keys)
    keys["controllers"]["mine"]["gain"] = 2
    with pytest.raises(rths.InputError, match="gain"):
        rths.Study(keys)


def test_python_controller_runs_leave_no_thread_state_behind(tmp_path):
    """A run keeps its thread's Python thread state from its start to its end (not one per tick,
    not one per thread for ever): after many evaluate calls, each on a thread of its own, the
    interpreter holds as many thread states as before."""
    import ctypes
    api = ctypes.pythonapi
    api.PyInterpreterState_Get.restype = ctypes.c_void_p
    api.PyInterpreterState_ThreadHead.restype = ctypes.c_void_p
    api.PyInterpreterState_ThreadHead.argtypes = [ctypes.c_void_p]
    api.PyThreadState_Next.restype = ctypes.c_void_p
    api.PyThreadState_Next.argtypes = [ctypes.c_void_p]

    def thread_states():
        t, n = api.PyInterpreterState_ThreadHead(api.PyInterpreterState_Get()), 0
        while t:
            n, t = n + 1, api.PyThreadState_Next(t)
        return n

    motion = tmp_path / "half_second.csv"
    motion.write_text("time_s,accel_m_per_s2\n" + "".join("%g,%g\n" % (k / 100.0, 0.1 * (k % 7)) for k in range(51)))
    before = thread_states()
    for _ in range(40):
        rths.evaluate(np.array([[3.3], [2.9]]), ["a3"], controller=FollowTarget(1.0), motion=str(motion),
                      outputs=["J4"], threads=2)
    assert thread_states() == before
