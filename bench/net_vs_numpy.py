#!/usr/bin/env python3
"""Projection + activations (1,024 -> 32 components, L2, 128 categories) of
both C builds against a float32 numpy matrix-vector product of the same
shape (32 x 1,024 @ 1,024), measured in one run. Not a test.

    meson test -C build-bench --benchmark --verbose net_vs_numpy

Makes (or reuses) a virtual environment with numpy, re-runs itself inside it
with BLAS limited to one thread, runs `bench_net_BUILD --proj-only` for each
build and prints times and ratios (target: <= 10 us in the fixed build).
"""

import argparse
import os
import subprocess
import sys
import timeit
import venv

THREAD_VARS = ["OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS"]


def ensure_venv(path):
    py = os.path.join(path, "bin", "python")
    if not os.path.exists(py):
        print(f"creating {path} (numpy)", flush=True)
        venv.EnvBuilder(with_pip=True).create(path)
    if subprocess.run([py, "-c", "import numpy"], capture_output=True).returncode != 0:
        subprocess.run([py, "-m", "pip", "install", "-q", "numpy"], check=True)
    return py


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--venv", required=True)
    ap.add_argument("--fixed", required=True)
    ap.add_argument("--float", required=True)
    ap.add_argument("--inside", action="store_true")
    a = ap.parse_args()
    if not a.inside:
        py = ensure_venv(a.venv)
        env = dict(os.environ, **{v: "1" for v in THREAD_VARS})
        sys.exit(subprocess.run([py, __file__, "--inside"] + sys.argv[1:], env=env).returncode)
    import numpy as np
    rng = np.random.default_rng(1)
    m = rng.standard_normal((32, 1024)).astype(np.float32)
    x = rng.standard_normal(1024).astype(np.float32)
    n = 20000
    np_ns = min(timeit.repeat(lambda: m @ x, number=n, repeat=5)) / n * 1e9
    print(f"numpy float32 32x1024 @ 1024: {np_ns / 1e3:.2f} us (numpy {np.__version__}, 1 thread)")
    for build, exe in (("fixed", a.fixed), ("float", a.float)):
        out = subprocess.run([exe, "--proj-only"], capture_output=True, text=True, check=True).stdout
        f = dict(kv.split("=") for kv in out.split())
        ns = float(f["proj_act_ns"])
        print(f"{build:5s} proj+act ({f['components']} comp., {f['categories']} cat.): {ns / 1e3:6.2f} us = "
              f"{ns / np_ns:5.2f} x numpy mat-vec; C float32 mat-vec {float(f['c_matvec_ns']) / 1e3:.2f} us"
              + ("   (target <= 10 us)" if build == "fixed" else ""))


if __name__ == "__main__":
    main()
