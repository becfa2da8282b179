"""How well the segmentation recovers the truth on every synthetic case: a
report, not a check (the tests assert the targets on the cases they pin).

Run: ``python benches/segmentation_report.py [--seeds N] [--cases a,b,...]``
(after ``pip install .``).

Each case is an analytic contact demonstration
(:func:`segreplay.datasets.synthetic_contact_task`, independent of the
estimator: known contact intervals, surface normals and stiffness) segmented
with the default settings (:func:`segreplay.segment`) and scored against its
truth (:func:`segreplay.scoring.segmentation_scores`). One line per case and
seed: contacts found / true, the largest boundary error, the largest normal
error, the largest stiffness error and the constrained directions per
contact segment.
"""

from __future__ import annotations

import argparse
import os
from typing import Any

import segreplay as sr
from segreplay.datasets import contact_surfaces
from segreplay.scoring import segmentation_scores


def _table(**changes: Any) -> list[dict[str, Any]]:
    """The default table with some of its contact parameters changed."""
    return [{**contact_surfaces("table")[0], **changes}]


#: name → keyword arguments of ``synthetic_contact_task`` (besides the seed).
CASES: dict[str, dict[str, Any]] = {
    "table": {},
    "tilted": {"scenario": "tilted"},
    "wall": {"scenario": "wall"},
    "edge": {"scenario": "edge"},
    "100Hz": {"rate": 100.0},
    "bias": {"force_bias": (0.4, -0.3, 0.5)},
    "two": {"contacts": 2},
    "planar": {"lateral_amplitude": 0.0},
    "slide": {"scenario": "table_to_edge"},
    "mu=1": {"surfaces": _table(friction=1.0)},
    "k=2e3": {"surfaces": _table(stiffness=2e3)},
    "k=1e5": {"surfaces": _table(stiffness=1e5)},
    "noise4x": {"force_noise": 0.2, "position_noise": 8e-6},
    "bias2N": {"force_bias": (1.5, -1.0, 2.0)},
    "light": {"force_range": (1.0, 3.0)},
    "50Hz": {"rate": 50.0},
    "slow": {"stroke_time": 3.0, "strokes": 2},
}


def _fmt(x: float | None, scale: float, spec: str) -> str:
    return "-" if x is None else format(scale * x, spec)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 per case (default 10)")
    ap.add_argument("--cases", help=f"comma-separated subset of: {', '.join(CASES)}")
    args = ap.parse_args()
    names = args.cases.split(",") if args.cases else list(CASES)
    unknown = [n for n in names if n not in CASES]
    if unknown:
        raise SystemExit(f"error: unknown case {unknown[0]!r} (cases: {', '.join(CASES)})")
    print(f"segreplay {sr.__version__}; load average {os.getloadavg()[0]:.2f}")
    print(f"{'case':8s} {'seed':>4s}  found  boundary ms  normal deg  stiffness %  directions")
    for name in names:
        for seed in range(args.seeds):
            demo = sr.datasets.synthetic_contact_task(seed, **CASES[name])
            program = sr.segment(demo)
            s = segmentation_scores(program, demo.truth)
            dirs = [
                0 if c.constrained_directions is None else len(c.constrained_directions)
                for c in program.contact_segments
            ]
            print(
                f"{name:8s} {seed:4d}  {s['contacts_found']}/{s['contacts_true']:<3d}"
                f" {_fmt(s['boundary_error_max_s'], 1e3, '11.1f')}"
                f" {_fmt(s['normal_error_deg'], 1.0, '11.3f')}"
                f" {_fmt(s['stiffness_error_rel'], 1e2, '12.2f')}  {dirs}"
            )


if __name__ == "__main__":
    main()
