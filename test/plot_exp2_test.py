"""Runs tools/plot/exp2.py the way scripts/experiment.sh does, on a small
synthetic seedS_steps.csv in idra-report's exp2 format (1,200 policy and
1,200 random steps) with one saved camera frame, and checks the figures;
then a CSV without the random run, which must be refused (exit 1, a
message naming the file). usage: plot_exp2_test.py EXP2_PY"""

import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HEADER = ("run,seq,phylogenetic,relevant,high,ball_visible,ball_centred,hand_x,hand_y,hand_z,contact,"
          "table_states,table_movements,pick,pick_kind,block_high")


def rows(run, n, rng):
    """n steps of one run: the policy settles at one hand position with a high signal from step 600."""
    out, phylo = [], []
    for i in range(n):
        good = run == "policy" and i >= 600
        if good:
            p = (0.18 + rng.normal(0, 0.004), -0.01 + rng.normal(0, 0.004), 0.16 + rng.normal(0, 0.004))
        else:
            a, b = rng.uniform(0, 2 * math.pi), rng.uniform(-1, 1)
            p = (0.2 * math.sqrt(1 - b * b) * math.cos(a), -0.1 + 0.2 * math.sqrt(1 - b * b) * math.sin(a), 0.1 + 0.2 * b)
        phylo.append(0.95 if good else rng.uniform(0, 0.5))
        out.append([run, i, phylo[-1], phylo[-1], int(phylo[-1] > 0.8), int(good), int(good), *p, 0, 25, 40, 1, 0])
    for i in range(n):  # block_high: the share of the block of 500 holding step i, as idra-report writes it
        s = i - i % 500
        blk = phylo[s:s + 500]
        out[i].append(sum(v > 0.8 for v in blk) / len(blk))
    return out


def write_csv(path, runs, rng):
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for run in runs:
            for r in rows(run, 1200, rng):
                f.write(",".join(f"{v:.5f}" if isinstance(v, float) else str(v) for v in r) + "\n")


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


def main():
    script = sys.argv[1]
    failures = 0
    rng = np.random.default_rng(1)
    with tempfile.TemporaryDirectory() as tmp:
        write_csv(os.path.join(tmp, "seed7_steps.csv"), ("policy", "random"), rng)
        frames = os.path.join(tmp, "seed7", "frames")
        os.makedirs(frames)
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        img = np.ones((120, 160, 3))
        img[40:80, 60:100] = (1, 0, 0)
        plt.imsave(os.path.join(frames, "frame_001000.png"), img)  # a step inside the high-signal cluster
        out = os.path.join(tmp, "fig")
        r = subprocess.run([sys.executable, script, "--out", out, "--last", "500", os.path.join(tmp, "seed7_steps.csv")],
                           capture_output=True, text=True)
        if r.returncode != 0:
            print(f"exp2.py exit {r.returncode}:\n{r.stdout}{r.stderr}")
            failures += 1
        for name in ("seed7_hands.png", "seed7_relevant.png", "seed7_learning.png", "learning_curve.png"):
            path = os.path.join(out, name)
            if not os.path.exists(path) or not is_png(path):
                print(f"missing figure {name}")
                failures += 1
            elif f"wrote {path}" not in r.stdout:
                print(f"exp2.py did not say it wrote {name}")
                failures += 1
        # the last 500 steps: one cluster of 500 high-signal steps, drawn with the saved frame inside it
        if "seed7 cluster 1: 500 high-signal steps" not in r.stdout or "frame of step 1000" not in r.stdout:
            print(f"cluster or frame not reported:\n{r.stdout}")
            failures += 1
        bad = os.path.join(tmp, "seed8_steps.csv")
        write_csv(bad, ("policy",), rng)
        r = subprocess.run([sys.executable, script, "--out", out, bad], capture_output=True, text=True)
        if r.returncode != 1 or "seed8_steps.csv" not in r.stderr or "random" not in r.stderr:
            print(f"a CSV without the random run: exit {r.returncode}, stderr {r.stderr!r}")
            failures += 1
    print("ok" if not failures else f"{failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
