#!/usr/bin/python3
"""Figures of a tuning file (rths tune): the objective against the evaluation number (global and
local stages, infeasible sets marked, the running best), and the evaluated parameter sets over
the parameter plane (one panel per pair of parameters; colour = objective, x = infeasible, star =
best, square = the study's original values).

    plot_tune.py TUNE.h5 --out DIR [--formats png,pdf]
"""

import argparse
import itertools
import sys

import h5py
import numpy as np

import figure_style as style


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Tuning:
    def __init__(self, path):
        with h5py.File(path, "r") as f:
            if text(f.attrs.get("format", "")) != "rths-tune":
                raise SystemExit("%s: not an rths tuning file" % path)
            self.objective_text = text(f.attrs["objective"])
            self.controller = text(f.attrs["controller"])
            self.best = int(f.attrs["best_evaluation"])
            p = f["parameters"]
            self.names = [text(n) for n in p["names"][()]]
            self.lower = p["lower"][()]
            self.upper = p["upper"][()]
            self.original = p["original"][()]
            self.log = p["log"][()].astype(bool)
            e = f["evaluations"]
            self.x = e["parameters"][()].reshape(-1, len(self.names))
            self.objective = e["objective"][()]
            self.feasible = e["feasible"][()].astype(bool)
            self.stage = e["stage"][()]


def objective_figure(t):
    fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN, 2.4))
    n = np.arange(len(t.objective))
    for stage, name, color in ((0, "global", style.COLORS[0]), (1, "local", style.COLORS[2])):
        ok = t.feasible & (t.stage == stage)
        if ok.any():
            ax.plot(n[ok], t.objective[ok], "o", markersize=3, color=color, label="%s (%d)" % (name, ok.sum()),
                    gid="feasible:%s" % name)
    bad = ~t.feasible & np.isfinite(t.objective)
    if bad.any():
        ax.plot(n[bad], t.objective[bad], "x", markersize=4, color=style.COLORS[1],
                label="infeasible (%d; objective over the ok runs)" % (~t.feasible).sum(), gid="infeasible")
    best = np.where(t.feasible, t.objective, np.inf)
    running = np.minimum.accumulate(best)
    if np.isfinite(running).any():
        ax.step(n, np.where(np.isfinite(running), running, np.nan), where="post", color="k", label="best so far",
                gid="running-best")
    values = t.objective[np.isfinite(t.objective)]
    if values.size and values.min() > 0 and values.max() / values.min() > 10:
        ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel(t.objective_text)
    ax.set_title("%s: %s by evaluation" % (t.controller, t.objective_text))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.32), ncol=2, frameon=False)  # below: no data hidden
    fig.tight_layout()
    return fig


def plane_figure(t):
    pairs = list(itertools.combinations(range(len(t.names)), 2))
    if not pairs:  # one parameter: the objective against it
        fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN, 2.4))
        ok = t.feasible
        ax.plot(t.x[ok, 0], t.objective[ok], "o", markersize=3, color=style.COLORS[0], label="feasible")
        ax.plot(t.x[~ok, 0], t.objective[~ok], "x", markersize=4, color=style.COLORS[1], label="infeasible")
        ax.plot(t.x[t.best, 0], t.objective[t.best], "*", markersize=10, color="k", label="best")
        if t.log[0]:
            ax.set_xscale("log")
        ax.set_xlabel(t.names[0])
        ax.set_ylabel(t.objective_text)
        ax.legend(loc="best")
        fig.tight_layout()
        return fig
    cols = min(3, len(pairs))
    rows = (len(pairs) + cols - 1) // cols
    fig, axes = style.plt.subplots(rows, cols, figsize=(style.COLUMN_WIDTH_IN * min(cols, 2), 2.8 * rows),
                                   squeeze=False)
    ok = t.feasible & np.isfinite(t.objective)
    for k, (i, j) in enumerate(pairs):
        ax = axes[k // cols][k % cols]
        sc = ax.scatter(t.x[ok, i], t.x[ok, j], c=t.objective[ok], s=10, cmap="viridis", gid="feasible")
        ax.plot(t.x[~t.feasible, i], t.x[~t.feasible, j], "x", markersize=4, color=style.COLORS[1],
                label="infeasible (%d)" % (~t.feasible).sum(), gid="infeasible")
        ax.plot(t.x[t.best, i], t.x[t.best, j], "*", markersize=11, color="k", label="best", gid="best")
        ax.plot(t.original[i], t.original[j], "s", markersize=5, mfc="none", color="k", label="original",
                gid="original")
        ax.set_xlim(t.lower[i], t.upper[i])
        ax.set_ylim(t.lower[j], t.upper[j])
        if t.log[i]:
            ax.set_xscale("log")
        if t.log[j]:
            ax.set_yscale("log")
        ax.set_xlabel(t.names[i])
        ax.set_ylabel(t.names[j])
        if ok.any():
            fig.colorbar(sc, ax=ax, label=t.objective_text)
        if k == 0:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=3, frameon=False)
    for k in range(len(pairs), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    fig.suptitle("%s: evaluated parameter sets" % t.controller)
    fig.tight_layout()
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("tuning", help="tuning file written by rths tune")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    args = parser.parse_args(argv)
    t = Tuning(args.tuning)
    formats = args.formats.split(",")
    style.save(objective_figure(t), args.out, "tune_objective", formats)
    style.save(plane_figure(t), args.out, "tune_parameters", formats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
