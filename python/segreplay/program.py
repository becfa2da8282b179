"""Task programs: a demonstration cut into free and contact segments.

:func:`segreplay.segment` makes one; :meth:`TaskProgram.save` /
:meth:`TaskProgram.load` write and read its JSON form (``"format":
"segreplay.program"``, ``"version": 1``; the keys are
:data:`segreplay._schema.SCHEMA_KEYS`). Loading validates against the
schema: an unknown format or version, a missing or unknown key, a wrong
type, NaN/inf, a non-unit normal, non-increasing times or an empty program
raise :class:`~segreplay.errors.DataError` with a one-line message naming
the field (``segments[2].normal``).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path as FsPath
from typing import Any, Literal

import numpy as np

from ._schema import (
    ANALYSIS_KEYS,
    CONTACT_KEYS,
    EXIT_KEYS,
    FORMAT,
    FREE_KEYS,
    SCHEMA_KEYS,
    UNIT_TOL,
    VERSION,
    Array,
    _fail,
    _num,
    _obj,
    _times,
    _triple,
    _vec3,
)
from .errors import DataError
from .fileio import atomic_path

__all__ = [
    "FORMAT",
    "SCHEMA_KEYS",
    "VERSION",
    "AnalysisParameters",
    "Exit",
    "ForceProfile",
    "Path",
    "Segment",
    "Source",
    "TaskProgram",
]


def _path(x: Any, field: str, t_start: float, t_end: float) -> Path:
    d = _obj(x, field, ("t", "p"))
    t = _times(d["t"], f"{field}.t", t_start, t_end)
    p = d["p"]
    if not isinstance(p, list | tuple | np.ndarray) or len(p) != len(t):
        raise _fail(f"{field}.p", f"expected {len(t)} positions (one per time)")
    pts = np.array([_vec3(q, f"{field}.p[{i}]") for i, q in enumerate(p)], dtype=np.float64).reshape(-1, 3)
    return Path(t=t, p=pts)


def _forces(x: Any, field: str, m: int) -> Array:
    if not isinstance(x, list | tuple | np.ndarray) or len(x) != m:
        raise _fail(field, f"expected {m} numbers (one per time)")
    return np.array([_num(v, f"{field}[{i}]", 0.0) for i, v in enumerate(x)], dtype=np.float64)


def _force_profile(x: Any, field: str, t_start: float, t_end: float, n_dirs: int) -> ForceProfile:
    fp = _obj(x, field, SCHEMA_KEYS["force_profile"])
    t = _times(fp["t"], f"{field}.t", t_start, t_end)
    force = _forces(fp["force"], f"{field}.force", len(t))
    rows = fp["directions"]
    if not isinstance(rows, list | tuple | np.ndarray) or len(rows) != n_dirs:
        raise _fail(f"{field}.directions", f"expected {n_dirs} rows (one per constrained direction)")
    dirs = np.array([_forces(r, f"{field}.directions[{c}]", len(t)) for c, r in enumerate(rows)]).reshape(
        n_dirs, len(t)
    )
    if not np.array_equal(dirs[0], force):
        raise _fail(f"{field}.directions[0]", "must equal force (the normal comes first)")
    return ForceProfile(t, force, dirs)


def _exit(x: Any, field: str) -> Exit:
    if not isinstance(x, dict):
        raise _fail(field, f"expected an object, got {type(x).__name__}")
    kind = x.get("type")
    if isinstance(kind, (list, dict)) or kind not in EXIT_KEYS:  # unhashable JSON values first
        raise _fail(f"{field}.type", f"expected one of {', '.join(EXIT_KEYS)}, got {kind!r}")
    _obj(x, field, EXIT_KEYS[kind])
    if kind == "force_above":
        return Exit(
            kind,
            threshold=_num(x["threshold"], f"{field}.threshold", 0.0),
            direction=_triple(_vec3(x["direction"], f"{field}.direction", unit=True)),
        )
    if kind == "force_below":
        return Exit(
            kind,
            threshold=_num(x["threshold"], f"{field}.threshold", 0.0),
            dwell=_num(x["dwell"], f"{field}.dwell", 0.0),
        )
    if kind == "time":
        return Exit(kind, duration=_num(x["duration"], f"{field}.duration", positive=True))
    return Exit(kind)


# ------------------------------------------------------------------ types


@dataclass(frozen=True, eq=False)
class Path:
    """A sampled path: ``t`` (M,) s, strictly increasing; ``p`` (M, 3) m, base frame."""

    t: Array
    p: Array

    def to_dict(self) -> dict[str, Any]:
        return {"t": self.t.tolist(), "p": self.p.tolist()}


@dataclass(frozen=True, eq=False)
class ForceProfile:
    """The demonstrated contact force.

    ``t`` (M,) s; ``force`` (M,) N pushed into the surface along the normal,
    ≥ 0; ``directions`` (c, M) N, the force pushed along each constrained
    direction into its surface (an edge has two rows), ≥ 0, in the order of
    the segment's ``constrained_directions``: row 0 equals ``force``.
    """

    t: Array
    force: Array
    directions: Array

    def to_dict(self) -> dict[str, Any]:
        return {"t": self.t.tolist(), "force": self.force.tolist(), "directions": self.directions.tolist()}


ExitType = Literal["force_above", "force_below", "path_end", "time"]


@dataclass(frozen=True)
class Exit:
    """When the executor leaves a segment.

    ``"force_above"``: the force along ``direction`` (unit) exceeds
    ``threshold`` N (a guarded move into contact); ``"force_below"``: the
    normal force stays below ``threshold`` for ``dwell`` s (lift-off);
    ``"path_end"``; ``"time"``: after ``duration`` s.
    """

    type: ExitType
    threshold: float | None = None
    direction: tuple[float, float, float] | None = None
    dwell: float | None = None
    duration: float | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"type": self.type}
        for k in EXIT_KEYS[self.type][1:]:
            v = getattr(self, k)
            d[k] = list(v) if isinstance(v, tuple) else v
        return d


@dataclass(frozen=True, eq=False)
class Segment:
    """One segment. Contact segments carry the constraint; free ones leave those fields ``None``.

    Attributes
    ----------
    kind : {"free", "contact"}
    t_start, t_end : float
        Span in the demonstration, s (contact: force onset to release).
    path : Path
        The demonstrated path (decimated to ``analysis.path_rate``).
    exit : Exit
    normal : (3,) array
        Principal constrained direction, unit, out of the surface.
    constrained_directions : (c, 3) array
        Orthonormal, ``normal`` first: one per surface (an edge has two).
    stiffness_estimate : float
        N/m along ``normal``; ``direction_stiffness`` (c,) along each direction.
    identified : bool
        The constraint comes from windows that passed the estimator's
        identifiability test. False: none did (too short, too stiff, too light
        a push, too noisy); the directions then come from full-rank but weakly
        excited windows (stiffness biased low by errors in variables) or,
        failing those, from the mean force (stiffness 0).
    force_profile : ForceProfile
    tangential_path : Path
        ``path`` with its components along the constrained directions fixed at their mean.
    """

    kind: Literal["free", "contact"]
    t_start: float
    t_end: float
    path: Path
    exit: Exit
    normal: Array | None = None
    constrained_directions: Array | None = None
    stiffness_estimate: float | None = None
    direction_stiffness: Array | None = None
    identified: bool | None = None
    force_profile: ForceProfile | None = None
    tangential_path: Path | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "kind": self.kind,
            "t_start": self.t_start,
            "t_end": self.t_end,
            "path": self.path.to_dict(),
            "exit": self.exit.to_dict(),
        }
        if self.kind == "contact":
            assert self.normal is not None and self.constrained_directions is not None
            assert self.direction_stiffness is not None and self.force_profile is not None
            assert self.tangential_path is not None
            d["normal"] = self.normal.tolist()
            d["constrained_directions"] = self.constrained_directions.tolist()
            d["stiffness_estimate"] = self.stiffness_estimate
            d["direction_stiffness"] = self.direction_stiffness.tolist()
            d["identified"] = self.identified
            d["force_profile"] = self.force_profile.to_dict()
            d["tangential_path"] = self.tangential_path.to_dict()
        return d

    @classmethod
    def from_dict(cls, x: Any, field: str) -> Segment:
        if not isinstance(x, dict):
            raise _fail(field, f"expected an object, got {type(x).__name__}")
        kind = x.get("kind")
        if kind not in ("free", "contact"):
            raise _fail(f"{field}.kind", f'expected "free" or "contact", got {kind!r}')
        _obj(x, field, FREE_KEYS if kind == "free" else CONTACT_KEYS)
        t0 = _num(x["t_start"], f"{field}.t_start")
        t1 = _num(x["t_end"], f"{field}.t_end")
        if t1 <= t0:
            raise _fail(f"{field}.t_end", f"must be > t_start = {t0!r}, got {t1!r}")
        path = _path(x["path"], f"{field}.path", t0, t1)
        ex = _exit(x["exit"], f"{field}.exit")
        if kind == "free":
            return cls("free", t0, t1, path, ex)
        normal = _vec3(x["normal"], f"{field}.normal", unit=True)
        raw = x["constrained_directions"]
        fd = f"{field}.constrained_directions"
        if not isinstance(raw, list | tuple) or not 1 <= len(raw) <= 3:
            raise _fail(fd, "expected a list of 1 to 3 unit vectors")
        dirs = np.array([_vec3(v, f"{fd}[{i}]", unit=True) for i, v in enumerate(raw)]).reshape(-1, 3)
        gram = dirs @ dirs.T - np.eye(len(dirs))
        if np.abs(gram).max() > UNIT_TOL:
            raise _fail(fd, "directions are not mutually orthogonal")
        if float(dirs[0] @ normal) < 1.0 - 1e-9:
            raise _fail(fd, "the first direction must be the normal")
        k = _num(x["stiffness_estimate"], f"{field}.stiffness_estimate", 0.0)
        ks_raw = x["direction_stiffness"]
        fk = f"{field}.direction_stiffness"
        if not isinstance(ks_raw, list | tuple) or len(ks_raw) != len(dirs):
            raise _fail(fk, f"expected {len(dirs)} numbers (one per direction)")
        ks = np.array([_num(v, f"{fk}[{i}]", 0.0) for i, v in enumerate(ks_raw)], dtype=np.float64)
        ident = x["identified"]
        if not isinstance(ident, bool):
            raise _fail(f"{field}.identified", f"expected true or false, got {ident!r}")
        profile = _force_profile(x["force_profile"], f"{field}.force_profile", t0, t1, len(dirs))
        tang = _path(x["tangential_path"], f"{field}.tangential_path", t0, t1)
        return cls("contact", t0, t1, path, ex, normal, dirs, k, ks, ident, profile, tang)


@dataclass(frozen=True)
class AnalysisParameters:
    """The parameters the segmentation used, as resolved from the data (thresholds in N, times in s)."""

    f_on: float
    f_off: float
    dwell: float
    window: float
    model: str
    constrained_ratio: float
    min_segment: float
    onset_sigmas: float
    force_bias: tuple[float, float, float]
    force_noise: float
    sample_rate: float
    path_rate: float

    def to_dict(self) -> dict[str, Any]:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in self.__dict__.items()}

    @classmethod
    def from_dict(cls, x: Any) -> AnalysisParameters:
        d = _obj(x, "analysis", ANALYSIS_KEYS)
        if d["model"] not in ("K", "KB", "KBM"):
            raise _fail("analysis.model", f'expected "K", "KB" or "KBM", got {d["model"]!r}')
        vals = {
            k: _num(d[k], f"analysis.{k}", 0.0) for k in ANALYSIS_KEYS if k not in ("model", "force_bias")
        }
        if vals["f_off"] >= vals["f_on"]:
            raise _fail("analysis.f_off", f"must be < f_on = {vals['f_on']!r}, got {vals['f_off']!r}")
        bias = _triple(_vec3(d["force_bias"], "analysis.force_bias"))
        return cls(model=d["model"], force_bias=bias, **vals)


@dataclass(frozen=True)
class Source:
    """The demonstration a program was made from: its file's SHA-256 (hex) and path, when known."""

    sha256: str | None = None
    path: str | None = None

    @classmethod
    def from_dict(cls, x: Any) -> Source:
        d = _obj(x, "source", ("sha256", "path"))
        for k in ("sha256", "path"):
            if d[k] is not None and not isinstance(d[k], str):
                raise _fail(f"source.{k}", f"expected a string or null, got {type(d[k]).__name__}")
        return cls(d["sha256"], d["path"])


@dataclass(frozen=True, eq=False)
class TaskProgram:
    """A demonstration cut into segments: what the executor replays.

    Two programs compare equal when their JSON forms are equal.
    """

    segments: tuple[Segment, ...]
    analysis: AnalysisParameters
    source: Source
    start_pose: Array

    @property
    def contact_segments(self) -> list[Segment]:
        """The contact segments, in time order."""
        return [s for s in self.segments if s.kind == "contact"]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, TaskProgram) and self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (plain dicts, lists, floats)."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "start_pose": self.start_pose.tolist(),
            "source": {"sha256": self.source.sha256, "path": self.source.path},
            "analysis": self.analysis.to_dict(),
            "segments": [s.to_dict() for s in self.segments],
        }

    @classmethod
    def from_dict(cls, x: Any) -> TaskProgram:
        """Validate and build a program from its JSON form (raises :class:`DataError`)."""
        if not isinstance(x, dict):
            raise _fail("program", f"expected a JSON object, got {type(x).__name__}")
        if x.get("format") != FORMAT:
            raise _fail("format", f"expected {FORMAT!r}, got {x.get('format')!r}")
        if isinstance(x.get("version"), bool) or x.get("version") != VERSION:
            raise _fail(
                "version", f"unsupported version {x.get('version')!r} (this segreplay reads {VERSION})"
            )
        d = _obj(x, "", SCHEMA_KEYS["program"])
        segs = d["segments"]
        if not isinstance(segs, list) or not segs:
            raise _fail("segments", "a program needs at least one segment")
        segments = tuple(Segment.from_dict(s, f"segments[{i}]") for i, s in enumerate(segs))
        for i in range(1, len(segments)):
            if segments[i].t_start < segments[i - 1].t_end:
                raise _fail(f"segments[{i}].t_start", "overlaps the previous segment")
        return cls(
            segments=segments,
            analysis=AnalysisParameters.from_dict(d["analysis"]),
            source=Source.from_dict(d["source"]),
            start_pose=_vec3(d["start_pose"], "start_pose"),
        )

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the program as JSON, atomically (floats exactly, via ``repr``)."""
        try:
            text = _dumps(self.to_dict())
        except ValueError as e:  # NaN or inf: not representable in a program
            raise DataError(
                f"{path}: cannot save a program with non-finite numbers ({e})", "program"
            ) from None
        with atomic_path(path) as tmp:
            tmp.write_text(text, encoding="utf-8")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> TaskProgram:
        """Read and validate a program JSON file.

        Raises
        ------
        DataError
            Not JSON, NaN/Infinity, unknown format or version, a missing,
            unknown or mistyped field, invalid values, no segments.
        OSError
            The file cannot be read.
        """
        src = FsPath(path)
        text = src.read_text(encoding="utf-8")

        def no_constant(name: str) -> Any:
            raise DataError(f"{src}: non-finite number {name} (not allowed in a program)", "json")

        try:
            data = json.loads(text, parse_constant=no_constant)
        except json.JSONDecodeError as e:
            raise DataError(f"{src}: not valid JSON ({e.msg} at line {e.lineno})", "json") from None
        try:
            return cls.from_dict(data)
        except DataError as e:
            raise DataError(f"{src}: {e}", e.field, e.index) from None


def _dumps(x: Any, indent: int = 0) -> str:
    """JSON with objects indented and numeric arrays on one line."""
    pad = "  " * (indent + 1)
    if isinstance(x, dict):
        if not x:
            return "{}"
        items = [f"{pad}{json.dumps(k)}: {_dumps(v, indent + 1)}" for k, v in x.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * indent + "}"
    if isinstance(x, list) and any(isinstance(v, dict) for v in x):
        items = [pad + _dumps(v, indent + 1) for v in x]
        return "[\n" + ",\n".join(items) + "\n" + "  " * indent + "]"
    return json.dumps(x, allow_nan=False)
