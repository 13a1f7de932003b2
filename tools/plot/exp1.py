"""Experiment 1 figures (thesis Fig. 5.5-5.7) from idra-report's
seedS_steps.csv: the gaze points on each board per phase, with the board's
shapes, and the phylogenetic (red) and ontogenetic (blue) signals over
time. Usage: exp1.py --scene SCENE --out DIR seed0_steps.csv ..."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idra_plot  # noqa: E402


def read_scene(path):
    """Boards of a scene file: {name: {'size', 'centre', 'shapes': [(kind, colour, x, y, size)]}}."""
    boards, cur, kind = {}, None, None
    with open(path) as f:
        for raw in f:
            line = raw.split(";")[0].strip()
            if not line:
                continue
            if line.startswith("["):
                words = line.strip("[]").split()
                kind = words[0]
                name = words[1] if len(words) > 1 else ""
                if kind == "board":
                    boards[name] = {"size": (1, 1), "centre": (0, 0), "shapes": []}
                    cur = boards[name]
                elif kind == "shape":
                    cur = {"board": name, "kind": "?", "colour": (0, 0, 0), "centre": (0, 0), "size": 0.4}
                    boards[name]["shapes"].append(cur)
                else:
                    cur = None
                continue
            if cur is None or "=" not in line:
                continue
            k, v = (s.strip() for s in line.split("=", 1))
            if k in ("size", "centre"):
                vals = [float(x) for x in v.split()]
                cur[k] = tuple(vals) if len(vals) > 1 else vals[0]
            elif k == "colour":
                cur[k] = tuple(int(x) / 255 for x in v.split())
            elif k == "kind":
                cur[k] = v
    return boards


def draw_board(ax, board):
    """The board and its shapes, drawn above the gaze points: each shape as
    a faint disc under the data and its outline and label over it. Returns
    the legend handles of the shapes."""
    w, h = board["size"]
    cx, cy = board["centre"]
    ax.add_patch(idra_plot.plt.Rectangle((cx - w / 2, cy - h / 2), w, h, fill=False, color="0.5", zorder=1))
    handles = []
    for s in board["shapes"]:
        x, y = s["centre"]
        size = s["size"] if isinstance(s["size"], float) else s["size"][0]
        ax.add_patch(idra_plot.plt.Circle((cx + x, cy + y), size / 2, color=s["colour"], alpha=0.2, zorder=1))
        outline = idra_plot.plt.Circle((cx + x, cy + y), size / 2, fill=False, edgecolor=s["colour"], linewidth=1.6,
                                       zorder=4, label=s["kind"])
        ax.add_patch(outline)
        ax.text(cx + x, cy + y - size / 2 - 0.08, s["kind"], ha="center", va="top", fontsize=7, color="0.15", zorder=5,
                bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none", alpha=0.8))
        handles.append(outline)
    return handles


def main():
    import argparse
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--scene", required=True)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("csv", nargs="+")
    a = p.parse_args()
    boards = read_scene(a.scene)
    for path in a.csv:
        c = idra_plot.read_csv(path)
        tag = os.path.basename(path).replace("_steps.csv", "")
        fig = idra_plot.new_figure(12, 4.8)
        names = ["A", "B", "A"]
        for ph in (1, 2, 3):
            ax = fig.add_subplot(1, 3, ph)
            board = boards.get(names[ph - 1])
            xs = [x for x, q in zip(c["gaze_x"], c["phase"]) if q == ph and not math.isnan(x)]
            ys = [y for y, q, x in zip(c["gaze_y"], c["phase"], c["gaze_x"]) if q == ph and not math.isnan(x)]
            path, = ax.plot(xs, ys, color="0.6", linewidth=0.3, zorder=2, label="gaze path")
            points = ax.scatter(xs, ys, s=3, color="C0", alpha=0.6, zorder=3, label="gaze points")
            shapes = draw_board(ax, board) if board else []
            ax.legend(handles=[points, path] + shapes, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=4, fontsize=6)
            ax.set_title(f"phase {ph}: board {names[ph - 1]} ({len(xs)} gazes)")
            ax.set_aspect("equal")
            ax.set_xlabel("wall x (m)")
            if ph == 1:
                ax.set_ylabel("wall y (m)")
        idra_plot.save(fig, os.path.join(a.out, f"{tag}_gaze.png"))
        fig = idra_plot.new_figure(12, 4)
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(c["seq"], c["phylogenetic"], color="red", label="phylogenetic")
        ax.plot(c["seq"], c["ontogenetic"], color="blue", label="ontogenetic")
        n = len(c["seq"])
        for k in (1, 2):
            ax.axvline(c["seq"][0] + k * n / 3, color="k", linestyle=":")
        ax.set_xlabel("step")
        ax.set_ylabel("signal")
        ax.set_title(f"{tag}: phase 1 board A, phase 2 board B, phase 3 board A")
        ax.legend(loc="upper right")
        idra_plot.save(fig, os.path.join(a.out, f"{tag}_signals.png"))


if __name__ == "__main__":
    main()
