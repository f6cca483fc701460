#!/usr/bin/python3
"""Distributions of J1-J9 over a campaign's samples: per criterion, box plots per controller for
every case (one panel per motion), and empirical CDFs; the nominal plant's value is marked
(diamond on the boxes, dashed line on the CDFs). Runs that did not finish ok are drawn apart
(force limit: triangles; diverged or error: crosses) and counted.

    plot_distributions.py RESULTS.h5 --out DIR [--criteria J2,J4] [--formats png,pdf]
"""

import sys

import numpy as np

import figure_style as style
from rths_io import criterion_label


def box_figure(results, criterion):
    """Box plots of the runs that finished ok: one panel per motion, one group per case, one box
    per controller. Runs that reached the force limit are triangles at their J, runs that
    diverged or stopped with an error are crosses along the panel's top (they have no J); the
    legend counts both. A panel whose values span more than a decade gets a log axis."""
    motions = results.motions
    fig, axes = style.panel_grid(len(motions), height_in=2.1)
    nc = len(results.controllers)
    width = 0.8 / nc
    totals = {"force_limit": 0, "stopped": 0}
    for ax, m in zip(axes, motions):
        panel_values = []
        for ci, c in enumerate(results.controllers):
            color = style.COLORS[ci % len(style.COLORS)]
            data, nominal, positions = [], [], []
            limit_x, limit_y, stopped_x = [], [], []
            for ki, k in enumerate(results.cases):
                split = results.split_by_status(c, k, m, criterion)
                _, nom = results.values(c, k, m, criterion)
                x = ki + (ci - (nc - 1) / 2) * width
                data.append(split["ok"] if len(split["ok"]) else [np.nan])
                nominal.append(nom)
                positions.append(x)
                limit_x += [x] * len(split["force_limit"])
                limit_y += list(split["force_limit"])
                stopped_x += [x] * split["stopped"]
                panel_values += list(split["ok"]) + list(split["force_limit"])
            ax.boxplot(data, positions=positions, widths=width * 0.85, patch_artist=True, showfliers=True,
                       boxprops={"facecolor": color, "alpha": 0.35, "edgecolor": color},
                       medianprops={"color": color}, whiskerprops={"color": color}, capprops={"color": color},
                       flierprops={"markeredgecolor": color, "markersize": 2})
            nom_x = [p for p, n in zip(positions, nominal) if n is not None]
            nom_y = [n for n in nominal if n is not None]
            ax.plot(nom_x, nom_y, linestyle="none", marker="D", markersize=3, color=color,
                    label=c + " (nominal: \u25c6)" if ax is axes[0] else None, gid="nominal:%s:%s" % (c, m))
            ax.plot(limit_x, limit_y, color=color, gid="force-limit:%s:%s" % (c, m), **style.FORCE_LIMIT_MARKER)
            ax.plot(stopped_x, [0.96] * len(stopped_x), color=color, transform=ax.get_xaxis_transform(),
                    clip_on=False, in_layout=False, gid="stopped:%s:%s" % (c, m), **style.STOPPED_MARKER)
            totals["force_limit"] += len(limit_x)
            totals["stopped"] += len(stopped_x)
        style.log_if_wide(ax, panel_values)
        ax.set_xticks(range(len(results.cases)))
        ax.set_xticklabels(["case %s" % k for k in results.cases])
        ax.set_xlim(-0.6, len(results.cases) - 0.4)
        ax.set_title(m)
        ax.set_ylabel(criterion_label(criterion))
    handles, labels = axes[0].get_legend_handles_labels()
    style.add_not_ok_entries(handles, labels, totals["force_limit"], totals["stopped"])
    fig.suptitle("%s over %d samples; boxes: runs that finished ok" % (criterion, len(results.nominal)))
    style.figure_legend(fig, handles, labels)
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


def figures(results, criterion):
    """{file stem: figure}: box_<J> and ecdf_<J>."""
    return {"box_" + criterion: box_figure(results, criterion), "ecdf_" + criterion: ecdf_figure(results, criterion)}


def main(argv=None):
    return style.per_criterion_main(argv, __doc__, figures)


if __name__ == "__main__":
    sys.exit(main())
