#!/usr/bin/python3
"""Each criterion against the uncertain plant parameters (a3, beta1, beta2, k_e): one figure per
J, one row per controller, one column per parameter; points are samples (all cases and motions,
coloured by case), the nominal plant is a black cross.

    plot_parameters.py RESULTS.h5 --out DIR [--criteria J2,J4] [--formats png,pdf]
"""

import sys

import numpy as np

import figure_style as style
from rths_io import CRITERIA, PARAMETER_LABELS, criterion_label


def scatter_figure(results, criterion):
    j = CRITERIA.index(criterion)
    params = [p for p in results.parameter_names if np.ptp(results.parameters[p]) > 0]
    nc = len(results.controllers)
    fig, axes = style.plt.subplots(nc, max(1, len(params)), figsize=(2 * style.COLUMN_WIDTH_IN, 1.5 * nc + 0.4),
                                   squeeze=False, sharey="row")
    for ci, c in enumerate(results.controllers):
        for pi, p in enumerate(params):
            ax = axes[ci][pi]
            x_all = results.parameters[p]
            for ki, k in enumerate(results.cases):
                for m in results.motions:
                    y = results.runs[(c, k, m)]["J"][:, j]
                    ok = np.isfinite(y) & ~results.nominal
                    ax.scatter(x_all[ok], y[ok], s=3, alpha=0.6, color=style.COLORS[ki % len(style.COLORS)],
                               label="case %s" % k if (pi == 0 and m == results.motions[0]) else None,
                               gid="scatter:%s:%s:%s:%s" % (c, k, m, p))
                    nom = results.nominal & np.isfinite(y)
                    if nom.any():
                        ax.plot(x_all[nom], y[nom], "kx", markersize=4, gid="nominal:%s:%s:%s:%s" % (c, k, m, p))
            if ci == nc - 1:
                ax.set_xlabel(PARAMETER_LABELS.get(p, p))
            if pi == 0:
                ax.set_ylabel("%s\n%s" % (c, criterion_label(criterion)))
    if params:
        axes[0][0].legend(loc="best", markerscale=2)
    fig.suptitle("%s against the plant parameters (x: nominal)" % criterion)
    fig.tight_layout()
    return fig


def main(argv=None):
    return style.per_criterion_main(argv, __doc__, lambda r, c: {"parameters_" + c: scatter_figure(r, c)})


if __name__ == "__main__":
    sys.exit(main())
