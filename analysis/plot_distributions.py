#!/usr/bin/python3
"""Distributions of J1-J9 over a campaign's samples: per criterion, box plots per controller for
every case and motion, and empirical CDFs; the nominal plant's value is marked (diamond on the
boxes, dashed line on the CDFs).

    plot_distributions.py RESULTS.h5 --out DIR [--criteria J2,J4] [--formats png,pdf]
"""

import sys

import numpy as np

import figure_style as style
from rths_io import criterion_label


def box_figure(results, criterion):
    """Box plots: one group per (case, motion), one box per controller."""
    groups = [(k, m) for k in results.cases for m in results.motions]
    nc = len(results.controllers)
    fig, ax = style.plt.subplots(figsize=(style.COLUMN_WIDTH_IN * (1 if len(groups) <= 4 else 2), 2.4))
    width = 0.8 / nc
    for ci, c in enumerate(results.controllers):
        data, nominal, positions = [], [], []
        for gi, (k, m) in enumerate(groups):
            values, nom = results.values(c, k, m, criterion)
            data.append(values if len(values) else [np.nan])
            nominal.append(nom)
            positions.append(gi + (ci - (nc - 1) / 2) * width)
        color = style.COLORS[ci % len(style.COLORS)]
        ax.boxplot(data, positions=positions, widths=width * 0.85, patch_artist=True, showfliers=True,
                   boxprops={"facecolor": color, "alpha": 0.35, "edgecolor": color},
                   medianprops={"color": color}, whiskerprops={"color": color}, capprops={"color": color},
                   flierprops={"markeredgecolor": color, "markersize": 2})
        nom_x = [p for p, n in zip(positions, nominal) if n is not None]
        nom_y = [n for n in nominal if n is not None]
        ax.plot(nom_x, nom_y, linestyle="none", marker="D", markersize=3, color=color, label=c + " (nominal: \u25c6)",
                gid="nominal:" + c)
    ax.set_xticks(range(len(groups)))
    labels = ["case %s" % k if len(results.motions) == 1 else "%s\n%s" % (k, m) for k, m in groups]
    ax.set_xticklabels(labels)
    ax.set_ylabel(criterion_label(criterion))
    ax.set_title("%s over %d samples" % (criterion, len(results.nominal)))
    ax.legend(loc="best")
    return fig


def ecdf_figure(results, criterion):
    """Empirical CDFs, one panel per (case, motion), one line per controller."""
    groups = [(k, m) for k in results.cases for m in results.motions]
    cols = min(len(groups), 2)
    rows = (len(groups) + cols - 1) // cols
    fig, axes = style.plt.subplots(rows, cols, figsize=(style.COLUMN_WIDTH_IN * (cols / 1.5 + 0.5), 1.7 * rows),
                                   squeeze=False, sharey=True)
    for gi, (k, m) in enumerate(groups):
        ax = axes[gi // cols][gi % cols]
        for ci, c in enumerate(results.controllers):
            values, nom = results.values(c, k, m, criterion)
            x = np.sort(values)
            y = np.arange(1, len(x) + 1) / len(x) if len(x) else x
            color = style.COLORS[ci % len(style.COLORS)]
            ax.step(x, y, where="post", color=color, label=c, gid="ecdf:%s:%s:%s" % (c, k, m))
            if nom is not None:
                ax.axvline(nom, color=color, linestyle="--", linewidth=0.8, gid="nominal:%s:%s:%s" % (c, k, m))
        ax.set_title("case %s, %s" % (k, m))
        ax.set_xlabel(criterion_label(criterion))
        if gi % cols == 0:
            ax.set_ylabel("empirical CDF")
    for gi in range(len(groups), rows * cols):
        axes[gi // cols][gi % cols].set_visible(False)
    axes[0][0].legend(loc="lower right")
    fig.tight_layout()
    return fig


def main(argv=None):
    return style.per_criterion_main(argv, __doc__, lambda r, c: {"box_" + c: box_figure(r, c),
                                                                  "ecdf_" + c: ecdf_figure(r, c)})


if __name__ == "__main__":
    sys.exit(main())
