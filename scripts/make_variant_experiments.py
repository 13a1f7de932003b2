#!/usr/bin/env python3
"""Writes the experiment files of the variant suite (issue 13): for every
[variant NAME] of config/scenes/variants/split.ini, one file per feed,
config/experiments/variants/NAME_FEED.ini, naming the variant's scene, its
target, split and class, and the feed's net (gray: config/nets/exp1.ini,
spectrum: config/nets/exp1_spectrum.ini). The protocol is the thesis's
(the defaults of an experiment file). Deterministic: rerun after the
variants change; test sim_variants checks the files are up to date.

    scripts/make_variant_experiments.py [--check]"""

import configparser
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPLIT = os.path.join(ROOT, "config", "scenes", "variants", "split.ini")
OUT = os.path.join(ROOT, "config", "experiments", "variants")
FEEDS = {"gray": "exp1.ini", "spectrum": "exp1_spectrum.ini"}


def files():
    ini = configparser.ConfigParser(inline_comment_prefixes=(";", "#"), interpolation=None)
    ini.read(SPLIT)
    out = {}
    for section in ini.sections():
        if not section.startswith("variant "):
            continue
        name = section.split(None, 1)[1]
        v = ini[section]
        for feed, net in FEEDS.items():
            out[f"{name}_{feed}.ini"] = (
                f"; variant {name} of experiment 1, {feed} feed: {v['description']}\n"
                f"; written by scripts/make_variant_experiments.py from config/scenes/variants/split.ini\n"
                "[experiment]\n"
                f"name = {name}_{feed}\n"
                "kind = new_goals\n"
                "robot = ../../robots/nao_sim.ini\n"
                f"net = ../../nets/{net}\n"
                f"scene = ../../scenes/variants/{v['scene']}\n"
                "seeds = 0 1 2 3 4\n"
                f"target = {v['target']}\n"
                f"split = {v['split']}\n"
                f"class = {v['class']}\n")
    return out


def main():
    check = "--check" in sys.argv[1:]
    want = files()
    os.makedirs(OUT, exist_ok=True)
    have = {f for f in os.listdir(OUT) if f.endswith(".ini")}
    bad = sorted(have - set(want))
    for name, text in sorted(want.items()):
        path = os.path.join(OUT, name)
        old = open(path).read() if os.path.exists(path) else None
        if old != text:
            bad.append(name)
            if not check:
                with open(path, "w") as f:
                    f.write(text)
    if check and bad:
        sys.exit("out of date (rerun scripts/make_variant_experiments.py): " + " ".join(bad))
    print(f"{len(want)} experiment files in {os.path.relpath(OUT, ROOT)}" + (" (up to date)" if check else ""))


if __name__ == "__main__":
    main()
