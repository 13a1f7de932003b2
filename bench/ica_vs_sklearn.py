#!/usr/bin/env python3
"""FastICA benchmark: IDRA (fixed and float builds) against scikit-learn on
the same data, side by side in one run. Not a test.

    meson setup build-bench -Dnative=true -Dbuildtype=release
    meson test -C build-bench --benchmark --verbose      # or run this script directly

The script makes a virtual environment (default build/.venv-bench) with
numpy and scikit-learn if it is missing, re-runs itself inside it with every
BLAS/OpenMP pool limited to one thread, generates k Laplacian sources mixed
into dim values (seeded), writes them for bench_ica, times
sklearn.decomposition.FastICA(n_components=k, fun='logcosh',
algorithm='parallel', whiten='unit-variance', tol=1e-5) and both C builds,
and prints times, ratios and Amari indices (best of REPEAT runs each).
"""

import argparse
import os
import struct
import subprocess
import sys
import time
import venv

CASES = [(2000, 64, 32), (2000, 1024, 32)]
TARGETS = {"float": 0.25, "fixed": 0.5}  # time ratio to scikit-learn, 2,000 x 1,024 -> 32
THREAD_VARS = ["OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
               "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS"]


def ensure_venv(path):
    py = os.path.join(path, "bin", "python")
    if not os.path.exists(py):
        print(f"creating {path} (numpy, scikit-learn)", flush=True)
        venv.EnvBuilder(with_pip=True).create(path)
    check = subprocess.run([py, "-c", "import numpy, sklearn, threadpoolctl"], capture_output=True)
    if check.returncode != 0:
        subprocess.run([py, "-m", "pip", "install", "-q", "numpy", "scikit-learn"], check=True)
    return py


def amari(p):
    import numpy as np
    p = np.abs(p)
    k = p.shape[0]
    rows = (p.sum(axis=1) / p.max(axis=1) - 1).sum()
    cols = (p.sum(axis=0) / p.max(axis=0) - 1).sum()
    return (rows + cols) / (2 * k * (k - 1))


def make_data(n, dim, k, seed, path):
    import numpy as np
    rng = np.random.default_rng(seed)
    s = rng.laplace(size=(n, k)) / np.sqrt(2.0)
    a = rng.uniform(-1.0, 1.0, size=(dim, k))
    x = s @ a.T
    with open(path, "wb") as f:
        f.write(b"IDRAICA1")
        f.write(struct.pack("<3i", n, dim, k))
        f.write(np.ascontiguousarray(x, dtype="<f8").tobytes())
        f.write(np.ascontiguousarray(a, dtype="<f8").tobytes())
    return x, a


def time_sklearn(x, a, k, repeat):
    import warnings
    from sklearn.decomposition import FastICA
    best, result = None, None
    for r in range(repeat):
        ica = FastICA(n_components=k, fun="logcosh", algorithm="parallel", whiten="unit-variance",
                      tol=1e-5, max_iter=200, random_state=r)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t0 = time.perf_counter()
            ica.fit(x)
            dt = (time.perf_counter() - t0) * 1e3
        if best is None or dt < best:
            best = dt
            result = (amari(ica.components_ @ a), ica.n_iter_)
    return best, result[0], result[1]


def run_c(exe, path, repeat):
    out = subprocess.run([exe, path, str(repeat)], check=True, capture_output=True, text=True).stdout
    return dict(item.split("=", 1) for item in out.split())


def inner(args):
    import numpy as np  # noqa: F401  (inside the venv)
    try:
        from threadpoolctl import threadpool_info
        pools = ", ".join(f"{p['internal_api']} {p.get('version', '')} {p['num_threads']} thread(s)"
                          for p in threadpool_info())
    except Exception:  # pragma: no cover
        pools = "unknown"
    import sklearn
    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}; pools: {pools}")
    print(f"machine: {os.cpu_count()} cores; IDRA binaries: {args.fixed}, {args.float}")
    os.makedirs(args.work, exist_ok=True)
    rows = []
    for n, dim, k in CASES:
        path = os.path.join(args.work, f"ica_bench_{n}x{dim}_{k}.bin")
        x, a = make_data(n, dim, k, 12345, path)
        repeat = args.repeat if dim <= 256 else max(1, args.repeat // 2 + 1)
        sk_ms, sk_amari, sk_iter = time_sklearn(x, a, k, repeat)
        rows.append((f"{n}x{dim}->{k}", "scikit-learn", sk_ms, 1.0, sk_amari, sk_iter))
        for build, exe in (("float", args.float), ("fixed", args.fixed)):
            r = run_c(exe, path, repeat)
            ms = float(r["best_ms"])
            rows.append((f"{n}x{dim}->{k}", f"idra {build}", ms, ms / sk_ms, float(r["amari"]), int(r["iterations"])))
    print()
    print(f"{'case':<16}{'implementation':<16}{'best ms':>10}{'ratio':>8}{'amari':>9}{'amari/sk':>10}{'iter':>6}")
    sk = {}
    verdicts = []
    for case, impl, ms, ratio, am, it in rows:
        if impl == "scikit-learn":
            sk[case] = am
        rel = am / sk[case]
        print(f"{case:<16}{impl:<16}{ms:>10.1f}{ratio:>8.3f}{am:>9.4f}{rel:>10.2f}{it:>6}")
        if case.startswith("2000x1024") and impl.startswith("idra"):
            build = impl.split()[1]
            ok = ratio <= TARGETS[build] and rel <= 1.5
            verdicts.append(f"{build}: time ratio {ratio:.3f} (target <= {TARGETS[build]}), "
                            f"amari {rel:.2f}x scikit-learn's (target <= 1.5): {'met' if ok else 'NOT met'}")
    print()
    for v in verdicts:
        print("target 2000x1024->32 " + v)
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument("--venv", default=os.path.join(here, "..", "build", ".venv-bench"))
    p.add_argument("--fixed", required=True, help="bench_ica built against the fixed build")
    p.add_argument("--float", required=True, help="bench_ica built against the float build")
    p.add_argument("--work", default=os.path.join(here, "..", "build", "bench"), help="folder for the data files")
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.inner:
        return inner(args)
    py = ensure_venv(os.path.abspath(args.venv))
    env = dict(os.environ)
    for var in THREAD_VARS:
        env[var] = "1"
    # Settings some hosts use to work around old OpenBLAS bugs slow a current
    # numpy down: drop them for this measurement only.
    env.pop("OPENBLAS_CORETYPE", None)
    env.pop("OPENBLAS_L2_SIZE", None)
    cmd = [py, os.path.abspath(__file__), "--inner", "--fixed", args.fixed, "--float", args.float,
           "--work", args.work, "--repeat", str(args.repeat), "--venv", args.venv]
    return subprocess.run(cmd, env=env).returncode


if __name__ == "__main__":
    sys.exit(main())
