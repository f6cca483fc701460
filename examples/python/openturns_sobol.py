#!/usr/bin/python3
"""Sobol indices of J4 by OpenTURNS, with rths.evaluate as the model.

    PYTHONPATH=build/python python3 examples/python/openturns_sobol.py [--size 256] [--case 3]

The input distribution is the benchmark's (a3, beta1, beta2, ke independent normals, read from
rths.parameters()); OpenTURNS draws the Saltelli experiment and estimates first-order and total
indices of PI-P's J4 (case --case, El Centro). rths.evaluate runs the experiment's
size x (d + 2) plants in one call, in parallel through the batched kernel. With --check, rows of
the experiment are run again by `rths simulate` on the command line and must give the same J4
bits (how CI runs it).
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np
import openturns as ot

import rths


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--case", type=int, default=3)
    ap.add_argument("--motion", default="el-centro")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()

    benchmark = [p for p in rths.parameters() if p["in_benchmark"]]
    names = [p["name"] for p in benchmark]
    marginals = [ot.Normal(p["nominal"], p["benchmark_std"]) for p in benchmark]
    for m, n in zip(marginals, names):
        m.setDescription([n])
    distribution = ot.ComposedDistribution(marginals)

    def j4(x):
        return rths.evaluate(np.array(x), names, "pi-p", case=a.case, motion=a.motion, outputs=["J4"])

    model = ot.PythonFunction(len(names), 1, func_sample=j4)
    ot.RandomGenerator.SetSeed(3)
    experiment = ot.SobolIndicesExperiment(distribution, a.size)
    X = experiment.generate()
    Y = model(X)
    algo = ot.SaltelliSensitivityAlgorithm(X, Y, a.size)
    first, total = algo.getFirstOrderIndices(), algo.getTotalOrderIndices()
    print("PI-P, case %d, %s: %d runs" % (a.case, a.motion, X.getSize()))
    print("%-6s %8s %8s" % ("", "S1", "ST"))
    for i, n in enumerate(names):
        print("%-6s %8.3f %8.3f" % (n, first[i], total[i]))

    if a.check:
        exe = os.environ.get("RTHS_EXECUTABLE", "rths")
        for row in (0, X.getSize() - 1):
            args = [exe, "simulate", "--controller", "pi-p", "--case", str(a.case), "--motion", a.motion,
                    "--format", "json"]
            for k, n in enumerate(names):
                args += ["--" + n, repr(float(X[row, k]))]
            cli = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
            if cli["J4"] != Y[row, 0]:
                print("MISMATCH row", row, cli["J4"], Y[row, 0])
                return 1
        print("check: the experiment's J4 equal those of rths simulate")
    return 0


if __name__ == "__main__":
    sys.exit(main())
