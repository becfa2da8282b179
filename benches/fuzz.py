"""The long fuzz run, outside CI: every fuzz target with many more inputs, and their counts.

Run: ``python benches/fuzz.py [--cases N] [--examples M]`` from the repository
root (after ``pip install -e '.[test]'`` or ``maturin develop --release``).

- Rust (proptest, release build): ``cargo test --release -p segreplay --test
  fuzz_loaders --test fuzz_entry_points`` with ``SEGREPLAY_FUZZ_CASES=N``
  (default 100 000): each target runs ``N × weight`` cases (the CSV reader,
  svd3 and rolling WLS the full N; the simulation targets a small share).
- Python (hypothesis): ``pytest tests/test_fuzz_loaders.py
  tests/test_fuzz_api.py`` with ``SEGREPLAY_FUZZ_EXAMPLES=M`` (default
  20 000), the same weighting.

Inside CI the same targets run a few thousand seeded inputs in all
(``PROPTEST_RNG_SEED``, ``SEGREPLAY_CI=1``). Prints the inputs each target
ran and the totals; exits non-zero if any target failed.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(cmd: list[str], env: dict[str, str]) -> tuple[int, float]:
    print("$", " ".join(cmd), flush=True)
    start = time.perf_counter()
    code = subprocess.call(cmd, cwd=ROOT, env={**os.environ, **env})
    return code, time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=100_000, help="Rust cases per full-weight target")
    ap.add_argument("--examples", type=int, default=20_000, help="Python examples per full-weight target")
    ap.add_argument("--skip-rust", action="store_true")
    ap.add_argument("--skip-python", action="store_true")
    args = ap.parse_args()
    counts: dict[str, dict[str, int]] = {"rust": {}, "python": {}}
    failed = False
    with tempfile.TemporaryDirectory() as tmp:
        if not args.skip_rust:
            report = Path(tmp) / "rust.txt"
            cmd = ["cargo", "test", "--release", "-p", "segreplay", "--test", "fuzz_loaders"]
            cmd += ["--test", "fuzz_entry_points", "--", "--nocapture"]
            env = {"SEGREPLAY_FUZZ_CASES": str(args.cases), "SEGREPLAY_FUZZ_REPORT": str(report)}
            code, took = run(cmd, env)
            failed |= code != 0
            for line in report.read_text().splitlines() if report.exists() else []:
                name, n = line.rsplit(" ", 1)
                counts["rust"][name] = counts["rust"].get(name, 0) + int(n)
            print(f"rust: exit {code} in {took:.0f} s")
        if not args.skip_python:
            report = Path(tmp) / "python.json"
            # No per-test timeout: a full-weight target runs for many minutes.
            cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--timeout=0"]
            cmd += ["tests/test_fuzz_loaders.py", "tests/test_fuzz_api.py"]
            env = {"SEGREPLAY_FUZZ_EXAMPLES": str(args.examples), "SEGREPLAY_FUZZ_REPORT": str(report)}
            code, took = run(cmd, env)
            failed |= code != 0
            if report.exists():
                counts["python"] = json.loads(report.read_text())
            print(f"python: exit {code} in {took:.0f} s")
    print(f"\nload average {os.getloadavg()[0]:.2f}")
    for side, table in counts.items():
        for name, n in sorted(table.items()):
            print(f"{side:7s} {name:32s} {n:>9d}")
        print(f"{side:7s} {'total':32s} {sum(table.values()):>9d}")
    print("FAILED" if failed else "all targets passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
