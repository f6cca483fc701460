#!/usr/bin/python3
"""The delay each run tolerates, by simulation (delay_tolerance_ms, [stability] delay_tolerance =
true; docs/model.md section 13), beside its linearised delay_margin_ms: per controller, one panel
per case, the empirical CDFs over the study's runs (every motion) of both. A run not ok without
added delay sits at -1 tick; a run ok at the search's cap at the cap (marked in the legend).

    plot_delay_tolerance.py RESULTS.h5 --out DIR [--formats png,pdf]
"""

import argparse
import sys

import numpy as np

import figure_style as style
from rths_io import Results


def has_tolerance(results):
    return any(np.isfinite(r["delay_tolerance_ms"]).any() for r in results.runs.values() if "delay_tolerance_ms" in r)


def values(results, controller, case):
    """(tolerances, margins, capped) over every motion's runs done of controller and case."""
    tol, margin, capped = [], [], 0
    for m in results.motions:
        r = results.runs[(controller, case, m)]
        done = r["status"] >= 0
        t = r["delay_tolerance_ms"][done]
        tol.append(t[np.isfinite(t)])
        margin.append(r["delay_margin_ms"][done])
        capped += int(np.count_nonzero(r["delay_tolerance_capped"][done]))
    return np.concatenate(tol), np.concatenate(margin), capped


def ecdf(ax, v, **kw):
    v = np.sort(v[np.isfinite(v)])
    if len(v):
        ax.step(v, np.arange(1, len(v) + 1) / len(v), where="post", **kw)


def tolerance_figure(results, controller):
    fig, axes = style.panel_grid(len(results.cases), height_in=2.1)
    for ax, k in zip(axes, results.cases):
        tol, margin, capped = values(results, controller, k)
        ecdf(ax, tol, color=style.COLORS[0], label="delay_tolerance_ms (simulated)" +
             (", %d at the cap" % capped if capped else ""))
        ecdf(ax, margin, color=style.COLORS[1], linestyle="--", label="delay_margin_ms (linearised)")
        ax.set_title("%s, case %s" % (controller, k))
        ax.set_xlabel("added command delay (ms)")
        ax.set_ylabel("share of runs")
        ax.legend(loc="lower right", fontsize="small")
    return fig


def figures(results):
    """{stem: figure}: delay_tolerance_<c> per controller index c; none without tolerances."""
    if not has_tolerance(results):
        return {}
    return {"delay_tolerance_%d" % i: tolerance_figure(results, c) for i, c in enumerate(results.controllers)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", help="an rths results file")
    parser.add_argument("--out", required=True, help="folder for the figures")
    parser.add_argument("--formats", default="png,pdf", help="comma-separated, e.g. png,pdf")
    args = parser.parse_args(argv)
    results = Results(args.results)
    made = figures(results)
    if not made:
        print("plot_delay_tolerance.py: %s has no delay_tolerance_ms (run its study with [stability] "
              "delay_tolerance = true)" % args.results, file=sys.stderr)
        return 1
    for stem, fig in made.items():
        style.save(fig, args.out, stem, args.formats.split(","))
    return 0


if __name__ == "__main__":
    sys.exit(main())
