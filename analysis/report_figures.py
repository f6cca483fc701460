#!/usr/bin/python3
"""Every figure of a results file's report, drawn by several processes at once (what `rths report`
runs): the distributions and parameter plots of each criterion, each kept time history, and the
convergence of the means when a convergence table is given.

    report_figures.py RESULTS.h5 --out DIR [--jobs N] [--histories] [--convergence CSV]
                      [--criteria J1,...] [--formats png,pdf]

Each figure is one task; the tasks go to N worker processes (default: one per core this process
may run on), the dearest first so that no worker is left with a long one at the end. The workers
are forked after the results' criteria and parameters are read (a few MB, shared). Each history
is read by the worker that draws it, only the series its figures draw, and after it the worker
gives the freed heap back to the system. Figures are laid out inside their page (tight_layout),
so they are saved without a second rendering to crop them (figure_style.save, crop=False).

Measured on the full study's results (32,000 runs, 32 kept histories, 268 files) on 2 cores:
40 s and a peak of 335 MB over the process tree (bench/bench_report.py), against 1 min 52 s and
770 MB when the scripts ran one after the other.
"""

import argparse
import ctypes
import gc
import multiprocessing
import os
import sys
import traceback

import figure_style as style
import plot_convergence
import plot_delay_tolerance
import plot_distributions
import plot_history
import plot_parameters
from rths_io import CRITERIA, Results

# Set in the parent before the workers are forked; read by them.
_RESULTS = None
_OPTIONS = None

# Tasks a worker runs before it is replaced (see the module's comment).
TASKS_PER_WORKER = 32


def give_back_memory():
    """Returns the heap's free pages to the system after a task (glibc's malloc_trim): the
    arrays of a history are freed, but the heap they were carved from would stay this process's
    otherwise. Does nothing where the C library has no malloc_trim."""
    gc.collect()
    try:
        ctypes.CDLL(None).malloc_trim(0)
    except (OSError, AttributeError):
        pass


def default_jobs():
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def tasks(results, criteria, histories, convergence):
    """[(cost, kind, argument)]: the report's figures, the dearest first. Costs are rough seconds
    of drawing, measured on the full study: a parameter figure draws every sample in several
    panels, a history draws some 10^5 points per line."""
    out = []
    for c in criteria:
        for stem, m in plot_parameters.figure_stems(results, c).items():
            out.append((3.0, "parameters", (c, m, stem)))
        out.append((2.5, "distributions", c))
    if plot_delay_tolerance.has_tolerance(results):
        out.append((1.5, "delay_tolerance", None))
    if histories:
        out += [(2.0, "history", group) for group in results.histories]
    if convergence:
        out += [(1.0, "convergence", c) for c in ("J2", "J4")]
    return sorted(out, key=lambda t: -t[0])


def draw(task):
    """Draws and writes one task's figures in a worker; returns None, or the error's traceback as
    text (an exception object might not survive the way back to the parent)."""
    _, kind, arg = task
    out, formats = _OPTIONS["out"], _OPTIONS["formats"]
    try:
        if kind == "parameters":
            criterion, motion, stem = arg
            style.save(plot_parameters.scatter_figure(_RESULTS, criterion, motion), out, stem, formats, crop=False)
        elif kind == "distributions":
            for stem, fig in plot_distributions.figures(_RESULTS, arg).items():
                style.save(fig, out, stem, formats, crop=False)
        elif kind == "delay_tolerance":
            for stem, fig in plot_delay_tolerance.figures(_RESULTS).items():
                style.save(fig, out, stem, formats, crop=False)
        elif kind == "history":
            plot_history.save_history(_RESULTS.path, arg, out, formats)
        elif kind == "convergence":
            table = plot_convergence.read_table(_OPTIONS["convergence"])
            style.save(plot_convergence.convergence_figure(table, arg), out, "convergence_" + arg, formats, crop=False)
        return None
    except Exception:  # noqa: BLE001 - reported by the parent with the task's name
        return "%s %s:\n%s" % (kind, arg, traceback.format_exc())
    finally:
        if kind == "history":  # the large arrays; other figures leave little behind
            give_back_memory()


def main(argv=None):
    global _RESULTS, _OPTIONS
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results file written by rths run")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--jobs", type=int, default=default_jobs(), help="worker processes (default: one per core)")
    parser.add_argument("--histories", action="store_true", help="also the kept time histories (if the file has any)")
    parser.add_argument("--convergence", help="convergence table (CSV) for the convergence figures")
    parser.add_argument("--criteria", default=",".join(CRITERIA), help="comma-separated, e.g. J2,J4 (default all)")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be at least 1, not %d" % args.jobs)
    criteria = args.criteria.split(",")
    for c in criteria:
        if c not in CRITERIA:
            parser.error("unknown criterion %r; expected J1..J9" % c)
    _RESULTS = Results(args.results)
    _OPTIONS = {"out": args.out, "formats": args.formats.split(","), "convergence": args.convergence}
    os.makedirs(args.out, exist_ok=True)
    work = tasks(_RESULTS, criteria, args.histories, args.convergence)
    if args.jobs == 1:
        errors = [draw(t) for t in work]
    else:
        context = multiprocessing.get_context("fork")
        with context.Pool(min(args.jobs, len(work)), maxtasksperchild=TASKS_PER_WORKER) as pool:
            errors = pool.map(draw, work, chunksize=1)
    errors = [e for e in errors if e]
    for e in errors:
        sys.stderr.write(e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
