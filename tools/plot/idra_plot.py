"""Shared plotting path of IDRA's figures: the C tools write CSV, these
helpers read it and draw PNGs with matplotlib's headless Agg backend
(Debian's python3-matplotlib; no display needed). Every figure script in
tools/plot/ imports this module."""

import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")  # headless: before pyplot is imported
import matplotlib.pyplot as plt  # noqa: E402

# One look for every figure.
STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 120,
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 0.9,
}
plt.rcParams.update(STYLE)


def read_csv(path):
    """Columns of a CSV with a header row, as {name: [float, ...]} in file order."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = {name: [] for name in header}
        for row in rows:
            if not row:
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}: row of {len(row)} fields, header has {len(header)}")
            for name, value in zip(header, row):
                cols[name].append(float(value))
    return cols


def group(cols, prefix):
    """The columns named prefix_0, prefix_1, ... in index order."""
    names = sorted((n for n in cols if n.startswith(prefix + "_") and n[len(prefix) + 1:].isdigit()),
                   key=lambda n: int(n[len(prefix) + 1:]))
    return [cols[n] for n in names]


def stacked_signals(fig, spec, t, signals, title, color="C0"):
    """One panel: the signals one above the other on a shared time axis, in
    the sub-grid spec (a GridSpec cell). Returns the axes."""
    inner = spec.subgridspec(len(signals), 1, hspace=0.08)
    axes = []
    for i, s in enumerate(signals):
        ax = fig.add_subplot(inner[i, 0], sharex=axes[0] if axes else None)
        ax.plot(t, s, color=color)
        ax.tick_params(labelsize=7)
        if i == 0:
            ax.set_title(title)
        if i < len(signals) - 1:
            ax.tick_params(labelbottom=False)
        axes.append(ax)
    return axes


def new_figure(width, height):
    return plt.figure(figsize=(width, height))


def save(fig, path):
    """Writes the figure as PNG, creating the folder, and closes it."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def arg_parser(description):
    """An argparse parser with the options every figure script shares."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--csv", help="input CSV written by the C tool")
    p.add_argument("--out", required=True, help="output PNG")
    return p
