#!/usr/bin/python3
"""Figures of a reliability file (rths reliability): the probability of failure per controller
with its uncertainty on a log axis (subset: P_f (1 +- 2 CoV); Monte Carlo: the exact 95 %
interval; a probability below the last level's bound drawn as that bound with a down arrow); for
subset simulation, each estimate's levels over the two parameters its chains moved most (the
points of every level, coloured by level, with the thresholds in the legend); for FORM and the
worst case, the design or worst point in standard normal coordinates.

    plot_reliability.py REL.h5 --out DIR [--formats png,pdf] [--max-level-figures 12]
"""

import argparse
import sys

import h5py
import numpy as np

import figure_style as style


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Reliability:
    def __init__(self, path):
        with h5py.File(path, "r") as f:
            if text(f.attrs.get("format", "")) != "rths-reliability":
                raise SystemExit("%s: not an rths reliability file" % path)
            self.study = text(f.attrs["study_name"])
            self.method = text(f.attrs["method"])
            self.names = [text(n) for n in f["index/parameter_names"][()]]
            self.failure = [text(n) for n in f["index/failure"][()]]
            e = f["estimates"]
            self.controller = [text(x) for x in e["controller"][()]]
            self.case = [text(x) for x in e["case"][()]]
            self.motion = [text(x) for x in e["motion"][()]]
            self.p = e["failure_probability"][()]
            self.cov = e["cov"][()]
            self.low = e["ci95_low"][()]
            self.high = e["ci95_high"][()]
            self.point_u = e["point_u"][()].reshape(len(self.p), len(self.names))
            self.levels = []
            for i in range(len(self.p)):
                g = f.get("levels/estimate_%d" % i)
                if g is None:
                    self.levels.append(None)
                    continue
                count = len(g["threshold"][()])
                self.levels.append({"threshold": g["threshold"][()],
                                    "u": [g["u_%d" % j][()] for j in range(count)],
                                    "g": [g["g_%d" % j][()] for j in range(count)]})

    def label(self, i):
        return "%s, case %s, %s" % (self.controller[i], self.case[i], self.motion[i])

    def bound(self, i):
        """Below the last level's event when a subset estimate found no failure, else None."""
        lv = self.levels[i]
        if self.p[i] != 0 or lv is None or len(lv["threshold"]) < 2:
            return None
        p = 1.0
        for j in range(len(lv["threshold"]) - 1):
            p *= np.mean(lv["g"][j] <= lv["threshold"][j])
        return p


def probability_figure(r):
    controllers = list(dict.fromkeys(r.controller))
    groups = list(dict.fromkeys(zip(r.case, r.motion)))
    fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN * 1.4, 2.6))
    width = 0.8 / max(1, len(controllers))
    for c, name in enumerate(controllers):
        xs, ps, lo, hi, bx, bp = [], [], [], [], [], []
        for i in range(len(r.p)):
            if r.controller[i] != name:
                continue
            x = groups.index((r.case[i], r.motion[i])) + (c - (len(controllers) - 1) / 2) * width
            b = r.bound(i)
            if b is not None:
                bx.append(x)
                bp.append(b)
                continue
            if not (r.p[i] > 0):
                continue
            if np.isfinite(r.low[i]):
                low, high = r.low[i], r.high[i]
            elif np.isfinite(r.cov[i]):
                low, high = r.p[i] * max(1e-3, 1 - 2 * r.cov[i]), r.p[i] * (1 + 2 * r.cov[i])
            else:
                low = high = r.p[i]
            xs.append(x)
            ps.append(r.p[i])
            lo.append(r.p[i] - max(low, 1e-300))
            hi.append(high - r.p[i])
        color = style.COLORS[c % len(style.COLORS)]
        if xs:
            bars = ax.errorbar(xs, ps, yerr=[lo, hi], fmt="o", markersize=4, capsize=2, color=color, label=name)
            bars.lines[0].set_gid("estimate:%s" % name)  # the estimates themselves (not the caps)
        if bx:
            ax.plot(bx, bp, "v", markersize=5, color=color, mfc="none", gid="bound:%s" % name,
                    label="%s: below (none found)" % name)
    ax.set_yscale("log")
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(["case %s\n%s" % g for g in groups])
    ax.set_ylabel("probability of failure")
    ax.set_title("%s: P_f by %s; failure = %s" % (r.study, r.method, " or ".join(r.failure)))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.3), ncol=3, frameon=False)
    fig.tight_layout()
    return fig


def levels_figure(r, i):
    lv = r.levels[i]
    last = lv["u"][-1]
    # The two parameters along which the chains moved most from the origin.
    moved = np.abs(np.mean(last, axis=0))
    a, b = (np.argsort(-moved)[:2] if len(r.names) > 1 else (0, 0))
    fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN, 3.0))
    for j, (u, t) in enumerate(zip(lv["u"], lv["threshold"])):
        ax.plot(u[:, a], u[:, b], ".", markersize=2, color=style.COLORS[j % len(style.COLORS)],
                label="level %d, b = %.3g" % (j, t), gid="level:%d" % j)
    ax.set_xlabel("u (%s)" % r.names[a])
    ax.set_ylabel("u (%s)" % r.names[b])
    ax.set_title("%s: subset levels" % r.label(i))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    fig.tight_layout()
    return fig


def points_figure(r):
    rows = [i for i in range(len(r.p)) if np.isfinite(r.point_u[i]).all()]
    fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN, 2.4))
    width = 0.8 / max(1, len(rows))
    for k, i in enumerate(rows):
        ax.bar(np.arange(len(r.names)) + (k - (len(rows) - 1) / 2) * width, r.point_u[i], width,
               color=style.COLORS[k % len(style.COLORS)], label=r.label(i), gid="point:%d" % i)
    ax.set_xticks(range(len(r.names)))
    ax.set_xticklabels(r.names)
    ax.set_ylabel("u (standard normal)")
    ax.set_title("%s: %s points" % (r.study, "design" if r.method == "form" else "worst"))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    fig.tight_layout()
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("reliability", help="reliability file written by rths reliability")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    parser.add_argument("--max-level-figures", type=int, default=12, help="subset level figures at most")
    args = parser.parse_args(argv)
    r = Reliability(args.reliability)
    formats = args.formats.split(",")
    style.save(probability_figure(r), args.out, "reliability_probability", formats)
    drawn = 0
    for i in range(len(r.p)):
        if r.levels[i] is not None and drawn < args.max_level_figures:
            style.save(levels_figure(r, i), args.out, "reliability_levels_%d" % i, formats)
            drawn += 1
    if np.isfinite(r.point_u).all(axis=1).any():
        style.save(points_figure(r), args.out, "reliability_points", formats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
