#!/usr/bin/python3
"""Convergence of the Monte Carlo means: for each criterion in a convergence table (written by
`rths report` as convergence.csv, or `rths summary --convergence J --format csv`), the 95 % CI
half-width of the running mean against the number of samples n, one panel per motion, one line
per controller and case (log-log axes; the 1/sqrt(n) slope drawn for reference).

    plot_convergence.py CONVERGENCE.csv --out DIR [--criteria J2,J4] [--formats png,pdf]
"""

import argparse
import csv
import sys

import numpy as np

import figure_style as style
from rths_io import criterion_label


def read_table(path):
    """{(controller, case, motion, J): (n array, mean array, half-width array)} from the CSV."""
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            key = (r["controller"], r["case"], r["motion"], r["J"])
            rows.setdefault(key, []).append((int(r["n"]), float(r["mean"]), float(r["CI95 half-width"])))
    return {k: tuple(np.array(c) for c in zip(*v)) for k, v in rows.items()}


def convergence_figure(table, criterion):
    keys = [k for k in table if k[3] == criterion]
    motions = sorted({k[2] for k in keys}, key=[k[2] for k in keys].index)
    controllers = sorted({k[0] for k in keys}, key=[k[0] for k in keys].index)
    fig, axes = style.panel_grid(len(motions), height_in=2.0)
    styles = ["-", "--", ":", "-."]
    for ax, m in zip(axes, motions):
        cases = sorted({k[1] for k in keys if k[2] == m}, key=[k[1] for k in keys].index)
        n_max = 1
        for ci, c in enumerate(controllers):
            for ki, k in enumerate(cases):
                n, _, half = table[(c, k, m, criterion)]
                ok = np.isfinite(half) & (half > 0)
                ax.plot(n[ok], half[ok], color=style.COLORS[ci % len(style.COLORS)], linestyle=styles[ki % len(styles)],
                        marker="o", markersize=2, label="%s, case %s" % (c, k) if ax is axes[0] else None,
                        gid="convergence:%s:%s:%s:%s" % (c, k, m, criterion))
                n_max = max(n_max, int(n.max()) if len(n) else 1)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_title(m)
        ax.set_xlabel("samples n")
        ax.set_ylabel("CI95 half-width of the mean\n%s" % criterion_label(criterion))
        # Reference slope n^(-1/2) through the panel's first line's first point.
        lines = [l for l in ax.get_lines() if len(l.get_xdata())]
        if lines:
            x0, y0 = lines[0].get_xdata()[0], lines[0].get_ydata()[0]
            xs = np.array([x0, n_max])
            ax.plot(xs, y0 * np.sqrt(x0 / xs), color="0.5", linewidth=0.8, label="$n^{-1/2}$" if ax is axes[0] else None)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.suptitle("Convergence of the mean of %s" % criterion)
    style.figure_legend(fig, handles, labels)
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table", help="convergence table (CSV)")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--criteria", default="J2,J4", help="comma-separated, e.g. J2,J4 (default J2,J4)")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    args = parser.parse_args(argv)
    table = read_table(args.table)
    if not table:
        parser.error("%s holds no convergence rows" % args.table)
    for criterion in args.criteria.split(","):
        style.save(convergence_figure(table, criterion), args.out, "convergence_" + criterion, args.formats.split(","),
                   crop=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
