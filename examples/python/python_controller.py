#!/usr/bin/python3
"""A controller written in Python, in a study beside the built-in one it re-implements.

    PYTHONPATH=build/python python3 examples/python/python_controller.py [--out DIR] [--samples 8]

pi_p_controller.py (next to this file) writes the benchmark's PI-P in Python. The study runs it
(type = "python") and the built-in "pi-p" on the same plants, cases 1-4 and El Centro, through
rths.Study; both entries' runs are read back with pandas. Since the Python law does the
built-in's floating-point operations in the same order, every J1-J9 of every run must be equal to
the bit. The example prints the mean J2 and J4 per entry and case, and the cost per tick of each
law (rths.simulate of the nominal plant). With --check, it also compares the statistics `rths
summary` prints for the two entries (they must be equal, row by row), which is how CI runs it.
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np

import rths

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from pi_p_controller import PiP  # noqa: E402

CRITERIA = ["J%d" % j for j in range(1, 10)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="python-controller-out")
    ap.add_argument("--samples", type=int, default=8)
    ap.add_argument("--check", action="store_true", help="compare with rths summary (needs RTHS_EXECUTABLE)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    results = os.path.join(a.out, "python-controller.h5")

    study = rths.Study({"name": "python-controller", "seed": 11, "samples": a.samples, "cases": [1, 2, 3, 4],
                        "motions": ["el-centro"], "output": results,
                        "controllers": {"PI-P": {"type": "pi-p"},
                                        "PI-P-python": {"type": "python",
                                                        "script": os.path.join(HERE, "pi_p_controller.py"),
                                                        "class": "PiP"}}})
    summary = study.run(threads=0, progress=False, overwrite=True)
    print("%d runs in %.1f s" % (summary["runs"], summary["seconds"]))

    runs = rths.read_results(results).set_index(["case", "sample"])
    built_in = runs[runs.controller == "PI-P"].sort_index()
    python = runs[runs.controller == "PI-P-python"].sort_index()
    same = (built_in[CRITERIA].to_numpy().view(np.uint64) == python[CRITERIA].to_numpy().view(np.uint64)).all()
    print(python.groupby("case")[["J2", "J4"]].mean().round(4).to_string())
    print("every J of the Python law equals the built-in's to the bit:", bool(same))

    ticks = rths.simulate(controller="pi-p").ticks
    cost = {}
    for name, controller in (("built-in", "pi-p"), ("Python", PiP())):
        cost[name] = min(rths.simulate(controller=controller).run_seconds for _ in range(3)) / ticks
    print("cost per tick: built-in %.3f us, Python %.2f us (%.0f times)"
          % (1e6 * cost["built-in"], 1e6 * cost["Python"], cost["Python"] / cost["built-in"]))
    if not same:
        return 1

    if a.check:
        exe = os.environ.get("RTHS_EXECUTABLE", "rths")
        tables = json.loads(subprocess.run([exe, "summary", results, "--format", "json"], check=True,
                                           capture_output=True, text=True).stdout)
        rows = [r for t in tables if "mean" in t["columns"] for r in t["rows"]]
        by_entry = {}
        for r in rows:
            key = tuple((k, v) for k, v in r.items() if k != "controller")
            by_entry.setdefault(r["controller"], set()).add(key)
        if not by_entry.get("PI-P") or by_entry.get("PI-P") != by_entry.get("PI-P-python"):
            print("MISMATCH: rths summary's statistics differ between PI-P and PI-P-python")
            return 1
        print("check: rths summary gives the two entries the same %d rows" % len(by_entry["PI-P"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
