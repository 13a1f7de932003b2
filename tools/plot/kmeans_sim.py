#!/usr/bin/env python3
"""Fig. C.2 of the thesis (K-means clustering) from the CSV of idra-kmeans-sim:
points coloured by cluster, each centroid a black star with its id.

usage: kmeans_sim.py DIR [--png PATH]   (DIR holds points.csv and centroids.csv;
the PNG goes to DIR/kmeans.png unless --png says otherwise). Plots the first two
coordinates (a 1-D run is drawn on a line)."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idra_plot  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description="Draw Fig. C.2 from idra-kmeans-sim --out DIR.")
    ap.add_argument("dir", help="directory with points.csv and centroids.csv")
    ap.add_argument("--png", help="output file (default DIR/kmeans.png)")
    args = ap.parse_args()
    try:
        pts = idra_plot.read_csv(os.path.join(args.dir, "points.csv"))
        cen = idra_plot.read_csv(os.path.join(args.dir, "centroids.csv"))
    except (OSError, ValueError) as e:
        print(f"kmeans_sim.py: {e}", file=sys.stderr)
        return 1
    if "x0" not in pts or "cluster" not in pts or "x0" not in cen:
        print("kmeans_sim.py: points.csv/centroids.csv lack the x0/cluster columns", file=sys.stderr)
        return 1
    y_name = "x1" if "x1" in pts else None
    px, py = pts["x0"], pts[y_name] if y_name else [0.0] * len(pts["x0"])
    cx, cy = cen["x0"], cen[y_name] if y_name else [0.0] * len(cen["x0"])

    fig = idra_plot.new_figure(6.4, 4.8)
    ax = fig.add_subplot()
    cmap = idra_plot.plt.get_cmap("tab20")
    labels = [int(c) for c in pts["cluster"]]
    ax.scatter(px, py, c=[cmap(c % 20) for c in labels], s=18, edgecolors="none")
    ax.scatter(cx, cy, marker="*", s=220, c="black", zorder=3)
    for i, (x, y) in enumerate(zip(cx, cy)):
        ax.annotate(str(int(cen["id"][i])), (x, y), textcoords="offset points", xytext=(6, 6), fontsize=8)
    ax.set_xlabel("x0")
    ax.set_ylabel(y_name or "")
    ax.set_title(f"K-means clustering: {len(px)} points, {len(cx)} clusters")
    ax.set_aspect("equal", adjustable="datalim")
    out = args.png or os.path.join(args.dir, "kmeans.png")
    idra_plot.save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
