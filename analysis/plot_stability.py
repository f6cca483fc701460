#!/usr/bin/python3
"""Figures of a stability file (rths stability, docs/model.md section 13): per controller and case,
the sampled plants in the plane of the two parameters that move their distance to instability
most (the delay margin, or stability_margin without delay margins; by the absolute Spearman rank
correlation), coloured by it, the unstable ones marked, with the stability boundary drawn where
the binned plants straddle it; and the
distributions of stability_margin and delay_margin_ms per controller (one line per case).

    plot_stability.py STAB.h5 --out DIR [--formats png,pdf] [--max-points 20000]
"""

import argparse

import h5py
import numpy as np

import figure_style as style


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Stability:
    def __init__(self, path):
        with h5py.File(path, "r") as f:
            if text(f.attrs.get("format", "")) != "rths-stability":
                raise SystemExit("%s: not an rths stability file" % path)
            self.study = text(f.attrs["study_name"])
            self.names = [text(n) for n in f["plants/parameter_names"][()]]
            self.units = [text(n) for n in f["plants/parameter_units"][()]]
            self.values = f["plants/values"][()].reshape(-1, len(self.names))
            self.controllers = [text(c) for c in f["index/controllers"][()]]
            self.cases = [text(c) for c in f["index/cases"][()]]
            self.groups = {}
            for c in self.controllers:
                for k in self.cases:
                    g = f["stability/%s/case%s" % (c, k)]
                    self.groups[(c, k)] = {"sigma": g["stability_margin"][()], "delay": g["delay_margin_ms"][()]}


def ranks(x):
    order = np.argsort(x, kind="stable")
    r = np.empty(len(x))
    r[order] = np.arange(len(x))
    return r


def spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    rx -= rx.mean()
    ry -= ry.mean()
    denominator = np.sqrt((rx * rx).sum() * (ry * ry).sum())
    return float((rx * ry).sum() / denominator) if denominator > 0 else 0.0


def grade(g):
    """How far each plant is from instability: the delay margin (ms) where the file has delay
    margins (it vanishes at the boundary), negative stability_margin for unstable plants; else
    stability_margin."""
    sigma, delay = g["sigma"], g["delay"]
    if np.isfinite(delay).mean() < 0.5:
        return sigma, "stability_margin (1/s)"
    out = np.where(sigma <= 0, sigma, np.minimum(delay, 1e3))
    return out, "delay margin (ms); stability_margin where unstable"


def strongest_pair(values, score):
    """The two parameters whose ranks correlate most with the score's (finite values only)."""
    ok = np.isfinite(score)
    if values.shape[1] < 2:
        return 0, 0
    rho = [abs(spearman(values[ok, p], score[ok])) for p in range(values.shape[1])]
    a, b = np.argsort(rho)[::-1][:2]
    return int(a), int(b)


def boundary_figure(s, controller, case, max_points):
    g = s.groups[(controller, case)]
    sigma = g["sigma"]
    score, what = grade(g)
    a, b = strongest_pair(s.values, score)
    ok = np.isfinite(score)
    index = np.flatnonzero(ok)
    unstable = index[sigma[index] <= 0]
    stable = index[sigma[index] > 0]
    if len(stable) > max_points:  # every unstable plant, a deterministic subset of the others
        stable = stable[np.linspace(0, len(stable) - 1, max_points).astype(int)]
    fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN, 3.0))
    x, y = s.values[:, a], s.values[:, b]
    shown = np.concatenate([stable, unstable])
    top = np.nanpercentile(score[ok], 95) if ok.any() else 1.0
    points = ax.scatter(x[shown], y[shown], c=np.clip(score[shown], 0.0, top), s=2, cmap="viridis", vmin=0.0, vmax=top,
                        gid="plants")
    fig.colorbar(points, ax=ax, label=what)
    if len(unstable):
        ax.plot(x[unstable], y[unstable], "x", color="#d1495b", markersize=3, label="unstable (%d)" % len(unstable),
                gid="unstable")
        # The boundary: where the mean grade of a 30 x 30 binning of the plane crosses 0.
        bins = [np.linspace(x[ok].min(), x[ok].max(), 31), np.linspace(y[ok].min(), y[ok].max(), 31)]
        total, _, _ = np.histogram2d(x[ok], y[ok], bins=bins, weights=score[ok])
        count, _, _ = np.histogram2d(x[ok], y[ok], bins=bins)
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(count > 0, total / count, np.nan)
        if np.nanmin(mean) < 0.0 < np.nanmax(mean):
            cx, cy = 0.5 * (bins[0][1:] + bins[0][:-1]), 0.5 * (bins[1][1:] + bins[1][:-1])
            ax.contour(cx, cy, np.ma.masked_invalid(mean).T, levels=[0.0], colors="black", linewidths=0.8)
        ax.legend(loc="upper right", frameon=True)
    ax.set_xlabel("%s (%s)" % (s.names[a], s.units[a]))
    ax.set_ylabel("%s (%s)" % (s.names[b], s.units[b]))
    ax.set_title("%s, case %s: %d of %d plants unstable" % (controller, case, len(unstable), ok.sum()))
    fig.tight_layout()
    return fig


def distributions_figure(s, controller):
    fig, axes = style.plt.subplots(1, 2, figsize=(style.COLUMN_WIDTH_IN * 2, 2.4))
    for i, case in enumerate(s.cases):
        g = s.groups[(controller, case)]
        color = style.COLORS[i % len(style.COLORS)]
        for ax, values, what in ((axes[0], g["sigma"], "stability_margin (1/s)"), (axes[1], g["delay"], "delay_margin_ms (ms)")):
            v = np.sort(values[np.isfinite(values)])
            if len(v):
                ax.step(v, np.arange(1, len(v) + 1) / len(v), where="post", color=color, label="case %s" % case,
                        gid="ecdf:%s:%s" % (what.split()[0], case))
            ax.set_xlabel(what)
            ax.set_ylabel("share of plants")
    axes[0].axvline(0.0, color="black", linewidth=0.6)
    axes[0].set_title("%s: stability margin" % controller)
    axes[1].set_title("%s: delay margin" % controller)
    axes[1].legend(loc="lower right", frameon=True)
    fig.tight_layout()
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("stability", help="stability file written by rths stability")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    parser.add_argument("--max-points", type=int, default=20000, help="stable plants drawn at most per figure")
    args = parser.parse_args(argv)
    s = Stability(args.stability)
    formats = args.formats.split(",")
    for controller in s.controllers:  # named by the entry's label (letters, digits, -, _, ., +)
        for case in s.cases:
            style.save(boundary_figure(s, controller, case, args.max_points), args.out,
                       "stability_boundary_%s_case%s" % (controller, case), formats)
        style.save(distributions_figure(s, controller), args.out, "stability_margins_%s" % controller, formats)


if __name__ == "__main__":
    main()
