#!/usr/bin/python3
"""Compare PI-P and SMC on the benchmark's uncertain plants with pandas, and draw the figure.

    PYTHONPATH=build/python python3 examples/python/compare_controllers.py [--out DIR] [--samples 32]

Runs a study (PI-P and SMC, cases 1-4, El Centro, the nominal plant and --samples perturbed ones)
through rths.Study, reads every run back as a DataFrame, prints the mean and 95th percentile of
J2 and J4 per controller and case over the runs that finished ok, and draws J4 per case as box
plots (DIR/compare_J4.png). With --check, the means are compared with those `rths summary`
prints for the same file (they must agree to the last digit), which is how CI runs it.
"""

import argparse
import json
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd

import rths


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="compare-out")
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--motion", default="el-centro", help="a benchmark motion or a motion file")
    ap.add_argument("--check", action="store_true", help="compare with rths summary (needs RTHS_EXECUTABLE)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    results = os.path.join(a.out, "compare.h5")

    study = rths.Study({"name": "compare", "seed": 5, "samples": a.samples, "cases": [1, 2, 3, 4],
                        "motions": [a.motion], "output": results,
                        "controllers": {"PI-P": {"type": "pi-p"}, "SMC": {"type": "smc"}}})
    study.run(threads=0, progress=False, overwrite=True)
    runs = rths.read_results(results)

    ok = runs[runs.status == "ok"]
    table = ok.groupby(["controller", "case"])[["J2", "J4"]].agg(["mean", lambda x: x.quantile(0.95)])
    table.columns = ["J2 mean", "J2 p95", "J4 mean", "J4 p95"]
    print(table.round(3).to_string())
    print("runs not ok:", (runs.status != "ok").sum(), "of", len(runs))

    fig, ax = plt.subplots(figsize=(5, 3))
    cases = sorted(runs["case"].unique())
    for i, controller in enumerate(["PI-P", "SMC"]):
        data = [ok[(ok.controller == controller) & (ok["case"] == c)]["J4"] for c in cases]
        ax.boxplot(data, positions=[k * 3 + i for k in range(len(cases))], widths=0.8)
    ax.set_xticks([k * 3 + 0.5 for k in range(len(cases))], ["case %s" % c for c in cases])
    ax.set_ylabel("J4 (%), left PI-P, right SMC")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "compare_J4.png"), dpi=150)

    if a.check:
        exe = os.environ.get("RTHS_EXECUTABLE", "rths")
        tables = json.loads(subprocess.run([exe, "summary", results, "--format", "json"], check=True,
                                           capture_output=True, text=True).stdout)
        stats = [t for t in tables if "mean" in t["columns"]][0]["rows"]
        checked = 0
        for row in stats:
            if row["J"] not in ("J2", "J4"):
                continue
            mine = table.loc[(row["controller"], row["case"]), row["J"] + " mean"]
            if abs(mine - row["mean"]) > 1e-12 * abs(row["mean"]):
                print("MISMATCH", row["controller"], row["case"], row["J"], mine, row["mean"])
                return 1
            checked += 1
        print("check: %d means equal those of rths summary" % checked)
        if checked != 16:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
