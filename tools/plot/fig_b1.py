#!/usr/bin/env python3
"""Fig. B.1 of the thesis from idra-ica-demo's CSV: (a) original signals,
(b) mixed signals, (c) independent components, (d) reconstructed signals.

    idra-ica-demo --out DIR && python3 tools/plot/fig_b1.py --csv DIR/fig_b1.csv --out fig_b1.png
    python3 tools/plot/fig_b1.py --run build/tools/ica-demo/idra-ica-demo --out fig_b1.png
"""

import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idra_plot  # noqa: E402

PANELS = [
    ("original", "(a) original signals", "C0"),
    ("mixed", "(b) mixed signals", "C1"),
    ("separated", "(c) independent components", "C2"),
    ("reconstructed", "(d) reconstructed signals", "C3"),
]


def main():
    p = idra_plot.arg_parser(__doc__.splitlines()[0])
    p.add_argument("--run", metavar="DEMO", help="run this idra-ica-demo first (into a temporary folder)")
    p.add_argument("--samples", type=int, default=300, help="samples shown (default 300)")
    p.add_argument("--seed", default="1", help="seed passed to --run (default 1)")
    args = p.parse_args()
    tmp = None
    csv_path = args.csv
    if args.run:
        tmp = tempfile.TemporaryDirectory()
        subprocess.run([args.run, "--seed", args.seed, "--out", tmp.name], check=True)
        csv_path = os.path.join(tmp.name, "fig_b1.csv")
    if not csv_path:
        p.error("give --csv or --run")
    cols = idra_plot.read_csv(csv_path)
    n = min(args.samples, len(cols["t"]))
    t = cols["t"][:n]
    fig = idra_plot.new_figure(12, 6)
    grid = fig.add_gridspec(1, len(PANELS), wspace=0.25)
    for i, (prefix, title, color) in enumerate(PANELS):
        signals = [s[:n] for s in idra_plot.group(cols, prefix)]
        if len(signals) != 4:
            sys.exit(f"fig_b1.py: {csv_path} has {len(signals)} '{prefix}' columns, expected 4")
        idra_plot.stacked_signals(fig, grid[0, i], t, signals, title, color)
    fig.suptitle("Fig. B.1 - FastICA on the Appendix B signals")
    idra_plot.save(fig, args.out)
    if tmp:
        tmp.cleanup()


if __name__ == "__main__":
    main()
