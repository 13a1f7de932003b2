#!/usr/bin/env python3
"""Compares the JSON lines agent_replay printed on several platforms (one
file per platform, named after it): prints each run and the Cortex-M4's
instructions per stage; exits 1 unless every command-stream and signal
checksum agrees (and the checksum of the frames read, for a log's). Used by
scripts/board-check.sh."""
import json
import os
import sys


runs = {os.path.basename(p)[:-5]: json.load(open(p)) for p in sys.argv[1:]}
agent = runs["x86-64"]["agent"]
for name, r in runs.items():
    inputs = f"inputs {r['inputs']}, " if "inputs" in r else ""
    print(f"  {agent} {name:10s} {r['steps']} steps: {inputs}commands {r['commands']}, signals {r['signals']}, "
          f"{r['categories']} categories, arena {r['arena_bytes']} bytes")
ips = runs["cortex-m4"]["instructions_per_step"]
print(f"  {agent} cortex-m4 instructions per step: " + ", ".join(f"{k} {v}" for k, v in ips.items()))
same = len({(r.get("inputs"), r["commands"], r["signals"]) for r in runs.values()}) == 1
print(f"board-check: {agent}: " + (f"the {len(runs)} platforms agree" if same else "MISMATCH between platforms"))
sys.exit(0 if same else 1)
