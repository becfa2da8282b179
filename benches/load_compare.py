"""Loading a demonstration CSV: ``segreplay.Demonstration.load`` beside ``numpy.loadtxt``, in one run.

Run: ``python benches/load_compare.py [--quick] [--repeats N]`` (after ``pip install .``).

Writes two 60 s, 1 kHz demonstrations (60 001 rows) with the project's own
writer (``Demonstration.save``: full float64 precision), one with DESIGN.md's
7 columns ``t,x,y,z,fx,fy,fz`` and one with 11 (``+ q1,q2,tau1,tau2``), then
times, best of N in the same process:

- ``numpy.loadtxt(path, delimiter=",", skiprows=1)``: what a user would
  otherwise call (it only parses: no header check, no validation);
- ``segreplay.Demonstration.load(path)``: the whole load (the Rust parse, the
  header's column layout, the checks of ``t``, ``p``, ``f``, ``q``, ``tau``);
- the Python row scanner that reports the first bad row when the fast parse
  fails (``segreplay.fileio._scan``), for scale: the loader parsed this way
  before the Rust reader.

Wall and CPU time of this thread are both printed (the parse runs on this
thread with the GIL released, so the thread's CPU time counts all of it).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

import numpy as np

import segreplay as sr
from compare import best_time, cpu_name  # benches/compare.py, beside this script
from segreplay import fileio

TARGET = 1.7
"""Required speed of Demonstration.load relative to numpy.loadtxt."""


def recording(joints: bool, seconds: float = 60.0, rate: float = 1000.0) -> sr.Demonstration:
    """A seeded demonstration-like recording: smooth motion around a pose, noisy forces."""
    rng = np.random.default_rng(12)
    n = round(seconds * rate) + 1
    t = np.arange(n) / rate
    p = np.array([0.45, 0.0, 0.12]) + 0.05 * np.sin(np.outer(t, [0.7, 1.1, 0.3]))
    p += 2e-6 * rng.standard_normal((n, 3))
    f = np.array([0.5, 0.0, -8.0]) * (1.0 + 0.2 * np.sin(2.0 * t))[:, None]
    f += 0.05 * rng.standard_normal((n, 3))
    q = tau = None
    if joints:
        q = np.column_stack([0.3 + 0.2 * np.sin(t), -1.2 + 0.1 * np.cos(t)])
        tau = 2.0 * np.column_stack([np.cos(t), np.sin(t)]) + 0.01 * rng.standard_normal((n, 2))
    return sr.Demonstration(t, p, f, q, tau)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 7 (noisier)")
    ap.add_argument("--repeats", type=int, help="best of this many (default 7, 3 with --quick)")
    args = ap.parse_args()
    repeats = args.repeats or (3 if args.quick else 7)
    versions = f"numpy {np.__version__}; segreplay {sr.__version__}"
    print(f"machine: {cpu_name()}, {os.cpu_count()} cores; {versions}")
    print(f"load average {os.getloadavg()[0]:.2f}; best of {repeats}")
    head = f"{'file':30s} {'clock':>5s} {'loadtxt s':>10s} {'load s':>9s} {'ratio':>7s}"
    print(f"{head}  {'scanner s':>9s}  target")
    worst = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        for joints in (False, True):
            demo = recording(joints)
            path = Path(tmp) / f"demo{11 if joints else 7}.csv"
            demo.save(path)
            loaded = sr.Demonstration.load(path)
            ref = np.loadtxt(path, delimiter=",", skiprows=1)
            assert np.array_equal(loaded.p, ref[:, 1:4]) and np.array_equal(loaded.f, ref[:, 4:7])
            t_np = best_time(lambda path=path: np.loadtxt(path, delimiter=",", skiprows=1), repeats)
            t_sr = best_time(lambda path=path: sr.Demonstration.load(path), repeats)
            data = path.read_bytes()
            t_scan = best_time(lambda path=path, data=data: fileio._scan(path, data), max(1, repeats // 3))
            cols = ref.shape[1]
            name = f"{len(ref)} rows x {cols} cols ({len(data) / 1e6:.1f} MB)"
            for j, clock in enumerate(("wall", "cpu")):
                ratio = t_np[j] / t_sr[j]
                worst = min(worst, ratio)
                ok = "ok" if ratio >= TARGET else "MISSED"
                print(
                    f"{name:30s} {clock:>5s} {t_np[j]:10.4f} {t_sr[j]:9.4f} {ratio:6.2f}x  {t_scan[j]:9.4f}"
                    f"  >= {TARGET}x {ok}"
                )
    print(f"slowest ratio {worst:.2f}x (target {TARGET}x)")


if __name__ == "__main__":
    main()
