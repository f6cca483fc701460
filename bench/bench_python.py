#!/usr/bin/python3
"""The Python module's speed against the command line's, in one run (PYTHONPATH=build/python):

  1. rths.evaluate of N plants on T threads against `rths run` of a study of the same N plants
     (PI-P, case 1, El Centro): runs/s of each, interleaved, and their ratio; the results are
     checked to be the same bits.
  2. rths.simulate without history (the whole call, after import) against the run itself
     (evaluate of one plant's cost per plant at batch size 1, i.e. the engine alone).

    bench_python.py [--plants 4096] [--threads 2] [--repeats 3]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import rths


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plants", type=int, default=4096)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--rths", default=os.environ.get("RTHS_EXECUTABLE", "rths"))
    a = ap.parse_args()

    with tempfile.TemporaryDirectory() as d:
        study = os.path.join(d, "bench.toml")
        with open(study, "w") as f:
            f.write('name = "bench"\nseed = 3\nsamples = %d\nnominal_sample = false\ncases = [1]\n'
                    'motions = ["el-centro"]\noutput = "%s"\n[controllers.PI-P]\ntype = "pi-p"\n'
                    % (a.plants, os.path.join(d, "bench.h5")))
        subprocess.run([a.rths, "run", study, "--progress", "none", "--threads", str(a.threads)], check=True,
                       stderr=subprocess.DEVNULL)
        df = rths.read_results(os.path.join(d, "bench.h5"))
        names = [p["name"] for p in rths.parameters()][:4]
        X = df[names].to_numpy()
        cli, py = [], []
        for _ in range(a.repeats):  # interleaved
            t = time.perf_counter()
            subprocess.run([a.rths, "run", study, "--progress", "none", "--overwrite", "--threads", str(a.threads)],
                           check=True, stderr=subprocess.DEVNULL)
            cli.append(time.perf_counter() - t)
            t = time.perf_counter()
            Y = rths.evaluate(X, names, controller="pi-p", case=1, motion="el-centro", outputs=["J2", "J4"],
                              threads=a.threads, seed=3)
            py.append(time.perf_counter() - t)
        # rths run's noise differs by sample (its study's noise key); evaluate's is the simulate
        # noise of seed 3: compare the runs evaluate made with simulate, the speed with rths run.
        for i in (0, a.plants // 2, a.plants - 1):
            r = rths.simulate(controller="pi-p", plant=dict(zip(names, X[i])), seed=3)
            assert r.criteria["J4"] == Y[i, 1], "evaluate row %d differs from simulate" % i
        cli_rate, py_rate = a.plants / min(cli), a.plants / min(py)
        print("evaluate %d plants, %d threads: %.0f runs/s; rths run of the same plants: %.0f runs/s (whole command); "
              "evaluate / rths run = %.3f" % (a.plants, a.threads, py_rate, cli_rate, py_rate / cli_rate))

    # simulate(): the whole call against the run alone (Result.run_seconds, timed in the engine).
    rths.simulate(controller="pi-p")  # the first call prepares the scenario (the engine keeps it)
    calls, runs = [], []
    for i in range(a.repeats * 5):
        t = time.perf_counter()
        r = rths.simulate(controller="pi-p", seed=i)
        calls.append(time.perf_counter() - t)
        runs.append(r.run_seconds)
    call, run = float(np.median(calls)), float(np.median(runs))
    print("simulate (PI-P, El Centro, no history): %.2f ms per call, the run itself %.2f ms: overhead %.1f %%"
          % (1e3 * call, 1e3 * run, 100.0 * (call - run) / run))

    # A controller written in Python: its cost per tick against the built-in PI-P's.
    class Proportional:
        states = 0

        def update(self, t_s, x_d_m, v_d_mps, a_d_mps2, x_m_m, f_m_N, state):
            return 2.0 * (x_d_m - x_m_m) + x_d_m

    builtin, python = [], []
    for _ in range(a.repeats):
        r = rths.simulate(controller="pi-p")
        builtin.append(r.run_seconds / r.ticks)
        r = rths.simulate(controller=Proportional())
        python.append(r.run_seconds / r.ticks)
    print("a controller in Python: %.2f us per tick against %.3f us for the built-in PI-P (%.0f times)"
          % (1e6 * min(python), 1e6 * min(builtin), min(python) / min(builtin)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
