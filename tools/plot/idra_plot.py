"""Shared helpers of the figure scripts in tools/plot/: the C tools write CSV,
these read it and save PNGs with matplotlib's headless Agg backend (Debian's
python3-matplotlib; no display needed)."""
import csv
import os

import matplotlib

matplotlib.use("Agg")  # headless: before pyplot is imported
import matplotlib.pyplot as plt  # noqa: E402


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


def new_figure(width, height):
    return plt.figure(figsize=(width, height))


def save(fig, path):
    """Writes the figure as PNG, creating the folder, and closes it."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")
