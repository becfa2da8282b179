"""Side-by-side speed of segreplay's kernels against NumPy, in one run.

Run: ``python benches/compare.py [--quick]`` (after ``pip install .``).

Prints, per kernel, the best-of-R wall time of segreplay and of the NumPy
reference a user would otherwise write, on the same data in the same
process, and their ratio. Both sides run single-threaded (BLAS threads are
pinned to 1). The NumPy references are those of the project's
``numpy_reference.py``: ``numpy.linalg.svd`` on a (N,3,3) stack, and the
prefix-sum rolling least squares (``wls_prefix``), reproduced below so that
this script needs nothing outside the repository.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np

import segreplay as sr


def regressor(p: np.ndarray, dt: float) -> np.ndarray:
    """``[1, p, p', p'']`` with np.gradient derivatives (as numpy_reference.py)."""
    v = np.gradient(p, dt, axis=0)
    a = np.gradient(v, dt, axis=0)
    return np.hstack([np.ones((len(p), 1)), p, v, a])


def wls_prefix(phi: np.ndarray, f: np.ndarray, w: np.ndarray, window: int, ridge: float = 1e-9) -> np.ndarray:
    """The NumPy prefix-sum rolling WLS of numpy_reference.py (cumsum, window differences, batched solve)."""
    n, k = phi.shape
    h = window // 2
    a = np.cumsum(w[:, None, None] * phi[:, :, None] * phi[:, None, :], axis=0)
    b = np.cumsum(w[:, None, None] * phi[:, :, None] * f[:, None, :], axis=0)
    a = np.concatenate([np.zeros((1, k, k)), a])
    b = np.concatenate([np.zeros((1, k, f.shape[1])), b])
    lo = np.arange(h, n - h) - h
    hi = lo + 2 * h
    aw = a[hi] - a[lo] + ridge * np.eye(k)
    bw = b[hi] - b[lo]
    out = np.zeros((n, k, f.shape[1]))
    out[h : n - h] = np.linalg.solve(aw, bw)
    return out


def best_time(fn: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Best-of-``repeats`` wall time and CPU time of this thread, s.

    Both sides run on this one thread (segreplay releases the GIL but does
    not start threads), so the thread's CPU time is the fairer figure on a
    shared machine: it does not count the time another process held the
    core.
    """
    wall = cpu = float("inf")
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        wall = min(wall, time.perf_counter() - t0)
        cpu = min(cpu, time.thread_time() - c0)
    return wall, cpu


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats (noisier)")
    args = ap.parse_args()
    repeats = 3 if args.quick else 7
    rng = np.random.default_rng(0)
    print(
        f"machine: {cpu_name()}, {os.cpu_count()} cores; numpy {np.__version__}; segreplay {sr.__version__}"
    )
    rows: list[tuple[str, tuple[float, float], tuple[float, float], int, str]] = []

    # svd3: 300 000 matrices.
    n = 300_000
    mats = rng.standard_normal((n, 3, 3))
    t_np = best_time(lambda: np.linalg.svd(mats), repeats)
    t_sr = best_time(lambda: sr.svd3(mats), repeats)
    rows.append(("svd3 (300k 3x3)", t_np, t_sr, n, "M matrices/s"))

    # rolling WLS: N = 60 000, k = 10, m = 3, W = 100 (numpy_reference.py's data).
    n, window, dt = 60_000, 100, 1e-3
    t = np.arange(n) * dt
    p = np.stack([0.3 + 0.05 * np.sin(t), 0 * t, 0.2 + 1e-3 * np.sin(7 * t)], 1)
    p += 1e-6 * rng.standard_normal((n, 3))
    stiff = np.diag([0.0, 0.0, 2e4])
    f = (p - p.mean(0)) @ stiff.T + 0.05 * rng.standard_normal((n, 3))
    phi = regressor(p, dt)
    w = np.ones(n)
    t_np = best_time(lambda: wls_prefix(phi, f, w, window), repeats)
    t_sr = best_time(lambda: sr.rolling_wls(phi, f, window, weights=w, ridge=1e-9), repeats)
    rows.append(("rolling_wls (N=60k, k=10, m=3, W=100)", t_np, t_sr, n, "M samples/s"))
    # The same with the per-window rank and cond (which the reference does not
    # compute): with a ridge, a second (unridged) factorisation per window.
    t_sd = best_time(lambda: sr.rolling_wls_diagnostics(phi, f, window, weights=w, ridge=1e-9), repeats)
    rows.append(("  + diagnostics (rolling_wls_diagnostics)", t_np, t_sd, n, "M samples/s"))

    print(f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'kernel':40s} {'clock':>5s} {'numpy s':>10s} {'segreplay s':>12s} {'ratio':>8s}  throughput")
    for name, a, b, count, unit in rows:
        for j, clock in enumerate(("wall", "cpu")):
            thr = f"{count / b[j] / 1e6:.2f} {unit}"
            print(f"{name:40s} {clock:>5s} {a[j]:10.4f} {b[j]:12.5f} {a[j] / b[j]:7.1f}x  {thr}")


if __name__ == "__main__":
    main()
