"""Experiment 2 figures (thesis Fig. 5.10-5.11 and the learning curve of
issue 7) from idra-report's seedS_steps.csv:

  seedS_hands.png     Fig. 5.10: the hand positions of the last N iterations
                      (torso frame) seen from the front, the side and the
                      top; policy run above, random-movement baseline below.
  seedS_relevant.png  Fig. 5.11: the same positions with the high-signal
                      steps (phylogenetic > 0.8, the metric's "high
                      instinct") in red, their largest clusters numbered, and
                      the camera frame the robot saw at each cluster.
  seedS_learning.png  the learning curve: high-instinct share per block of
                      500 iterations, policy vs random.
  learning_curve.png  the learning curves of every seed given, with medians.

Camera frames come from the simulator's --snapshot of the policy run
(DIR/seedS/frames/frame_NNNNNN.png, every 10th step, written by
scripts/experiment.sh); a cluster without a saved frame is drawn without
one. Usage: exp2.py --out DIR [--last N] [--frames PATTERN] seed0_steps.csv ...
"""

import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idra_plot  # noqa: E402
import numpy as np  # noqa: E402

BLOCK = 500          # iterations per learning-curve block (idra-report's EXP2_BLOCK)
HIGH = 0.8           # "high instinct": phylogenetic > 0.8 (DESIGN §7)
CLUSTER_RADIUS = 0.03  # m: high-signal positions within 3 cm of a cluster's seed belong to it
MAX_CLUSTERS = 3     # the thesis shows three clusters (Fig. 5.11)
MIN_CLUSTER = 5      # steps; smaller groups are not called clusters
# Landmarks in the torso frame (NOTES.md, NAO H25 V5): the top camera with
# the head at yaw 0 / pitch 0, and the right shoulder joint.
CAMERA = (0.05871, 0.0, 0.1265 + 0.06364)
SHOULDER = (0.0, -0.098, 0.100)
# The three views: (name, horizontal, vertical, axis labels). Front: as seen
# by someone facing the robot (its right arm, -y, on the viewer's left);
# top: seen from above with forward up (its right arm on the viewer's right).
VIEWS = (("front", lambda p: p[:, 1], lambda p: p[:, 2], "y (m, the robot's left)", "z (m, up)"),
         ("side", lambda p: p[:, 0], lambda p: p[:, 2], "x (m, forward)", "z (m, up)"),
         ("top", lambda p: -p[:, 1], lambda p: p[:, 0], "-y (m, the robot's right)", "x (m, forward)"))


def read_runs(path):
    """The policy and random runs of one seedS_steps.csv: {run: {column: np.array}}."""
    import csv
    runs = {}
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        if "run" not in header:
            raise ValueError(f"{path}: no 'run' column: not an idra-report exp2 CSV")
        ri = header.index("run")
        data = {}
        for row in rows:
            if not row:
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}: row of {len(row)} fields, header has {len(header)}")
            data.setdefault(row[ri], []).append([float(v) for i, v in enumerate(row) if i != ri])
    names = [h for h in header if h != "run"]
    for run, rows in data.items():
        a = np.array(rows, dtype=float)
        runs[run] = {n: a[:, i] for i, n in enumerate(names)}
    for need in ("policy", "random"):
        if need not in runs:
            raise ValueError(f"{path}: no '{need}' rows")
    return runs


def window(run, last):
    """The columns of run over its last `last` steps (idra-report's window)."""
    n = len(run["seq"])
    return {k: v[max(0, n - last):] for k, v in run.items()}


def positions(run):
    return np.stack([run["hand_x"], run["hand_y"], run["hand_z"]], axis=1)


def clusters(points):
    """Greedy clusters of high-signal positions: repeatedly the point with the
    most neighbours within CLUSTER_RADIUS and those neighbours. Returns
    [(member indices, centre)], largest first, at most MAX_CLUSTERS."""
    out = []
    left = np.arange(len(points))
    while len(left) >= MIN_CLUSTER and len(out) < MAX_CLUSTERS:
        p = points[left]
        d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
        near = d < CLUSTER_RADIUS
        seed = int(np.argmax(near.sum(axis=1)))
        members = left[near[seed]]
        if len(members) < MIN_CLUSTER:
            break
        out.append((members, points[members].mean(axis=0)))
        left = left[~near[seed]]
    return out


def view_limits(*sets):
    """Per view ((xmin, xmax), (ymin, ymax)) covering every position set and
    the landmarks, all with the same span so the panels of one figure have
    the same scale and size."""
    p = np.concatenate([np.asarray(s).reshape(-1, 3) for s in sets] + [np.array([CAMERA, SHOULDER])])
    boxes = [((hx(p).min(), hx(p).max()), (vy(p).min(), vy(p).max())) for _, hx, vy, _, _ in VIEWS]
    span = max(max(b[0][1] - b[0][0], b[1][1] - b[1][0]) for b in boxes) + 0.04
    return [tuple(((lo + hi - span) / 2, (lo + hi + span) / 2) for lo, hi in b) for b in boxes]


def draw_views(fig, grid_row, pos, colour, title, lims, high=None, groups=()):
    """One row of three panels (front, side, top) of the positions pos."""
    axes = []
    for k, (name, hx, vy, xl, yl) in enumerate(VIEWS):
        ax = fig.add_subplot(grid_row[k])
        ax.set_xlim(*lims[k][0])
        ax.set_ylim(*lims[k][1])
        if high is None:
            ax.scatter(hx(pos), vy(pos), s=3, color=colour, alpha=0.5, linewidths=0)
        else:
            ax.scatter(hx(pos[~high]), vy(pos[~high]), s=3, color="0.6", alpha=0.5, linewidths=0)
            ax.scatter(hx(pos[high]), vy(pos[high]), s=4, color="red", alpha=0.7, linewidths=0)
        lm = np.array([CAMERA, SHOULDER])
        ax.scatter(hx(lm[:1]), vy(lm[:1]), marker="^", s=40, color="k", label="camera")
        ax.scatter(hx(lm[1:]), vy(lm[1:]), marker="s", s=25, color="k", label="shoulder")
        for g, (_, centre) in enumerate(groups):
            c = centre[None, :]
            ax.annotate(str(g + 1), (hx(c)[0], vy(c)[0]), xytext=(6, 6), textcoords="offset points",
                        fontsize=10, fontweight="bold", color="darkred")
        ax.set_aspect("equal", adjustable="box")
        ax.xaxis.set_major_locator(idra_plot.plt.MaxNLocator(5))
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(f"{title}: {name}")
        axes.append(ax)
    axes[0].legend(loc="lower left", fontsize=7)
    return axes


def frame_for(members, run, centre, pos, frames_dir):
    """The saved camera frame of the cluster member nearest its centre: (path, seq) or (None, None)."""
    if not frames_dir or not os.path.isdir(frames_dir):
        return None, None
    order = np.argsort(np.linalg.norm(pos[members] - centre, axis=1))
    for i in members[order]:
        path = os.path.join(frames_dir, "frame_%06d.png" % int(run["seq"][i]))
        if os.path.exists(path):
            return path, int(run["seq"][i])
    return None, None


def seed_figures(path, out, last, frames_pattern):
    runs = read_runs(path)
    tag = os.path.basename(path).replace("_steps.csv", "")
    m = re.match(r"seed(\d+)$", tag)
    seed = m.group(1) if m else tag
    frames_dir = frames_pattern.format(dir=os.path.dirname(os.path.abspath(path)), seed=seed)
    pol, rnd = window(runs["policy"], last), window(runs["random"], last)
    ppos, rpos = positions(pol), positions(rnd)

    # Fig. 5.10: hand positions, policy above, random below
    lims = view_limits(ppos, rpos)
    fig = idra_plot.new_figure(13, 9)
    gs = fig.add_gridspec(2, 3, hspace=0.3)
    draw_views(fig, [gs[0, k] for k in range(3)], ppos, "C0", f"{tag} policy, last {len(ppos)}", lims)
    draw_views(fig, [gs[1, k] for k in range(3)], rpos, "C7", f"{tag} random, last {len(rpos)}", lims)
    fig.suptitle("Hand positions (torso frame), thesis Fig. 5.10")
    idra_plot.save(fig, os.path.join(out, f"{tag}_hands.png"))

    # Fig. 5.11: high-signal positions in red, their clusters, the camera frames there
    high = pol["phylogenetic"] > HIGH
    hidx = np.flatnonzero(high)
    groups = [(hidx[mem], centre) for mem, centre in clusters(ppos[hidx])]
    fig = idra_plot.new_figure(13, 8)
    gs = fig.add_gridspec(2, max(3, len(groups)), height_ratios=[1.2, 1], hspace=0.35)
    draw_views(fig, [gs[0, k] for k in range(3)], ppos, None,
               f"{tag} policy ({high.sum()} of {len(ppos)} high)", view_limits(ppos), high=high, groups=groups)
    for g, (members, centre) in enumerate(groups):
        ax = fig.add_subplot(gs[1, g])
        img, seq = frame_for(members, pol, centre, ppos, frames_dir)
        if img:
            ax.imshow(idra_plot.plt.imread(img), interpolation="nearest")
            cu, cv = 159 / 2, 119 / 2  # image centre of 160x120; the "centred" disc has radius 40 px
            ax.add_patch(idra_plot.plt.Circle((cu, cv), 40, fill=False, color="k", linestyle=":", linewidth=0.8))
            what = f"frame of step {seq}"
        else:
            ax.text(0.5, 0.5, "no saved frame", ha="center", va="center", transform=ax.transAxes)
            what = "no frame"
        print(f"{tag} cluster {g + 1}: {len(members)} high-signal steps around ({centre[0]:.3f}, {centre[1]:.3f}, "
              f"{centre[2]:.3f}) m, {what}")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.grid(False)
        ax.set_title(f"cluster {g + 1}: {len(members)} steps at ({centre[0]:.2f}, {centre[1]:.2f}, "
                     f"{centre[2]:.2f}) m\n{what}", fontsize=8)
    if not groups:
        ax = fig.add_subplot(gs[1, :])
        ax.text(0.5, 0.5, f"no cluster of >= {MIN_CLUSTER} high-signal steps", ha="center", va="center")
        ax.set_axis_off()
    fig.suptitle(f"High-signal hand positions (phylogenetic > {HIGH}) in red, thesis Fig. 5.11")
    idra_plot.save(fig, os.path.join(out, f"{tag}_relevant.png"))

    # learning curve of this seed
    curves = {name: learning_curve(runs[name]) for name in ("policy", "random")}
    fig = idra_plot.new_figure(8, 4)
    ax = fig.add_subplot(1, 1, 1)
    for name, style in (("policy", dict(color="C3", marker="o")), ("random", dict(color="0.4", linestyle="--"))):
        x, y = curves[name]
        ax.plot(x, y, label=name, **style)
    ax.set_xlabel("iteration (block start)")
    ax.set_ylabel(f"high-instinct share per {BLOCK}")
    ax.set_ylim(0, 1)
    ax.set_title(f"{tag}: learning curve")
    ax.legend()
    idra_plot.save(fig, os.path.join(out, f"{tag}_learning.png"))
    return tag, curves


def learning_curve(run):
    """(block start iteration, high-instinct share of the block) from the
    CSV's block_high column, read at the first row of each block."""
    starts = np.arange(0, len(run["seq"]), BLOCK)
    return starts, run["block_high"][starts]


def all_seeds_curve(curves, out):
    fig = idra_plot.new_figure(8, 4.5)
    ax = fig.add_subplot(1, 1, 1)
    for name, colour in (("policy", "C3"), ("random", "0.4")):
        n = min(len(c[name][0]) for _, c in curves)
        ys = np.array([c[name][1][:n] for _, c in curves])
        x = curves[0][1][name][0][:n]
        for tag, c in curves:
            ax.plot(c[name][0], c[name][1], color=colour, alpha=0.3, linewidth=0.7)
        ax.plot(x, np.median(ys, axis=0), color=colour, linewidth=2, label=f"{name}, median of {len(curves)}",
                linestyle="-" if name == "policy" else "--")
    ax.set_xlabel("iteration (block start)")
    ax.set_ylabel(f"high-instinct share per {BLOCK}")
    ax.set_ylim(0, 1)
    ax.set_title("Learning curve: policy vs random movement (thin: one seed)")
    ax.legend()
    idra_plot.save(fig, os.path.join(out, "learning_curve.png"))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--last", type=int, default=1000, help="iterations drawn in Fig. 5.10/5.11 (default 1000)")
    p.add_argument("--frames", default="{dir}/seed{seed}/frames",
                   help="folder of the policy run's camera frames; {dir} = the CSV's folder, {seed} = its seed")
    p.add_argument("csv", nargs="+")
    a = p.parse_args()
    if a.last < 1:
        p.error("--last must be positive")
    curves = []
    for path in a.csv:
        try:
            curves.append(seed_figures(path, a.out, a.last, a.frames))
        except (OSError, ValueError, KeyError) as e:
            print(f"exp2.py: {path}: {e}", file=sys.stderr)
            return 1
    all_seeds_curve(curves, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
