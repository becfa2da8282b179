"""Accuracy of ``segreplay analyze`` on recordings a user supplies (not a CI test).

Run: ``python benches/realdata.py DIR [--label NAME] [--json OUT.json] [--before OLD.json]
[--markdown benches/ACCURACY.md]``.

For every ``NAME.csv`` (or ``.npz``) in DIR that has a ``NAME.truth.json`` beside it, runs
``segreplay analyze FILE -o PROGRAM`` with the defaults, exactly as a user would (no branch
on the file's name, rate or source: one command line for all), then scores the program
against the truth:

- ``contacts``: contact segments found / true contact intervals;
- ``onset`` / ``release``: the worst signed boundary errors, s, pairing the contact
  segments in time order with the true contacts (when the counts agree; otherwise each
  true contact with the segment overlapping it most);
- ``normal``: the worst angle between a contact segment's ``normal`` and the truth's
  ``surface_normal``, degrees, sign included (a normal into the surface is 180° − θ off),
  identified or not;
- ``iou``: the worst intersection over union of a true contact with the contact segment
  that overlaps it most;
- ``unidentified``: the share of contact time in segments marked ``identified: false``.

The truth never enters the analysis: a recording analysed with and without its truth file
beside it gives the same program (``--check-truth-free`` verifies it).

The recordings' licences may forbid redistribution: this script writes only the scores.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np


def _unit(v: Any) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64).reshape(3)
    return a / np.linalg.norm(a)


def _angle(n: np.ndarray, truth: np.ndarray) -> float:
    """Angle between a normal and the true one, sign included, degrees."""
    return float(np.degrees(np.arccos(np.clip(float(n @ truth), -1.0, 1.0))))


def score(program: dict[str, Any], truth: dict[str, Any]) -> dict[str, Any]:
    """The scores of one program against its truth (module docs)."""
    true = [tuple(map(float, iv)) for iv in truth["contact_intervals"]]
    normal = _unit(truth["surface_normal"])
    segs = [s for s in program["segments"] if s["kind"] == "contact"]
    spans = [(float(s["t_start"]), float(s["t_end"])) for s in segs]

    def overlap(a: tuple[float, float], b: tuple[float, float]) -> float:
        return max(0.0, min(a[1], b[1]) - max(a[0], b[0]))

    if len(spans) == len(true):
        pairs = list(zip(spans, true, strict=True))
    else:
        pairs = []
        for iv in true:
            best = max(spans, key=lambda s, iv=iv: overlap(s, iv), default=None)
            if best is not None and overlap(best, iv) > 0.0:
                pairs.append((best, iv))
    onsets = [s[0] - iv[0] for s, iv in pairs]
    releases = [s[1] - iv[1] for s, iv in pairs]
    ious = []
    for iv in true:
        best = max((overlap(s, iv) / (max(s[1], iv[1]) - min(s[0], iv[0])) for s in spans), default=0.0)
        ious.append(best)
    angles = [_angle(_unit(s["normal"]), normal) for s in segs]
    contact_time = sum(s[1] - s[0] for s in spans)
    unidentified = sum(s[1] - s[0] for s, g in zip(spans, segs, strict=True) if not g.get("identified", True))
    return {
        "contacts_found": len(spans),
        "contacts_true": len(true),
        "onset_min": min(onsets, default=None),
        "onset_max": max(onsets, default=None),
        "release_min": min(releases, default=None),
        "release_max": max(releases, default=None),
        "normal_max_deg": max(angles, default=None),
        "normal_median_deg": float(np.median(angles)) if angles else None,
        "iou_min": min(ious, default=0.0),
        "unidentified_share": unidentified / contact_time if contact_time > 0 else None,
    }


def analyze(
    demo: Path, out: Path, truth_free: bool, config: Path | None = None
) -> tuple[dict[str, Any], float]:
    """``segreplay analyze DEMO -o OUT [--config FILE]`` (on a copy without the truth file when
    ``truth_free``)."""
    src = demo
    tmp = None
    if truth_free:
        tmp = tempfile.TemporaryDirectory()
        src = Path(tmp.name) / demo.name
        shutil.copy(demo, src)
    t0 = time.perf_counter()
    run = subprocess.run(
        [sys.executable, "-m", "segreplay", "-q", "analyze", str(src), "-o", str(out)]
        + ([] if config is None else ["--config", str(config)]),
        capture_output=True,
        text=True,
        check=False,
    )
    elapsed = time.perf_counter() - t0
    if tmp is not None:
        tmp.cleanup()
    if run.returncode != 0:
        raise RuntimeError(f"{demo.name}: segreplay analyze failed: {run.stderr.strip()}")
    return json.loads(out.read_text()), elapsed


def in_process_speed(demo: Path, config: Path | None) -> float:
    """The analysis alone, in this process (best of 3): recording seconds per second of
    ``sr.segment`` on the loaded, preprocessed recording (what ``analyze`` runs after loading)."""
    import segreplay as sr
    from segreplay.segmentation import load_settings

    d, _ = sr.preprocess(sr.Demonstration.load(demo), remove_bias=False)
    settings = load_settings(config) if config is not None else {}
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        sr.segment(d, settings=settings)
        best = min(best, time.perf_counter() - t0)
    return float(d.t[-1] - d.t[0]) / best


def _times(x: Any) -> str:
    return "—" if x is None else f"{x:.0f}×"


def _fmt(x: Any, spec: str) -> str:
    return "—" if x is None else format(x, spec)


def row(name: str, s: dict[str, Any]) -> str:
    on = f"{_fmt(s['onset_min'], '+.3f')} … {_fmt(s['onset_max'], '+.3f')}"
    off = f"{_fmt(s['release_min'], '+.3f')} … {_fmt(s['release_max'], '+.3f')}"
    share = s["unidentified_share"]
    return (
        f"| {name} | {s['contacts_found']} / {s['contacts_true']} | {on} | {off} | "
        f"{_fmt(s['normal_max_deg'], '.1f')} | {_fmt(s['iou_min'], '.2f')} | "
        f"{'—' if share is None else f'{100 * share:.0f} %'} | {_times(s.get('analysis_speed'))} | "
        f"{s['speed']:.0f}× |"
    )


HEADER = (
    "| recording | contacts found / true | onset error, s (min … max) | release error, s (min … max) "
    "| worst normal, ° | worst IoU | unidentified contact time | analysis (× real time) "
    "| whole `analyze` command (× real time) |\n"
    "|---|---|---|---|---|---|---|---|---|"
)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", type=Path, help="a directory of NAME.csv / NAME.npz with NAME.truth.json")
    ap.add_argument("--label", default="this run", help="the label of this run in the table")
    ap.add_argument("--json", type=Path, help="write the scores (JSON) here")
    ap.add_argument("--before", type=Path, help="scores of an earlier run (JSON) to show beside this one")
    ap.add_argument("--markdown", type=Path, help="write the table(s) here (e.g. benches/ACCURACY.md)")
    ap.add_argument("--check-truth-free", action="store_true", help="also analyse without the truth beside")
    ap.add_argument("--config", type=Path, help="analysis settings (TOML or JSON) for every recording")
    args = ap.parse_args()
    demos = sorted(p for p in args.dir.iterdir() if p.suffix in (".csv", ".npz"))
    demos = [p for p in demos if p.with_name(p.stem + ".truth.json").exists()]
    if not demos:
        print(f"error: no NAME.csv/.npz with NAME.truth.json in {args.dir}", file=sys.stderr)
        return 1
    results: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for demo in demos:
            truth = json.loads(demo.with_name(demo.stem + ".truth.json").read_text())
            program, elapsed = analyze(demo, Path(tmp) / "program.json", truth_free=False, config=args.config)
            s = score(program, truth)
            duration = program["segments"][-1]["t_end"] - program["segments"][0]["t_start"]
            s["speed"] = duration / elapsed
            s["analysis_speed"] = in_process_speed(demo, args.config)
            if args.check_truth_free:
                bare, _ = analyze(demo, Path(tmp) / "bare.json", truth_free=True, config=args.config)
                for p in (program, bare):
                    p.pop("source", None)
                s["truth_free_same"] = bare == program
            results[demo.stem] = s
            print(row(demo.stem, s), flush=True)
    if args.json:
        args.json.write_text(json.dumps({"label": args.label, "results": results}, indent=1) + "\n")
    if args.markdown:
        parts = ["# Accuracy on real recordings\n", __doc__.split("\n\n")[1] + "\n"]
        if args.before:
            before = json.loads(args.before.read_text())
            parts += [f"\n## {before['label']}\n", HEADER]
            parts += [row(k, v) for k, v in before["results"].items()]
        parts += [f"\n## {args.label}\n", HEADER]
        parts += [row(k, v) for k, v in results.items()]
        args.markdown.write_text("\n".join(parts) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
