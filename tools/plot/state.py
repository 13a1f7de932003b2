"""The learned state that idra-core --dump-state prints (JSON), as one
figure: per module a bar per category (the points it absorbed, log scale)
coloured by its Hebbian weight, fixed categories outlined and starred; per
dynamic behavior the State-Action table (rows: motor states seen, columns:
movements; colour: the cell's value, blank: untried).

Usage: state.py STATE.json OUT.png
"""

import json
import sys

import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import idra_plot  # noqa: E402,F401  (the headless backend and the common style)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def module_panel(ax, m):
    cats = m["categories"]
    ax.set_title(f'{m["name"]} (layer {m["layer"]}, {m["phase"]}): {len(cats)} categories')
    if not cats:
        ax.text(0.5, 0.5, "no categories", ha="center", va="center", transform=ax.transAxes)
        return None
    idx = [c["index"] for c in cats]
    weights = [c["weight"] for c in cats]
    bars = ax.bar(idx, [c["points"] for c in cats], color=plt.cm.viridis(weights), edgecolor="none")
    for bar, c in zip(bars, cats):
        if c["fixed"]:
            bar.set_edgecolor("red")
            bar.set_linewidth(1.5)
            ax.annotate("*", (bar.get_x() + bar.get_width() / 2, bar.get_height()), ha="center", va="bottom",
                        color="red", zorder=5)
    ax.set_yscale("log")
    ax.set_xlabel("category")
    ax.set_ylabel("points")
    return plt.cm.ScalarMappable(norm=plt.Normalize(0, 1), cmap="viridis")


def table_panel(ax, b):
    rows = b["table"]
    ax.set_title(f'{b["name"]}: {b["states_seen"]} states x {b["movements"]} movements '
                 f'(picks best {b["picks"]["best"]}, untried {b["picks"]["untried"]}, new {b["picks"]["new"]})')
    if not rows or not b["movements"]:
        ax.text(0.5, 0.5, "empty table", ha="center", va="center", transform=ax.transAxes)
        return None
    grid = np.full((len(rows), b["movements"]), np.nan)
    for r, row in enumerate(rows):
        for cell in row["cells"]:
            grid[r, cell["movement"]] = cell["value"]
    image = ax.imshow(grid, aspect="auto", interpolation="nearest", cmap="magma", vmin=0, vmax=max(1e-6, np.nanmax(grid)))
    ax.set_yticks(range(len(rows)), [str(row["state"]) for row in rows], fontsize=6)
    ax.set_xlabel("movement")
    ax.set_ylabel("motor state")
    return image


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: state.py STATE.json OUT.png")
    with open(sys.argv[1]) as f:
        state = json.load(f)
    panels = len(state["modules"]) + len(state["behaviors"])
    fig, axes = plt.subplots(panels, 1, figsize=(8, 2.6 * panels), squeeze=False)
    axes = axes[:, 0]
    for ax, m in zip(axes, state["modules"]):
        scale = module_panel(ax, m)
        if scale:
            fig.colorbar(scale, ax=ax, label="Hebbian weight (red *: fixed)")
    for ax, b in zip(axes[len(state["modules"]):], state["behaviors"]):
        image = table_panel(ax, b)
        if image:
            fig.colorbar(image, ax=ax, label="cell value")
    fig.suptitle(f'{state["state"]}: {state["mode"]}, {state["steps"]} steps ({state["scalar"]} build)', fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2])


if __name__ == "__main__":
    main()
