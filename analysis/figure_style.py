"""Shared figure settings: legible at a paper's column width (3.5 in), PNG and PDF output."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMN_WIDTH_IN = 3.5
COLORS = ["#1b6ca8", "#d1495b", "#2e933c", "#edae49", "#6a4c93", "#00798c"]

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


def save(fig, out_dir, name, formats=("png", "pdf")):
    """Writes fig as out_dir/name.<format> for each format; returns the paths."""
    import os

    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for fmt in formats:
        path = os.path.join(out_dir, "%s.%s" % (name, fmt))
        fig.savefig(path, dpi=200)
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
            save(fig, args.out, stem, args.formats.split(","))
    return 0
