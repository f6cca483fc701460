#!/usr/bin/python3
"""One run's time histories: the floor displacements of the RTHS against the reference
structure; tracking (target x_d against measured x_m, and their error); and, for SMC, the
adjusted command u against the actual command y_gc, and the compact error E inside the boundary
layer +-Phi.

    plot_history.py HISTORY.h5 --out DIR                       (from rths simulate --history)
    plot_history.py RESULTS.h5 --run histories/SMC/case1/el-centro/sample_0 --out DIR
    plot_history.py RESULTS.h5 --all --out DIR                 (every kept history)
"""

import argparse
import os
import sys

import numpy as np

import figure_style as style
from rths_io import History, Results


# A line of a history is drawn from the smallest and the largest value in each of this many equal
# stretches of its samples (and the first and last sample): at most 2 * ENVELOPE_BINS + 2 points
# where a 50 s record has 2 * 10^5. A figure at a column's width is some 700 pixels wide, so the
# drawn line covers the same pixels, peaks included, and a PDF stays small and fast to draw.
ENVELOPE_BINS = 2000


def envelope(t, y, bins=ENVELOPE_BINS):
    """(t, y) reduced to each bin's minimum and maximum, in time order; unchanged when it has at
    most 2 * bins samples. Bins hold ceil(n / bins) consecutive samples."""
    t, y = np.asarray(t), np.asarray(y)
    n = len(y)
    if n <= 2 * bins:
        return t, y
    width = -(-n // bins)
    used = -(-n // width)
    padded = np.concatenate([y, np.full(used * width - n, y[-1])]).reshape(used, width)  # last value repeated
    start = np.arange(used) * width
    lowest = np.minimum(start + padded.argmin(axis=1), n - 1)
    highest = np.minimum(start + padded.argmax(axis=1), n - 1)
    keep = np.unique(np.concatenate([[0, n - 1], lowest, highest]))
    return t[keep], y[keep]


def line(ax, t, y, **style_args):
    """ax.plot of a history's envelope (see ENVELOPE_BINS)."""
    return ax.plot(*envelope(t, y), **style_args)


def floors_figure(h):
    fig, axes = style.plt.subplots(3, 1, figsize=(style.COLUMN_WIDTH_IN, 3.6), sharex=True)
    for i, ax in enumerate(axes):
        line(ax, h.t, 1e3 * h.x_ref[i], color="k", label="reference", gid="reference:%d" % (i + 1))
        line(ax, h.t, 1e3 * h.x[i], color=style.COLORS[1], linestyle="--", label="RTHS", gid="rths:%d" % (i + 1))
        ax.set_ylabel("$x_%d$ (mm)" % (i + 1))
    axes[0].legend(loc="upper right")
    axes[0].set_title(h.title)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def tracking_figure(h):
    fig, axes = style.plt.subplots(2, 1, figsize=(style.COLUMN_WIDTH_IN, 2.8), sharex=True)
    line(axes[0], h.t, 1e3 * h.x[0], color="k", label="target $x_d$", gid="target")
    line(axes[0], h.t, 1e3 * h.x_m, color=style.COLORS[0], linestyle="--", label="measured $x_m$", gid="measured")
    axes[0].set_ylabel("displacement (mm)")
    axes[0].legend(loc="upper right")
    axes[0].set_title(h.title)
    line(axes[1], h.t, 1e3 * (h.x_m - h.x[0]), color=style.COLORS[1], gid="error")
    axes[1].set_ylabel("$x_m - x_d$ (mm)")
    axes[1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def strongest_window(h, half_width_s=1.5):
    """The time window of +-half_width_s around the peak target displacement."""
    t_peak = h.t[int(np.argmax(np.abs(h.x[0])))]
    return max(h.t[0], t_peak - half_width_s), min(h.t[-1], t_peak + half_width_s)


def smc_figure(h, window=None):
    """For controllers that log u, e and phi (SMC): u, y_gc, and E inside +-Phi, over `window`
    (default: 3 s around the peak target displacement)."""
    t0, t1 = window if window else strongest_window(h)
    sel = (h.t >= t0) & (h.t <= t1)
    t = h.t[sel]
    fig, axes = style.plt.subplots(3, 1, figsize=(style.COLUMN_WIDTH_IN, 3.6), sharex=True)
    line(axes[0], t, h.signals["u"][sel], color=style.COLORS[0], gid="u")
    axes[0].set_ylabel("$u$ (m/s$^2$)")
    axes[0].set_title("%s:\nadjusted and actual command" % h.title)
    line(axes[1], t, 1e3 * h.y_gc[sel], color=style.COLORS[1], gid="y_gc")
    axes[1].set_ylabel("$y_{gc}$ (mm)")
    line(axes[2], t, h.signals["e"][sel], color="k", label="$E$", gid="E")
    line(axes[2], t, h.signals["phi"][sel], color=style.COLORS[2], linestyle=":", label=r"$\pm\Phi$", gid="phi")
    line(axes[2], t, -h.signals["phi"][sel], color=style.COLORS[2], linestyle=":", gid="-phi")
    axes[2].set_ylabel("$E$, $\\Phi$ (m/s)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(loc="upper right")
    fig.tight_layout()
    return fig


def figure_makers(h, window=None):
    """{name: function drawing that figure}: floors and tracking, and smc for controllers that log
    u, e and phi."""
    out = {"floors": lambda: floors_figure(h), "tracking": lambda: tracking_figure(h)}
    if all(k in h.signals for k in ("u", "e", "phi")):
        out["smc"] = lambda: smc_figure(h, window)
    return out


def figures(h, window=None):
    """{name: figure} of figure_makers, all drawn."""
    return {name: make() for name, make in figure_makers(h, window).items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("file", help="history file (rths simulate --history) or results file")
    parser.add_argument("--run", help="with a results file: the group of one kept history")
    parser.add_argument("--all", action="store_true", help="with a results file: every kept history")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    parser.add_argument("--window", help="T0,T1 in s for the SMC panel (default: 3 s around the peak target)")
    args = parser.parse_args(argv)
    formats = args.formats.split(",")
    window = tuple(float(v) for v in args.window.split(",")) if args.window else None
    if args.all:
        groups = Results(args.file).histories
        if not groups:
            parser.error("%s keeps no time histories (set [histories] keep in the study)" % args.file)
    else:
        groups = [args.run]
    for group in groups:
        save_history(args.file, group, args.out, formats, window)
    return 0


def save_history(path, group, out_dir, formats, window=None):
    """Draws and writes one run's figures: <stem>_floors, _tracking (and _smc), where the stem is
    the group path without "histories/" (controller_case_motion_sample_i), or the history file's
    name."""
    h = History(path, group)
    stem = group.replace("histories/", "").replace("/", "_") if group else os.path.splitext(os.path.basename(path))[0]
    for name, make in figure_makers(h, window).items():  # one figure at a time: one in memory
        style.save(make(), out_dir, "%s_%s" % (stem, name), formats, crop=False)


if __name__ == "__main__":
    sys.exit(main())
