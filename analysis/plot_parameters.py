#!/usr/bin/python3
"""Each criterion against the study's varying plant parameters (as the results file lists them,
with their symbols and units): one figure per
J and motion, one row per controller, one column per parameter; points are samples (coloured by
case), the nominal plant is a black cross; runs that did not finish ok are marked apart.

    plot_parameters.py RESULTS.h5 --out DIR [--criteria J2,J4] [--formats png,pdf]
"""

import sys

import numpy as np

import figure_style as style
from rths_io import CRITERIA, criterion_label


def scatter_figure(results, criterion, motion=None):
    """One motion's figure (the only one when motion is None): rows controllers, columns the
    varying parameters; runs that finished ok are dots coloured by case, force-limited runs
    triangles at their J, diverged or failed runs crosses along the panel's top; the nominal
    plant is a black cross. A row whose values span more than a decade gets a log axis."""
    motion = motion if motion is not None else results.motions[0]
    j = CRITERIA.index(criterion)
    params = [p for p in results.parameter_names if np.ptp(results.parameters[p]) > 0]
    nc = len(results.controllers)
    fig, axes = style.plt.subplots(nc, max(1, len(params)), figsize=(2 * style.COLUMN_WIDTH_IN, 1.5 * nc + 0.7),
                                   squeeze=False, sharey="row")
    counts = {"force_limit": 0, "stopped": 0}
    for ci, c in enumerate(results.controllers):
        row_values = []
        for pi, p in enumerate(params):
            ax = axes[ci][pi]
            x_all = results.parameters[p]
            for ki, k in enumerate(results.cases):
                color = style.COLORS[ki % len(style.COLORS)]
                run = results.runs[(c, k, motion)]
                y, status = run["J"][:, j], run["status"]
                ok = np.isfinite(y) & (status == 0) & ~results.nominal
                ax.scatter(x_all[ok], y[ok], s=3, alpha=0.6, color=color,
                           label="case %s" % k if (ci == 0 and pi == 0) else None,
                           gid="scatter:%s:%s:%s:%s" % (c, k, motion, p))
                limit = np.isfinite(y) & (status == 1)
                ax.plot(x_all[limit], y[limit], color=color, gid="force-limit:%s:%s:%s:%s" % (c, k, motion, p),
                        **style.FORCE_LIMIT_MARKER)
                stopped = status >= 2
                ax.plot(x_all[stopped], [0.96] * int(stopped.sum()), color=color, transform=ax.get_xaxis_transform(),
                        clip_on=False, in_layout=False, gid="stopped:%s:%s:%s:%s" % (c, k, motion, p), **style.STOPPED_MARKER)
                if pi == 0:
                    counts["force_limit"] += int(limit.sum())
                    counts["stopped"] += int(stopped.sum())
                row_values += list(y[ok | limit])
                nom = results.nominal & np.isfinite(y)
                if nom.any():
                    ax.plot(x_all[nom], y[nom], "kx", markersize=4, gid="nominal:%s:%s:%s:%s" % (c, k, motion, p))
            if ci == nc - 1:
                ax.set_xlabel(results.parameter_labels.get(p, p))
            if pi == 0:
                ax.set_ylabel("%s\n%s" % (c, criterion_label(criterion)))
        if params:
            style.log_if_wide(axes[ci][0], row_values)  # shared y: the whole row follows
    handles, labels = axes[0][0].get_legend_handles_labels() if params else ([], [])
    style.add_not_ok_entries(handles, labels, counts["force_limit"], counts["stopped"])
    fig.suptitle("%s against the plant parameters, %s (x: nominal)" % (criterion, motion))
    if handles:
        style.figure_legend(fig, handles, labels, markerscale=2)
    else:
        fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def figure_stems(results, criterion):
    """{file stem: motion}: parameters_J4 for a study of one motion, parameters_J4_<motion> each
    otherwise."""
    if len(results.motions) == 1:
        return {"parameters_" + criterion: results.motions[0]}
    return {"parameters_%s_%s" % (criterion, m): m for m in results.motions}


def figures(results, criterion):
    """{file stem: figure} (figure_stems)."""
    return {stem: scatter_figure(results, criterion, m) for stem, m in figure_stems(results, criterion).items()}


def main(argv=None):
    return style.per_criterion_main(argv, __doc__, figures)


if __name__ == "__main__":
    sys.exit(main())
