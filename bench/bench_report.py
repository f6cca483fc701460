#!/usr/bin/python3
"""Time and memory of `rths report` on a results file: wall time, and the peak over the run of the
memory of the whole process tree (rths and every figure process it starts), as the sum of their
resident sets (RSS, counts pages the forked workers share once per process) and of their
proportional sets (PSS, shares them out: what the machine really holds).

    bench_report.py RESULTS.h5 [--rths build/rths] [--jobs N] [--repeat 2] [--compare OTHER_RTHS]

With --compare, the other rths binary (say, a build of the previous version) reports the same
file in turns with this one (A B A B ...), so that both see the same machine; their ratio is
printed. The full study's results come from `rths run studies/robustness-full.toml`.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time


def descendants(root):
    """PIDs of root and every process below it."""
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(entry))
        except OSError:
            continue  # gone meanwhile
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += children.get(pid, [])
    return out


def memory_kb(pids):
    """(sum of RSS, sum of PSS) in kB over pids (from /proc/PID/smaps_rollup)."""
    rss = pss = 0
    for pid in pids:
        try:
            with open("/proc/%d/smaps_rollup" % pid) as f:
                for line in f:
                    if line.startswith("Rss:"):
                        rss += int(line.split()[1])
                    elif line.startswith("Pss:"):
                        pss += int(line.split()[1])
        except OSError:
            continue
    return rss, pss


def measure(rths, results, jobs):
    """(wall s, peak RSS sum MB, peak PSS sum MB, figure files) of one report."""
    with tempfile.TemporaryDirectory() as out:
        cmd = [rths, "report", results, "--out", out]
        if jobs:
            cmd += ["--jobs", str(jobs)]
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stderr=subprocess.DEVNULL)
        peak_rss = peak_pss = 0
        while proc.poll() is None:
            rss, pss = memory_kb(descendants(proc.pid))
            peak_rss, peak_pss = max(peak_rss, rss), max(peak_pss, pss)
            time.sleep(0.1)
        wall = time.monotonic() - start
        if proc.returncode != 0:
            sys.exit("%s failed with exit status %d" % (" ".join(cmd), proc.returncode))
        figures = os.path.join(out, "figures")
        files = len(os.listdir(figures)) if os.path.isdir(figures) else 0
    return wall, peak_rss / 1024, peak_pss / 1024, files


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results file (rths run)")
    parser.add_argument("--rths", default="build/rths", help="the rths binary (default build/rths)")
    parser.add_argument("--jobs", type=int, default=0, help="rths report --jobs (default: its own, one per core)")
    parser.add_argument("--repeat", type=int, default=2, help="reports per binary (default 2)")
    parser.add_argument("--compare", help="another rths binary, run in turns with --rths")
    args = parser.parse_args()
    binaries = [("this", args.rths)] + ([("other", args.compare)] if args.compare else [])
    walls = {name: [] for name, _ in binaries}
    print("%-6s %8s %14s %14s %8s" % ("binary", "wall s", "peak RSS MB", "peak PSS MB", "files"))
    for _ in range(args.repeat):
        for name, binary in binaries:
            wall, rss, pss, files = measure(binary, args.results, args.jobs if name == "this" else 0)
            walls[name].append(wall)
            print("%-6s %8.1f %14.0f %14.0f %8d" % (name, wall, rss, pss, files), flush=True)
    if args.compare:
        ratio = min(walls["other"]) / min(walls["this"])
        print("other / this (best of %d each): %.2fx" % (args.repeat, ratio))
    return 0


if __name__ == "__main__":
    sys.exit(main())
