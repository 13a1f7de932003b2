#!/usr/bin/env python3
"""Fig. D.1 of the thesis (Behavior Simulation) from the CSV of
idra-behavior-sim: the primitives chart and the generated-movement chart.

usage: behavior_sim.py DIR [--png PATH]   (DIR holds primitives.csv and
movement.csv; the PNG goes to DIR/behavior.png unless --png says otherwise)."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idra_plot  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description="Draw Fig. D.1 from idra-behavior-sim --out DIR.")
    ap.add_argument("dir", help="directory with primitives.csv and movement.csv")
    ap.add_argument("--png", help="output file (default DIR/behavior.png)")
    args = ap.parse_args()
    try:
        prim = idra_plot.read_csv(os.path.join(args.dir, "primitives.csv"))
        mov = idra_plot.read_csv(os.path.join(args.dir, "movement.csv"))
    except (OSError, ValueError) as e:
        print(f"behavior_sim.py: {e}", file=sys.stderr)
        return 1
    ps, acts = idra_plot.group(prim, "p"), idra_plot.group(mov, "a")
    if "t" not in prim or "t" not in mov or not ps or not acts:
        print("behavior_sim.py: primitives.csv/movement.csv lack the t, p_i, a_i columns", file=sys.stderr)
        return 1
    fig = idra_plot.new_figure(9.6, 3.4)
    ax = fig.add_subplot(1, 2, 1)
    for i, p in enumerate(ps):
        ax.plot(prim["t"], p, label=f"p{i}")
    ax.set_title("Primitives")
    ax.set_xlabel("time (0..100)")
    ax.legend(fontsize=7)
    ax = fig.add_subplot(1, 2, 2)
    for i, a in enumerate(acts):
        ax.plot(mov["t"], a, label=f"joint {i}")
    ax.set_title("Generated movement")
    ax.set_xlabel("time (0..100)")
    ax.legend(fontsize=7)
    idra_plot.save(fig, args.png or os.path.join(args.dir, "behavior.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
