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


def floors_figure(h):
    fig, axes = style.plt.subplots(3, 1, figsize=(style.COLUMN_WIDTH_IN, 3.6), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(h.t, 1e3 * h.x_ref[i], color="k", label="reference", gid="reference:%d" % (i + 1))
        ax.plot(h.t, 1e3 * h.x[i], color=style.COLORS[1], linestyle="--", label="RTHS", gid="rths:%d" % (i + 1))
        ax.set_ylabel("$x_%d$ (mm)" % (i + 1))
    axes[0].legend(loc="upper right")
    axes[0].set_title(h.title)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def tracking_figure(h):
    fig, axes = style.plt.subplots(2, 1, figsize=(style.COLUMN_WIDTH_IN, 2.8), sharex=True)
    axes[0].plot(h.t, 1e3 * h.x[0], color="k", label="target $x_d$", gid="target")
    axes[0].plot(h.t, 1e3 * h.x_m, color=style.COLORS[0], linestyle="--", label="measured $x_m$", gid="measured")
    axes[0].set_ylabel("displacement (mm)")
    axes[0].legend(loc="upper right")
    axes[0].set_title(h.title)
    axes[1].plot(h.t, 1e3 * (h.x_m - h.x[0]), color=style.COLORS[1], gid="error")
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
    axes[0].plot(t, h.signals["u"][sel], color=style.COLORS[0], gid="u")
    axes[0].set_ylabel("$u$ (m/s$^2$)")
    axes[0].set_title("%s: adjusted and actual command" % h.title)
    axes[1].plot(t, 1e3 * h.y_gc[sel], color=style.COLORS[1], gid="y_gc")
    axes[1].set_ylabel("$y_{gc}$ (mm)")
    axes[2].plot(t, h.signals["e"][sel], color="k", label="$E$", gid="E")
    axes[2].plot(t, h.signals["phi"][sel], color=style.COLORS[2], linestyle=":", label=r"$\pm\Phi$", gid="phi")
    axes[2].plot(t, -h.signals["phi"][sel], color=style.COLORS[2], linestyle=":", gid="-phi")
    axes[2].set_ylabel("$E$, $\\Phi$ (m/s)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(loc="upper right")
    fig.tight_layout()
    return fig


def figures(h, window=None):
    out = {"floors": floors_figure(h), "tracking": tracking_figure(h)}
    if all(k in h.signals for k in ("u", "e", "phi")):
        out["smc"] = smc_figure(h, window)
    return out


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
        h = History(args.file, group)
        stem = group.replace("histories/", "").replace("/", "_") if group else os.path.splitext(os.path.basename(args.file))[0]
        for name, fig in figures(h, window).items():
            style.save(fig, args.out, "%s_%s" % (stem, name), formats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
