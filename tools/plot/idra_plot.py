"""Shared helpers of the figure scripts in tools/plot/: read the CSV files the
C tools write and save figures as PNG without a display (Agg backend)."""
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def read_csv(path):
    """Returns {column name: list of values} from a CSV file with a header
    row; values that parse as numbers become floats, others stay strings."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    columns = {name: [] for name in header}
    for lineno, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{lineno}: {len(row)} fields, header has {len(header)}")
        for name, text in zip(header, row):
            try:
                columns[name].append(float(text))
            except ValueError:
                columns[name].append(text)
    return columns


def figure(width=6.4, height=4.8):
    """A new figure and its axes."""
    return plt.subplots(figsize=(width, height))


def save(fig, path, dpi=120):
    """Writes fig to path as PNG and closes it."""
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
