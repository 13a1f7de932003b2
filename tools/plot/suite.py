"""The variant suite's figure (issue 13): per variant and feed, R1-R4 as the
median over the seeds with min-max bars, development and held-out variants
apart, the targets' reference lines (R1 3, R2 2, R3 1.5, R4 1). Reads the
DIR/suite.tsv that `idra-report suite DIR` writes; writes DIR/suite.png.

    python3 tools/plot/suite.py DIR"""

import csv
import os
import sys

import idra_plot
from idra_plot import plt

METRICS = [("r1", "R1 learned-goal signal", 3.0), ("r2", "R2 dwell vs no learning", 2.0),
           ("r3", "R3 target vs other shapes (signal)", 1.5), ("r4", "R4 target vs other shapes (dwell)", 1.0)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    with open(os.path.join(folder, "suite.tsv"), newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows:
        sys.exit(f"{folder}/suite.tsv: no runs")
    variants = sorted({(r["split"], r["variant"]) for r in rows})
    feeds = sorted({r["net"] for r in rows})
    x_of = {v: i for i, v in enumerate(variants)}
    fig, axes = plt.subplots(len(METRICS), 1, figsize=(max(6, 0.55 * len(variants) + 2), 2.2 * len(METRICS)),
                             sharex=True)
    width = 0.8 / len(feeds)
    for ax, (key, title, target) in zip(axes, METRICS):
        for fi, feed in enumerate(feeds):
            pts = [r for r in rows if r["net"] == feed]
            xs = [x_of[(r["split"], r["variant"])] - 0.4 + width * (fi + 0.5) for r in pts]
            med = [float(r[key]) for r in pts]
            lo = [float(r[key]) - float(r[key + "_min"]) for r in pts]
            hi = [float(r[key + "_max"]) - float(r[key]) for r in pts]
            ax.errorbar(xs, med, yerr=[lo, hi], fmt="o", ms=3.5, capsize=2, color=f"C{fi}", label=feed)
        ax.axhline(target, color="0.4", ls="--", lw=0.8)
        ax.axhline(1.0, color="0.7", lw=0.6)
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_yticks([0, 0.5, 1, 2, 5, 10, 20, 50])
        ax.set_yticklabels(["0", "0.5", "1", "2", "5", "10", "20", "50"])
        ax.set_title(title, loc="left")
        held = [i for (split, _), i in x_of.items() if split == "held-out"]
        for i in held:
            ax.axvspan(i - 0.5, i + 0.5, color="0.92", zorder=0)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xticks(range(len(variants)))
    axes[-1].set_xticklabels([f"{name}\n({split})" for split, name in variants], rotation=60, ha="right", fontsize=7)
    fig.suptitle("variant suite: median over seeds, min-max bars; shaded = held-out; dashed = target", fontsize=9)
    fig.tight_layout()
    idra_plot.save(fig, os.path.join(folder, "suite.png"))


if __name__ == "__main__":
    main()
