#!/usr/bin/python3
"""The I/O fault sweep: every command that writes a file, run with its N-th write, pwrite,
writev, fsync, fdatasync, ftruncate or rename failing (io_fault_shim.c, LD_PRELOAD), must end
with a message and a non-zero exit (or succeed with the clean run's results), never by a signal;
the same command run again without faults must then finish with results equal, dataset by
dataset and bit for bit, to a clean run's (scripts/compare-results.py).

    io_fault_sweep.py RTHS SHIM COMPARE WORKDIR [--sampled K] [--only run,tune,reliability,merge] [--verbose]

`rths run` (a small study with kept histories) is faulted at every N; `rths tune`,
`rths reliability` and `rths merge` at K points spread over their calls. The faults alternate
between ENOSPC and EIO. Prints how many points it faulted and how each ended; exit status 0 when
every point behaved, 1 otherwise.
"""

import argparse
import importlib.util
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

# The studies' ground motion: 6 s of a decaying 2 Hz acceleration (m/s², 100 samples a second).
# Long enough that every kept history dataset spans two HDF5 chunks (16,384 ticks), so that the
# writes of a later chunk are faulted too; short enough that each of the sweep's processes runs
# a seventh of El Centro's 41 s. (El Centro's kept histories made 191 calls of `rths run` and
# 186 of `rths merge`, most of them more chunks of the same datasets.)
MOTION = "time_s,accel_m_per_s2\n" + "".join(
    f"{k / 100:.2f},{3.0 * math.sin(2 * math.pi * 2.0 * k / 100) * math.exp(-k / 200):.6f}\n" for k in range(601))

RUN_STUDY = """name = "faults"
seed = 5
samples = 3
nominal_sample = true
method = "monte-carlo"
cases = [1]
motions = ["short.csv"]
intensity = 0.4
output = "faults.h5"
[controllers.PI-P]
type = "pi-p"
[histories]
keep = "nominal"
"""

TUNE_STUDY = """name = "faults-tune"
seed = 6
samples = 2
nominal_sample = false
method = "monte-carlo"
cases = [1]
motions = ["short.csv"]
intensity = 0.4
output = "tune.h5"
[controllers.PI-P]
type = "pi-p"
[tune]
controller = "PI-P"
objective = "mean(J4)"
budget = 6
seed = 3
validation_samples = 2
algorithm = "bobyqa"
[tune.parameters.kp]
lower = 1.0
upper = 4.0
[reliability]
failure = ["J4 > 30"]
samples_per_level = 20
conditional_probability = 0.2
max_levels = 2
seed = 4
"""

RELIABILITY_STUDY = """name = "faults-reliability"
seed = 7
samples = 0
cases = [1]
motions = ["short.csv"]
intensity = 0.4
output = "rel.h5"
[controllers.PI-P]
type = "pi-p"
[reliability]
failure = ["J4 > 3"]
method = "subset"
samples_per_level = 20
conditional_probability = 0.2
max_levels = 2
seed = 5
"""


class Scenario:
    """A command, the study it reads, the files it writes (compared with a clean run's) and how
    to prepare its folder (merge's shards)."""

    def __init__(self, name, study, args, outputs, prepare=None):
        self.name, self.study, self.args, self.outputs, self.prepare = name, study, args, outputs, prepare


def scenarios(rths):
    def shards(folder):
        for k in (0, 1):
            subprocess.run([rths, "run", "s.toml", "--shard", f"{k}/2", "--output", f"shard{k}.h5",
                            "--progress", "none"], cwd=folder, check=True, capture_output=True)

    return {
        "run": Scenario("rths run", RUN_STUDY, ["run", "s.toml", "--progress", "none"], ["faults.h5"]),
        "tune": Scenario("rths tune", TUNE_STUDY, ["tune", "s.toml", "--progress", "none"], ["tune.tune.h5"]),
        "reliability": Scenario("rths reliability", RELIABILITY_STUDY,
                                ["reliability", "s.toml", "--progress", "none"], ["rel.reliability.h5"]),
        "merge": Scenario("rths merge", RUN_STUDY, ["merge", "merged.h5", "shard0.h5", "shard1.h5", "--study", "s.toml"],
                          ["merged.h5"], prepare=shards),
    }


def fresh(folder, scenario):
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    (folder / "s.toml").write_text(scenario.study)
    (folder / "short.csv").write_text(MOTION)
    if scenario.prepare:
        scenario.prepare(folder)


def run(rths, scenario, folder, env_extra):
    env = dict(os.environ)
    env.update(env_extra)
    return subprocess.run([rths] + scenario.args, cwd=folder, env=env, capture_output=True, text=True, timeout=600)


def load_compare(path):
    """compare() of scripts/compare-results.py, imported once (h5py's import cost a third of a
    second a comparison as a process)."""
    spec = importlib.util.spec_from_file_location("compare_results", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.compare


def equal(compare, a, b):
    return compare(str(a), str(b), report=lambda line: None) == 0


def sweep(rths, shim, compare, work, key, scenario, sampled, verbose):
    reference = work / f"{key}-clean"
    fresh(reference, scenario)
    count_file = work / f"{key}-count"
    clean = run(rths, scenario, reference, {"LD_PRELOAD": shim, "RTHS_FAULT_COUNT_FILE": str(count_file)})
    if clean.returncode != 0:
        print(f"{scenario.name}: the clean run failed ({clean.returncode}):\n{clean.stderr}")
        return 0, 1
    calls = int(count_file.read_text())
    if key == "run":
        points = list(range(1, calls + 1))
    else:
        k = min(sampled, calls)
        points = sorted({1 + round(i * (calls - 1) / max(k - 1, 1)) for i in range(k)})
    outcomes = {"message and exit status": 0, "succeeded with the clean results": 0}
    bad = 0
    folder = work / f"{key}-faulted"
    for i, n in enumerate(points):
        errno_name = "ENOSPC" if i % 2 == 0 else "EIO"
        fresh(folder, scenario)
        faulted = run(rths, scenario, folder, {"LD_PRELOAD": shim, "RTHS_FAULT_AT": str(n),
                                               "RTHS_FAULT_ERRNO": errno_name})
        problem = None
        if faulted.returncode < 0:
            problem = f"ended by signal {-faulted.returncode}"
        elif faulted.returncode != 0:
            if "rths: " not in faulted.stderr:
                problem = f"exit {faulted.returncode} without a message"
            elif ": Success" in faulted.stderr:
                problem = "its message reports the failure as 'Success' (errno read after it was reset)"
            else:
                outcomes["message and exit status"] += 1
        else:
            if all(equal(compare, reference / o, folder / o) for o in scenario.outputs):
                outcomes["succeeded with the clean results"] += 1
            else:
                problem = "succeeded with results that differ from the clean run's"
        if problem is None:
            again = run(rths, scenario, folder, {})
            if again.returncode != 0:
                problem = f"the run after the fault failed ({again.returncode}): {again.stderr.strip()[-400:]}"
            elif not all(equal(compare, reference / o, folder / o) for o in scenario.outputs):
                problem = "the run after the fault gave results that differ from the clean run's"
        if verbose:
            last = faulted.stderr.strip().splitlines()[-1] if faulted.stderr.strip() else ""
            print(f"  {scenario.name}, call {n} {errno_name}: exit {faulted.returncode}: {last}")
        if problem:
            bad += 1
            print(f"{scenario.name}: call {n} of {calls} failing with {errno_name}: {problem}\n"
                  f"  its stderr: {faulted.stderr.strip()[-600:]}")
    summary = ", ".join(f"{v} {k}" for k, v in outcomes.items())
    print(f"{scenario.name}: {len(points)} of {calls} calls faulted: {summary}; {bad} misbehaved")
    return len(points), bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rths")
    ap.add_argument("shim")
    ap.add_argument("compare")
    ap.add_argument("work")
    ap.add_argument("--sampled", type=int, default=12, help="points faulted for tune, reliability and merge")
    ap.add_argument("--only", default="run,tune,reliability,merge")
    ap.add_argument("--verbose", action="store_true", help="print each faulted process's last message")
    args = ap.parse_args()
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    rths = os.path.abspath(args.rths)
    all_scenarios = scenarios(rths)
    compare = load_compare(os.path.abspath(args.compare))
    total, bad = 0, 0
    for key in args.only.split(","):
        n, b = sweep(rths, os.path.abspath(args.shim), compare, work, key, all_scenarios[key],
                     args.sampled, args.verbose)
        total += n
        bad += b
    print(f"io fault sweep: {total} faulted points, {bad} misbehaved")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
