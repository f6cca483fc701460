"""Shared figure settings: legible at a paper's column width (3.5 in), PNG and PDF output."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMN_WIDTH_IN = 3.5
COLORS = ["#1b6ca8", "#d1495b", "#2e933c", "#edae49", "#6a4c93", "#00798c", "#5f5f5f", "#9c6b30", "#c45ab3", "#8a9a2b"]

plt.rcParams.update({
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "savefig.bbox": "tight",
})


def save(fig, out_dir, name, formats=("png", "pdf"), crop=True):
    """Writes fig as out_dir/name.<format> for each format; returns the paths.

    crop=True cuts the page to what was drawn (savefig.bbox "tight"), which takes one more
    rendering per format: needed by figures with legends placed outside their axes. A figure that
    lays itself out inside its page (tight_layout with a rect that leaves room for its legend and
    title) passes crop=False and is saved as laid out, about twice as fast."""
    import os

    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for fmt in formats:
        path = os.path.join(out_dir, "%s.%s" % (name, fmt))
        fig.savefig(path, dpi=200, bbox_inches="tight" if crop else fig.bbox_inches)
        paths.append(path)
    plt.close(fig)
    return paths


def per_criterion_main(argv, doc, figures):
    """The command line shared by the per-criterion scripts: RESULTS.h5 --out DIR [--criteria]
    [--formats]; `figures(results, criterion)` returns {file stem: figure}."""
    import argparse

    from rths_io import CRITERIA, Results

    parser = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results file written by rths run")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--criteria", default=",".join(CRITERIA), help="comma-separated, e.g. J2,J4 (default all)")
    parser.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    args = parser.parse_args(argv)
    results = Results(args.results)
    for criterion in args.criteria.split(","):
        if criterion not in CRITERIA:
            parser.error("unknown criterion %r; expected J1..J9" % criterion)
        for stem, fig in figures(results, criterion).items():
            save(fig, args.out, stem, args.formats.split(","), crop=False)
    return 0


def panel_grid(n, width_in=None, height_in=1.9, max_cols=2):
    """A grid of n panels (at most max_cols per row), the unused ones hidden; returns (fig, axes
    as a flat list of n)."""
    cols = min(n, max_cols)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(width_in or COLUMN_WIDTH_IN * (1 if cols == 1 else 2), height_in * rows),
                             squeeze=False)
    flat = [axes[i // cols][i % cols] for i in range(rows * cols)]
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def log_if_wide(ax, values, decades=1.0):
    """Switches the y axis to log when the positive values span more than `decades` decades
    (e.g. force-limited runs far above the rest); returns True when it did."""
    import numpy as np

    v = np.asarray([x for x in values if np.isfinite(x)])
    if len(v) and v.min() > 0 and np.log10(v.max() / v.min()) > decades:
        ax.set_yscale("log")
        return True
    return False


# Runs that did not finish ok, drawn apart from the distributions of those that did.
FORCE_LIMIT_MARKER = {"marker": "^", "markersize": 3.5, "markerfacecolor": "none", "linestyle": "none"}
STOPPED_MARKER = {"marker": "x", "markersize": 4, "linestyle": "none"}


def add_not_ok_entries(handles, labels, force_limit, stopped):
    """Legend entries that count the runs drawn apart: force limit reached, diverged or error."""
    for count, text, marker in ((force_limit, "force limit reached", FORCE_LIMIT_MARKER),
                                (stopped, "diverged or error (no J)", STOPPED_MARKER)):
        if count:
            handles.append(plt.Line2D([], [], color="0.3", **marker))
            labels.append("%s: %d runs" % (text, count))
    return handles, labels


def figure_legend(fig, handles, labels, top=0.97, **options):
    """A legend under the panels that fits the figure's width whatever the number of entries: as
    many columns as fit (at most 4); the figure grows by the legend's height, so that the panels
    keep theirs, and they are laid out above it."""
    legend = None
    for ncol in range(min(4, len(labels)), 0, -1):
        if legend is not None:
            legend.remove()
        legend = fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False, **options)
        fig.canvas.draw()
        if legend.get_window_extent().width <= 0.98 * fig.bbox.width:
            break
    width_in, height_in = fig.get_size_inches()
    legend_in = legend.get_window_extent().height / fig.dpi
    fig.set_size_inches(width_in, height_in + legend_in)
    bottom = (legend_in + 0.05) / (height_in + legend_in)
    for _ in range(4):  # tight_layout's rect bounds the axes; their tick labels may reach below it
        fig.tight_layout(rect=(0, bottom, 1, top))
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        lowest = min(ax.get_tightbbox(renderer).y0 for ax in fig.axes if ax.get_visible())
        overlap = (legend.get_window_extent().y1 - lowest) / fig.bbox.height
        if overlap <= 0.0:
            break
        bottom += overlap + 0.005
    return legend
