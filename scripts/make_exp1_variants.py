#!/usr/bin/env python3
"""Writes the variant suite of experiment 1 (issue 13) as scene files.

Usage: scripts/make_exp1_variants.py [--seed N] [--out DIR] [--robot FILE]

Every variant is a scene like config/scenes/exp1.ini: board A (black shapes,
one of them of the target kind), board B (saturated shapes of the target
kind), phases A/B/A of 1,000 steps, the thesis's board size and wall
distance. What a variant changes (its class) is listed in CLASSES below;
what it draws from is the named ranges below, printed into every file's
header. The output is deterministic from --seed (each variant draws from its
own stream, seeded by the seed and the variant's name; Python 3 standard
library only, no float formatting that depends on the platform).

The generator checks its own output before writing anything:
  - every shape lies on its board, inside the region the fovea reaches
    under the gaze box of config/robots/nao_sim.ini, apart from the others;
  - every board-B colour has a saturation above the instinct's threshold as
    lib/src/filters.c computes it (HSV S = (max - min) / max in Q16 with the
    same integer reciprocal), and every wall/board colour stays below it;
  - the saturation instinct (share of log-polar cells above the threshold,
    times the gain, clipped to 1) with each shape at the view centre is 1
    for every board-B shape and 0 for every board-A shape (the log-polar
    cells sampled bilinearly as filters.c does, the view approximated as
    fronto-parallel at the wall distance);
  - with --robot (default config/robots/nao_sim.ini, if present) the
    instinct threshold there is still below the weakest board-B colour.
It writes DIR/NAME.ini for every variant and DIR/split.ini.
"""
import argparse
import colorsys
import math
import os
import random
import sys

# ---- the committed seed -------------------------------------------------
DEFAULT_SEED = 13  # issue 13

# ---- fixed: experiment 1 as config/scenes/exp1.ini has it ---------------
WALL_DISTANCE = 1.5                 # m
BOARD_SIZE = (7.06, 4.90)           # m, both boards
BOARD_CENTRE = (0.0, 0.19)          # wall coordinates, the camera's height
PHASES = ((0, "A"), (1000, "B"), (2000, "A"))
CAMERA = (160, 120)                 # px
HFOV_DEG, VFOV_DEG = 60.9, 47.6
VIEW_W = 2 * WALL_DISTANCE * math.tan(math.radians(HFOV_DEG / 2))  # 1.764 m
VIEW_H = 2 * WALL_DISTANCE * math.tan(math.radians(VFOV_DEG / 2))  # 1.323 m
FOVEA_RADIUS = VIEW_W / 6           # r_f of DESIGN.md §6, m at the wall
THESIS_SIZE = 0.44                  # 1/3 of the view height
THESIS_WALL = (128, 128, 128)
THESIS_BOARD = (255, 255, 255)
THESIS_A = (("circle", -2.05, 0.45, 0.0), ("square", -0.95, -0.35, 0.0),
            ("star", 0.15, 0.35, 0.0), ("triangle", 1.15, -0.40, 0.0),
            ("cross", 2.15, 0.40, 0.0))
THESIS_B = ((-1.6, 0.30, 0.0, (255, 0, 0)), (0.10, -0.35, 15.0, (0, 200, 0)),
            (1.7, 0.35, -10.0, (0, 0, 255)))
KINDS = ("star", "triangle", "square", "circle", "cross", "hexagon")  # sim/shapes.h

# ---- the gaze box and the saturation instinct (config/robots/nao_sim.ini)
GAZE_YAW = (-1.1, 1.1)              # rad
GAZE_PITCH = (-0.6, 0.5)            # rad, positive down
INSTINCT_THRESHOLD = 0.5            # a log-polar saturation cell counts if above this
INSTINCT_GAIN = 16
LOGPOLAR = (32, 32, 1.0, 60.0)      # rings, wedges, r_inner, r_outer (px)

# ---- the ranges variants draw from --------------------------------------
POS_X_RANGE = (-2.45, 2.45)         # m, shape centres, board coordinates
POS_Y_RANGE = (-0.60, 0.75)         # m (and inside the fovea's reach)
ROTATION_RANGE = (-180.0, 180.0)    # degrees
SIZE_RANGE = (0.25 * VIEW_H, 0.42 * VIEW_H)  # m: 0.33..0.56, around 1/3 view height
MIN_GAP = 0.30                      # m between the circumscribed circles of two shapes
BOARD_A_COUNT_RANGE = (4, 7)        # shapes on board A (layout and mixed classes)
BOARD_B_COUNT = 3                   # saturated shapes on board B
SAT_S_RANGE = (0.80, 1.00)          # HSV saturation of board-B colours
SAT_V_BANDS = ((0.25, 0.50), (0.50, 0.80), (0.80, 1.00))  # HSV value: dark, mid, bright
DARK_V_RANGE = (0.25, 0.45)         # colour_dark: all three dark
BRIGHT_V_RANGE = (0.90, 1.00)       # colour_bright: all three bright ...
BRIGHT_HUE_RANGE = (40.0, 200.0)    # ... of high-luma hues (yellow .. cyan)
MIN_HUE_SEPARATION = 60.0           # degrees between the three colours (40 for bright)
NEUTRAL_S_RANGE = (0.00, 0.12)      # HSV saturation of wall and board colours
WALL_V_RANGE = (0.10, 0.95)         # wall: dark to light
BOARD_V_RANGE = (0.55, 1.00)        # boards: mid grey to white (black shapes stay visible)
MIN_COLOUR_SATURATION = 0.75        # filter saturation every board-B colour must exceed
MAX_NEUTRAL_SATURATION = 0.15       # filter saturation no wall/board colour may exceed

CLASSES = (
    ("thesis", "the thesis's scene itself (exp1.ini), the reference"),
    ("other_target", "failing class (a): another target kind, the thesis's layout and colours"),
    ("moved_colours", "failing class (b): the thesis's shapes moved and rotated, "
                      "other saturated colours on board B"),
    ("moved_thesis_colours", "failing class (c): the same moved and rotated layout as the "
                             "moved_colours variant of the same number, the thesis's colours"),
    ("resized", "shapes moved, rotated and resized, the thesis's colours"),
    ("background", "the thesis's boards on other unsaturated wall and board colours"),
    ("colour", "the thesis's layout, board-B colours all dark or all bright"),
    ("layout", "4-7 board-A shapes, kinds repeated (the target once), another target"),
    ("mixed", "everything drawn: target, layout, sizes, colours, background"),
)


# ---- colours as lib/src/filters.c sees them ------------------------------
RECIP = [0] + [((1 << 24) + v // 2) // v for v in range(1, 256)]


def filter_saturation_q16(rgb):
    """saturation_rgb() of lib/src/filters.c: HSV S in Q16 (65536 = 1)."""
    mx, mn = max(rgb), min(rgb)
    return ((mx - mn) * RECIP[mx] + 128) >> 8


def filter_saturation(rgb):
    return filter_saturation_q16(rgb) / 65536.0


def luma(rgb):
    r, g, b = rgb
    return (0.299 * r + 0.587 * g + 0.114 * b) / 255.0


def hsv_colour(h_deg, s, v):
    r, g, b = colorsys.hsv_to_rgb((h_deg % 360.0) / 360.0, s, v)
    return tuple(int(c * 255 + 0.5) for c in (r, g, b))


# ---- shapes as sim/shapes.c draws them -----------------------------------
def shape_radius(kind, size):
    r = size / 2
    if kind == "square":
        return r * math.sqrt(2)
    if kind == "cross":
        return r * math.sqrt(1 + 1 / 9)
    return r


def local_polygon(kind, r):
    if kind == "star":
        return [((r if i % 2 == 0 else r * 0.381966011250105) * math.cos(math.pi / 2 + i * math.pi / 5),
                 (r if i % 2 == 0 else r * 0.381966011250105) * math.sin(math.pi / 2 + i * math.pi / 5))
                for i in range(10)]
    if kind == "triangle":
        return [(r * math.cos(math.pi / 2 + i * 2 * math.pi / 3), r * math.sin(math.pi / 2 + i * 2 * math.pi / 3))
                for i in range(3)]
    if kind == "hexagon":
        return [(r * math.cos(i * math.pi / 3), r * math.sin(i * math.pi / 3)) for i in range(6)]
    return None


def shape_contains(s, x, y):
    kind, cx, cy, size, rot = s["kind"], s["x"], s["y"], s["size"], s["rot"]
    a = -math.radians(rot)
    dx, dy = x - cx, y - cy
    lx, ly = math.cos(a) * dx - math.sin(a) * dy, math.sin(a) * dx + math.cos(a) * dy
    r = size / 2
    if kind == "circle":
        return lx * lx + ly * ly < r * r
    if kind == "square":
        return abs(lx) < r and abs(ly) < r
    if kind == "cross":
        t = r / 3
        return (abs(lx) < r and abs(ly) < t) or (abs(lx) < t and abs(ly) < r)
    return point_in_polygon(local_polygon(kind, r), lx, ly)


def point_in_polygon(poly, x, y):
    """Even-odd rule: is (x, y) inside the polygon (a list of vertices)?"""
    inside = False
    j = len(poly) - 1
    for i in range(len(poly)):
        xi, yi = poly[i]
        xj, yj = poly[j]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            inside = not inside
        j = i
    return inside


# ---- where the fovea reaches (sim/nao_kinematics.c, the gaze box) --------
def view_centre(yaw, pitch):
    """Wall point (board coordinates) at the optical axis of CameraTop."""
    def rot(v, yw, p):
        x, y, z = v
        x, z = x * math.cos(p) + z * math.sin(p), -x * math.sin(p) + z * math.cos(p)
        return (x * math.cos(yw) - y * math.sin(yw), x * math.sin(yw) + y * math.cos(yw), z)
    ox, oy, oz = rot((0.05871, 0.0, 0.06364), yaw, pitch)
    oz += 0.1265
    dx, dy, dz = rot((1.0, 0.0, 0.0), yaw, pitch + math.radians(1.2))
    t = (WALL_DISTANCE - ox) / dx
    return (-(oy + t * dy) - BOARD_CENTRE[0], oz + t * dz - BOARD_CENTRE[1])


def reach_polygon(n=40):
    (y0, y1), (p0, p1) = GAZE_YAW, GAZE_PITCH
    pts = [view_centre(y0 + (y1 - y0) * i / n, p0) for i in range(n)]
    pts += [view_centre(y1, p0 + (p1 - p0) * i / n) for i in range(n)]
    pts += [view_centre(y1 - (y1 - y0) * i / n, p1) for i in range(n)]
    pts += [view_centre(y0, p1 - (p1 - p0) * i / n) for i in range(n)]
    return pts


REACH = reach_polygon()


def reachable(x, y):
    return point_in_polygon(REACH, x, y)


# ---- the saturation instinct with a shape at the view centre ------------
def logpolar_points():
    rings, wedges, rin, rout = LOGPOLAR
    w, h = CAMERA
    cx, cy = (w - 1) / 2, (h - 1) / 2
    pts = []
    for ring in range(rings):
        r = math.exp(math.log(rin) + (math.log(rout) - math.log(rin)) * ring / (rings - 1))
        for wedge in range(wedges):
            th = 2 * math.pi * wedge / wedges
            x = min(max(cx + r * math.cos(th), 0.0), w - 1.0)
            y = min(max(cy + r * math.sin(th), 0.0), h - 1.0)
            x0, y0 = min(int(math.floor(x)), w - 2), min(int(math.floor(y)), h - 2)
            pts.append((x0, y0, x - x0, y - y0))
    return pts


LOGPOLAR_POINTS = logpolar_points()


def instinct_at(scene, board, gx, gy):
    """Instinct value with the view centred on board point (gx, gy)."""
    b = scene["boards"][board]
    bw, bh = BOARD_SIZE
    ps = VIEW_W / CAMERA[0]
    cache = {}

    def pixel_sat(i, j):
        if (i, j) not in cache:
            x = gx + (i - (CAMERA[0] - 1) / 2) * ps
            y = gy - (j - (CAMERA[1] - 1) / 2) * ps
            rgb = scene["wall"]
            if abs(x) <= bw / 2 and abs(y) <= bh / 2:
                rgb = b["colour"]
                for s in b["shapes"]:
                    if shape_contains(s, x, y):
                        rgb = s["colour"]
            cache[(i, j)] = filter_saturation_q16(rgb)
        return cache[(i, j)]

    above = 0
    for x0, y0, fx, fy in LOGPOLAR_POINTS:
        v = ((1 - fx) * (1 - fy) * pixel_sat(x0, y0) + fx * (1 - fy) * pixel_sat(x0 + 1, y0)
             + (1 - fx) * fy * pixel_sat(x0, y0 + 1) + fx * fy * pixel_sat(x0 + 1, y0 + 1)) / 65536.0
        above += v > INSTINCT_THRESHOLD
    share = above / len(LOGPOLAR_POINTS)
    return share, min(1.0, share * INSTINCT_GAIN)


# ---- drawing -------------------------------------------------------------
def uniform(rng, lo_hi):
    lo, hi = lo_hi
    return lo + (hi - lo) * rng.random()


def randint(rng, lo, hi):
    return lo + min(int(rng.random() * (hi - lo + 1)), hi - lo)


def shuffled(rng, items):
    items = list(items)
    for i in range(len(items) - 1, 0, -1):
        j = min(int(rng.random() * (i + 1)), i)
        items[i], items[j] = items[j], items[i]
    return items


def fits(shapes, kind, x, y, size):
    r = shape_radius(kind, size)
    bw, bh = BOARD_SIZE
    if abs(x) + r > bw / 2 or abs(y) + r > bh / 2 or not reachable(x, y):
        return False
    for s in shapes:
        if math.hypot(s["x"] - x, s["y"] - y) < shape_radius(s["kind"], s["size"]) + r + MIN_GAP:
            return False
    return True


def draw_layout(rng, kinds, sizes=None, rotate=True):
    """Places shapes of these kinds at drawn positions (rejection sampling)."""
    for _ in range(1000):
        shapes = []
        for i, kind in enumerate(kinds):
            size = sizes[i] if sizes else THESIS_SIZE
            for _ in range(500):
                x, y = uniform(rng, POS_X_RANGE), uniform(rng, POS_Y_RANGE)
                if fits(shapes, kind, x, y, size):
                    break
            else:
                break
            rot = uniform(rng, ROTATION_RANGE) if rotate else 0.0
            shapes.append({"kind": kind, "x": round(x, 3), "y": round(y, 3), "size": round(size, 3),
                           "rot": round(rot, 1), "colour": (0, 0, 0)})
        if len(shapes) == len(kinds):
            return shapes
    raise RuntimeError("no layout fits: the ranges are too tight")


def draw_hues(rng, n, hue_range=(0.0, 360.0), separation=MIN_HUE_SEPARATION):
    for _ in range(1000):
        hues = []
        for _ in range(n):
            for _ in range(200):
                h = uniform(rng, hue_range)
                if all(min(abs(h - o), 360 - abs(h - o)) >= separation for o in hues):
                    hues.append(h)
                    break
        if len(hues) == n:
            return hues
    raise RuntimeError("no hues fit")


def draw_saturated(rng, n, v_ranges, hue_range=(0.0, 360.0), separation=MIN_HUE_SEPARATION):
    hues = draw_hues(rng, n, hue_range, separation)
    return [hsv_colour(h, uniform(rng, SAT_S_RANGE), uniform(rng, v)) for h, v in zip(hues, v_ranges)]


def draw_neutral(rng, v_range):
    return hsv_colour(uniform(rng, (0.0, 360.0)), uniform(rng, NEUTRAL_S_RANGE), uniform(rng, v_range))


def thesis_a(kinds=None):
    return [{"kind": (kinds[i] if kinds else k), "x": x, "y": y, "size": THESIS_SIZE, "rot": r, "colour": (0, 0, 0)}
            for i, (k, x, y, r) in enumerate(THESIS_A)]


def thesis_b(target, colours=None):
    return [{"kind": target, "x": x, "y": y, "size": THESIS_SIZE, "rot": r, "colour": (colours[i] if colours else c)}
            for i, (x, y, r, c) in enumerate(THESIS_B)]


def scene(wall, board, a, b):
    return {"wall": wall, "boards": {"A": {"colour": board, "shapes": a}, "B": {"colour": board, "shapes": b}}}


def board_a_kinds(rng, target, n):
    others = [k for k in KINDS if k != target]
    kinds = shuffled(rng, others)[:n - 1]
    while len(kinds) < n - 1:
        kinds.append(others[min(int(rng.random() * len(others)), len(others) - 1)])
    return shuffled(rng, [target] + kinds)


def moved(rng, target, a_kinds, sizes_a=None, sizes_b=None):
    a = draw_layout(rng, a_kinds, sizes_a)
    b = draw_layout(rng, [target] * BOARD_B_COUNT, sizes_b)
    return a, b


THESIS_COLOURS = [c for (_, _, _, c) in THESIS_B]
THESIS_KINDS = [k for (k, _, _, _) in THESIS_A]


def variants(seed):
    """(name, class, target, split, description, scene) of every variant."""
    out = []

    def rng_of(name):
        return random.Random("%d:%s" % (seed, name))

    def add(name, cls, target, split, desc, sc):
        out.append({"name": name, "class": cls, "target": target, "split": split, "desc": desc, "scene": sc})

    add("thesis", "thesis", "star", "development", "the thesis's scene (exp1.ini): black star, red/green/blue stars",
        scene(THESIS_WALL, THESIS_BOARD, thesis_a(), thesis_b("star")))
    for target, split in (("triangle", "development"), ("square", "held-out"), ("circle", "development"),
                          ("cross", "held-out"), ("hexagon", "held-out")):
        kinds = [("hexagon" if k == "star" else k) for k in THESIS_KINDS] if target == "hexagon" else None
        desc = "thesis layout and colours, %s target" % target
        if kinds:
            desc += " (the black star of board A becomes a hexagon)"
        add("other_target_" + target, "other_target", target, split, desc,
            scene(THESIS_WALL, THESIS_BOARD, thesis_a(kinds), thesis_b(target)))
    for i, split in ((1, "development"), (2, "held-out")):
        rng = rng_of("moved_%d" % i)
        a, b = moved(rng, "star", THESIS_KINDS)
        colours = draw_saturated(rng, BOARD_B_COUNT, shuffled(rng, SAT_V_BANDS))
        b_own = [dict(s, colour=c) for s, c in zip(b, colours)]
        add("moved_colours_%d" % i, "moved_colours", "star", split,
            "thesis shapes moved and rotated (layout %d), drawn dark/mid/bright saturated colours" % i,
            scene(THESIS_WALL, THESIS_BOARD, a, b_own))
        b_thesis = [dict(s, colour=c) for s, c in zip(b, THESIS_COLOURS)]
        add("moved_thesis_colours_%d" % i, "moved_thesis_colours", "star", split,
            "thesis shapes moved and rotated (layout %d), the thesis's red/green/blue" % i,
            scene(THESIS_WALL, THESIS_BOARD, a, b_thesis))
    for i, split in ((1, "development"), (2, "held-out")):
        rng = rng_of("resized_%d" % i)
        sa = [uniform(rng, SIZE_RANGE) for _ in THESIS_KINDS]
        sb = [uniform(rng, SIZE_RANGE) for _ in range(BOARD_B_COUNT)]
        a, b = moved(rng, "star", THESIS_KINDS, sa, sb)
        b = [dict(s, colour=c) for s, c in zip(b, THESIS_COLOURS)]
        add("resized_%d" % i, "resized", "star", split,
            "thesis shapes moved, rotated and resized, the thesis's red/green/blue", scene(THESIS_WALL, THESIS_BOARD, a, b))
    for name, split, wall_v, board_v in (("light", "development", (0.75, 0.95), (0.85, 1.00)),
                                         ("dark", "held-out", (0.10, 0.30), (0.55, 0.70))):
        rng = rng_of("background_" + name)
        wall, board = draw_neutral(rng, wall_v), draw_neutral(rng, board_v)
        add("background_" + name, "background", "star", split,
            "thesis boards, %s wall %d %d %d and boards %d %d %d" % ((name,) + wall + board),
            scene(wall, board, thesis_a(), thesis_b("star")))
    rng = rng_of("colour_dark")
    dark = draw_saturated(rng, BOARD_B_COUNT, [DARK_V_RANGE] * BOARD_B_COUNT)
    add("colour_dark", "colour", "star", "development", "thesis layout, three dark saturated stars",
        scene(THESIS_WALL, THESIS_BOARD, thesis_a(), thesis_b("star", dark)))
    rng = rng_of("colour_bright")
    bright = draw_saturated(rng, BOARD_B_COUNT, [BRIGHT_V_RANGE] * BOARD_B_COUNT, BRIGHT_HUE_RANGE, 40.0)
    add("colour_bright", "colour", "star", "held-out", "thesis layout, three bright (high-luma) saturated stars",
        scene(THESIS_WALL, THESIS_BOARD, thesis_a(), thesis_b("star", bright)))
    for n, target, split in ((4, "triangle", "development"), (6, "circle", "development"),
                             (7, "hexagon", "held-out")):
        name = "layout_%d_%s" % (n, target)
        rng = rng_of(name)
        a, b = moved(rng, target, board_a_kinds(rng, target, n))
        b = [dict(s, colour=c) for s, c in zip(b, THESIS_COLOURS)]
        add(name, "layout", target, split, "%d board-A shapes (kinds may repeat), %s target, thesis colours" % (n, target),
            scene(THESIS_WALL, THESIS_BOARD, a, b))
    for i, split in ((1, "development"), (2, "held-out")):
        rng = rng_of("mixed_%d" % i)
        target = KINDS[min(int(rng.random() * len(KINDS)), len(KINDS) - 1)]
        n = randint(rng, *BOARD_A_COUNT_RANGE)
        kinds = board_a_kinds(rng, target, n)
        sa = [uniform(rng, SIZE_RANGE) for _ in kinds]
        sb = [uniform(rng, SIZE_RANGE) for _ in range(BOARD_B_COUNT)]
        a, b = moved(rng, target, kinds, sa, sb)
        colours = draw_saturated(rng, BOARD_B_COUNT, shuffled(rng, SAT_V_BANDS))
        b = [dict(s, colour=c) for s, c in zip(b, colours)]
        wall, board = draw_neutral(rng, WALL_V_RANGE), draw_neutral(rng, BOARD_V_RANGE)
        add("mixed_%d" % i, "mixed", target, split,
            "%d board-A shapes, %s target, drawn sizes, colours and background" % (n, target),
            scene(wall, board, a, b))
    return out


# ---- checks --------------------------------------------------------------
def check(v):
    """Asserts the variant's invariants; returns the header's check lines."""
    sc, target, name = v["scene"], v["target"], v["name"]
    lines = []
    for what, rgb in (("wall", sc["wall"]), ("boards", sc["boards"]["A"]["colour"])):
        s = filter_saturation(rgb)
        assert s <= MAX_NEUTRAL_SATURATION < INSTINCT_THRESHOLD, "%s: %s saturation %.3f" % (name, what, s)
        lines.append("%s %3d %3d %3d: filter saturation %.3f, luma %.3f" % ((what,) + tuple(rgb) + (s, luma(rgb))))
    a, b = sc["boards"]["A"]["shapes"], sc["boards"]["B"]["shapes"]
    assert sum(s["kind"] == target for s in a) == 1, name + ": the target must be on board A once"
    assert len(b) >= 1 and all(s["kind"] == target for s in b), name + ": board B holds target shapes only"
    for board in (a, b):
        for i, s in enumerate(board):
            assert s["kind"] in KINDS
            r = shape_radius(s["kind"], s["size"])
            assert abs(s["x"]) + r <= BOARD_SIZE[0] / 2 and abs(s["y"]) + r <= BOARD_SIZE[1] / 2, name + ": off the board"
            assert reachable(s["x"], s["y"]), name + ": a shape the fovea cannot reach"
            for t in board[:i]:
                d = math.hypot(s["x"] - t["x"], s["y"] - t["y"])
                assert d >= r + shape_radius(t["kind"], t["size"]) + MIN_GAP - 1e-9, name + ": shapes too close"
                assert d > 2 * FOVEA_RADIUS, name + ": two shapes at the fovea at once"
    for s in a:
        assert s["colour"] == (0, 0, 0)
        share, inst = instinct_at(sc, "A", s["x"], s["y"])
        assert inst == 0.0, "%s: board-A %s triggers the instinct (%.3f)" % (name, s["kind"], inst)
    for s in b:
        sat = filter_saturation(s["colour"])
        assert sat > MIN_COLOUR_SATURATION > INSTINCT_THRESHOLD, "%s: colour %s saturation %.3f" % (name, s["colour"], sat)
        share, inst = instinct_at(sc, "B", s["x"], s["y"])
        assert inst == 1.0, "%s: board-B %s %s gives instinct %.3f" % (name, s["kind"], s["colour"], inst)
        lines.append("board B %3d %3d %3d: filter saturation %.3f, luma %.3f, at the view centre %4.1f%% "
                     "of cells above %.2f -> instinct %.2f" % (tuple(s["colour"]) + (sat, luma(s["colour"]), 100 * share,
                                                                  INSTINCT_THRESHOLD, inst)))
    lines.append("board A: every black shape at the view centre -> instinct 0")
    return lines


def check_robot(path, weakest):
    """The robot file's saturation instinct still fires on the weakest colour."""
    thr = None
    section = None
    with open(path) as f:
        for line in f:
            line = line.split(";")[0].split("#")[0].strip()
            if line.startswith("["):
                section = line
            elif section == "[instinct saturation]" and line.startswith("threshold") and "=" in line:
                thr = float(line.split("=", 1)[1])
    if thr is None:
        sys.exit("make_exp1_variants: %s: no [instinct saturation] threshold" % path)
    if not thr < weakest:
        sys.exit("make_exp1_variants: %s: threshold %g is not below the weakest board-B colour's saturation %.3f"
                 % (path, thr, weakest))


# ---- writing ---------------------------------------------------------------
def fmt(x, digits=3):
    s = "%.*f" % (digits, x)
    return "0." + "0" * digits if s == "-0." + "0" * digits else s


RANGE_NAMES = ("POS_X_RANGE", "POS_Y_RANGE", "ROTATION_RANGE", "SIZE_RANGE", "MIN_GAP", "BOARD_A_COUNT_RANGE",
               "BOARD_B_COUNT", "SAT_S_RANGE", "SAT_V_BANDS", "DARK_V_RANGE", "BRIGHT_V_RANGE", "BRIGHT_HUE_RANGE",
               "MIN_HUE_SEPARATION", "NEUTRAL_S_RANGE", "WALL_V_RANGE", "BOARD_V_RANGE", "MIN_COLOUR_SATURATION",
               "MAX_NEUTRAL_SATURATION", "INSTINCT_THRESHOLD", "INSTINCT_GAIN")


def range_lines():
    g = globals()

    def show(v):
        if isinstance(v, float):
            return fmt(v)
        if isinstance(v, tuple):
            return "(" + ", ".join(show(x) for x in v) + ")"
        return str(v)
    return ["%s = %s" % (n, show(g[n])) for n in RANGE_NAMES]


def write_scene(path, v, seed, check_lines):
    sc = v["scene"]
    out = ["; Experiment 1 variant '%s' (class %s, target %s, %s)." % (v["name"], v["class"], v["target"], v["split"]),
           "; %s." % v["desc"],
           "; Generated by scripts/make_exp1_variants.py --seed %d: do not edit, rerun it." % seed,
           "; Fixed as in exp1.ini: wall at %s m, boards %s x %s m, phases A/B/A from steps %s."
           % (fmt(WALL_DISTANCE, 1), fmt(BOARD_SIZE[0], 2), fmt(BOARD_SIZE[1], 2),
              " ".join(str(p) for p, _ in PHASES)),
           "; Ranges drawn from (board coordinates in m, angles in degrees, colours HSV):"]
    out += [";   " + line for line in range_lines()]
    out.append("; Checked by the generator (saturation as lib/src/filters.c computes it):")
    out += [";   " + line for line in check_lines]
    out += ["", "[scene]", "background = %d %d %d" % sc["wall"], "wall_distance = %s" % fmt(WALL_DISTANCE, 1),
            "camera_width = %d" % CAMERA[0], "camera_height = %d" % CAMERA[1], "head = 0 0", "arm = 1.5 -0.1 0 0.0349"]
    for name in ("A", "B"):
        b = sc["boards"][name]
        out += ["", "[board %s]" % name, "size = %s %s" % (fmt(BOARD_SIZE[0], 2), fmt(BOARD_SIZE[1], 2)),
                "centre = %s %s" % (fmt(BOARD_CENTRE[0], 2), fmt(BOARD_CENTRE[1], 2)),
                "colour = %d %d %d" % b["colour"]]
        for s in b["shapes"]:
            out += ["", "[shape %s]" % name, "kind = %s" % s["kind"], "colour = %d %d %d" % tuple(s["colour"]),
                    "centre = %s %s" % (fmt(s["x"]), fmt(s["y"])), "size = %s" % fmt(s["size"]),
                    "rotation = %s" % fmt(s["rot"], 1)]
    for step, board in PHASES:
        out += ["", "[phase]", "from_step = %d" % step, "board = %s" % board]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def write_split(path, vs, seed):
    dev = sum(v["split"] == "development" for v in vs)
    out = ["; The variant suite of experiment 1 (issue 13) and its development / held-out split:",
           "; %d variants, %d development, %d held-out. Generated by scripts/make_exp1_variants.py"
           % (len(vs), dev, len(vs) - dev),
           "; --seed %d together with the scene files: do not edit, rerun it." % seed,
           "; target = the shape kind of board B's saturated shapes; target_on_a = how many shapes",
           "; of that kind board A holds. Classes:"]
    out += [";   %s: %s" % c for c in CLASSES]
    out += ["", "[generator]", "script = scripts/make_exp1_variants.py", "seed = %d" % seed]
    for v in vs:
        out += ["", "[variant %s]" % v["name"], "scene = %s.ini" % v["name"], "split = %s" % v["split"],
                "target = %s" % v["target"], "target_on_a = 1", "class = %s" % v["class"],
                "description = %s" % v["desc"]]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description="Writes the experiment-1 variant scenes and their split.")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--out", default=os.path.join(root, "config", "scenes", "variants"))
    ap.add_argument("--robot", default=os.path.join(root, "config", "robots", "nao_sim.ini"),
                    help="robot file whose saturation threshold is checked ('' = none)")
    args = ap.parse_args()
    vs = variants(args.seed)
    assert len({v["name"] for v in vs}) == len(vs)
    assert set(KINDS) <= {v["target"] for v in vs}, "every shape kind is a target at least once"
    for cls in ("other_target", "moved_colours", "moved_thesis_colours"):
        assert any(v["class"] == cls and v["split"] == "held-out" for v in vs), cls + " has no held-out variant"
    checks = [check(v) for v in vs]
    weakest = min(filter_saturation(s["colour"]) for v in vs for s in v["scene"]["boards"]["B"]["shapes"])
    if args.robot and os.path.exists(args.robot):
        check_robot(args.robot, weakest)
    os.makedirs(args.out, exist_ok=True)
    for v, lines in zip(vs, checks):
        write_scene(os.path.join(args.out, v["name"] + ".ini"), v, args.seed, lines)
    write_split(os.path.join(args.out, "split.ini"), vs, args.seed)
    print("make_exp1_variants: %d variants (seed %d) in %s" % (len(vs), args.seed, args.out))


if __name__ == "__main__":
    main()
