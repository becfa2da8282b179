"""What a file holds: demonstrations (CSV, NPZ, ROS 2 bag), task programs and environments (JSON).

:func:`describe` returns a JSON-able summary dict, :func:`format_description`
renders it as aligned text (what ``segreplay inspect`` prints). Programs and
environments are read by the core's parser (as ``replay`` reads them), so a
file that ``replay`` would refuse is refused here with the same one-line
error naming the field.
"""

from __future__ import annotations

import errno
import json
import os
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from .demonstration import Demonstration
from .errors import DataError
from .fileio import csv_header
from .preprocess import detect_holds
from .program import FORMAT, VERSION, TaskProgram
from .sim import Environment

__all__ = ["describe", "format_description"]


def _ranges(x: np.ndarray, names: list[str]) -> dict[str, list[float]]:
    return {n: [float(x[:, k].min()), float(x[:, k].max())] for k, n in enumerate(names)}


def _describe_demo(demo: Demonstration) -> dict[str, Any]:
    t = demo.t
    dt = np.diff(t)
    med = float(np.median(dt)) if len(dt) else float("nan")
    d: dict[str, Any] = {
        "kind": "demonstration",
        "samples": len(demo),
        "t_start": float(t[0]),
        "duration": float(t[-1] - t[0]),
        "rate_hz": 1.0 / med if len(dt) else None,
        "uniform": bool(len(dt) == 0 or np.max(np.abs(dt - med)) <= 1e-6 * med),
        "max_step_s": float(dt.max()) if len(dt) else None,
        "position_range_m": _ranges(demo.p, ["x", "y", "z"]),
        "force_range_n": _ranges(demo.f, ["fx", "fy", "fz"]),
        "force_max_norm_n": float(np.linalg.norm(demo.f, axis=1).max()),
        "force_hold_samples": detect_holds(demo.f)[1],
        "joints": 0 if demo.q is None else int(demo.q.shape[1]),
        "joint_torques": demo.tau is not None,
        "truth_keys": sorted(demo.truth),
    }
    ci = demo.truth.get("contact_intervals")
    if isinstance(ci, list):
        d["truth_contact_intervals"] = len(ci)
    if demo.meta:
        d["meta_keys"] = sorted(demo.meta)
        if "source" in demo.meta:
            d["source"] = demo.meta["source"]
    return d


def _npz_arrays(path: Path) -> dict[str, list[int]]:
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: list(z[k].shape) for k in z.files}
    except (zipfile.BadZipFile, EOFError, ValueError) as e:
        raise DataError(f"{path}: not a readable .npz file ({e})", "path") from None


def _describe_program(program: TaskProgram) -> dict[str, Any]:
    rows: list[dict[str, Any]] = []
    kinds: dict[str, int] = {}
    for s in program.segments:
        kinds[s.kind] = kinds.get(s.kind, 0) + 1
        row: dict[str, Any] = {"kind": s.kind, "t_start": s.t_start, "t_end": s.t_end}
        if s.normal is not None and s.constrained_directions is not None:
            row["normal"] = [float(x) for x in s.normal]
            row["stiffness_estimate"] = s.stiffness_estimate
            row["constrained"] = len(s.constrained_directions)
        rows.append(row)
    return {
        "kind": "program",
        "format": FORMAT,
        "version": VERSION,
        "segments": len(program.segments),
        "segment_kinds": kinds,
        "t_start": program.segments[0].t_start,
        "t_end": program.segments[-1].t_end,
        "other_keys": ["analysis", "source", "start_pose"],
        "segment_table": rows,
    }


def _describe_json(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text(encoding="utf-8")
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: not valid JSON ({e.msg} at line {e.lineno})", "path") from None
    except UnicodeDecodeError:
        raise DataError(f"{path}: not a UTF-8 text file", "path") from None
    try:
        if isinstance(doc, dict) and "format" in doc:
            return _describe_program(TaskProgram.from_json(text))
        if isinstance(doc, dict) and "surfaces" in doc:
            env = Environment.from_json(text)
            return {
                "kind": "environment",
                "surfaces": len(env.surfaces),
                "shapes": [s.shape for s in env.surfaces],
            }
    except DataError as e:
        raise DataError(f"{path}: {e}", e.field, e.index) from None
    raise DataError(
        f"{path}: neither a segreplay program (format {FORMAT!r}) nor an environment ('surfaces')",
        "format",
    )


def describe(path: str | os.PathLike[str], **bag_options: Any) -> dict[str, Any]:
    """A JSON-able summary of what ``path`` holds.

    Parameters
    ----------
    path : path
        A demonstration (``.csv``, ``.npz``, a ROS 2 bag directory, ``.mcap``,
        ``.db3``), a program or an environment (``.json``).
    **bag_options
        Passed to :func:`segreplay.rosbag.load_bag` for bags.

    Raises
    ------
    DataError
        An unreadable, malformed or unknown file.
    OSError
        The file cannot be read.
    """
    source = Path(path)
    if not source.exists():
        raise FileNotFoundError(errno.ENOENT, "No such file or directory", str(source))
    suffix = source.suffix.lower()
    if suffix == ".json":
        out = _describe_json(source)
    elif source.is_dir() or suffix in (".mcap", ".db3"):
        from .rosbag import bag_topics

        found = bag_topics(source)
        try:
            out = _describe_demo(Demonstration.load(source, **bag_options))
        except DataError as e:
            # Show what there is, then the reason the demonstration could not be read.
            if "topics:" in str(e):
                raise
            names = ", ".join(t.name for t in found) or "none"
            raise DataError(f"{e} [topics: {names}]", e.field) from None
        out["format"] = "rosbag2"
        out["topics"] = [{"name": t.name, "type": t.msgtype, "messages": t.count} for t in found]
    else:
        demo = Demonstration.load(source, **bag_options)
        out = _describe_demo(demo)
        out["format"] = suffix.lstrip(".")
        if suffix == ".csv":
            out["columns"] = csv_header(source)
        elif suffix == ".npz":
            out["arrays"] = _npz_arrays(source)
    return {"file": str(source), **out}


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v + 0.0:.6g}"  # + 0.0: no "-0"
    if isinstance(v, list) and v and all(isinstance(x, float) for x in v):
        return "[" + ", ".join(f"{x + 0.0:.4g}" for x in v) + "]"
    if isinstance(v, list):
        return ", ".join(_fmt(x) for x in v) if v else "none"
    if isinstance(v, dict):
        return ", ".join(f"{k} {_fmt(x)}" for k, x in v.items()) if v else "none"
    return str(v)


def format_description(d: dict[str, Any]) -> str:
    """The summary of :func:`describe` as aligned ``key: value`` lines (a segment table for programs)."""
    lines = []
    width = max(len(k) for k in d)
    for k, v in d.items():
        if k in ("segment_table", "topics", "source"):
            continue
        lines.append(f"{k.replace('_', ' '):<{width}}  {_fmt(v)}")
    if "source" in d:
        lines.append("source:")
        lines.extend(f"  {k:<24} {_fmt(v)}" for k, v in d["source"].items())
    if "topics" in d:
        lines.append("topics:")
        lines.extend(f"  {t['name']:<32} {t['type']:<38} {t['messages']:>8}" for t in d["topics"])
    if d.get("segment_table"):
        lines.append("  #  kind       t_start     t_end  normal                    stiffness N/m")
        for i, s in enumerate(d["segment_table"]):
            normal = _fmt(s["normal"]) if "normal" in s else "-"
            k = s.get("stiffness_estimate")
            lines.append(
                f"{i:>3}  {s.get('kind', '?'):<8} {_num(s.get('t_start')):>9} {_num(s.get('t_end')):>9}  "
                f"{normal:<25} {'-' if k is None else _num(k)}"
            )
    return "\n".join(lines)


def _num(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, int | float) else "?"
