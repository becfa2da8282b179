"""Task programs: a demonstration cut into free and contact segments.

:func:`segreplay.segment` makes one; :meth:`TaskProgram.save` /
:meth:`TaskProgram.load` write and read its JSON form (``"format":
"segreplay.program"``, ``"version": 1``; the JSON Schema: :func:`schema`,
``segreplay schema program``). The format is defined once, in the Rust core:
the core parses and validates every program (an unknown format or version,
an unknown field at any depth, a missing field, a wrong type, NaN/inf, a
non-unit normal, non-increasing times or an empty program raise
:class:`~segreplay.errors.DataError` with a one-line message naming the
field's path, ``segments[1].stifness_estimate: unknown field``) and writes
it back; the classes here are typed, read-only views of what it parsed.
"""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from . import _core
from .errors import DataError
from .fileio import atomic_path

__all__ = [
    "FORMAT",
    "VERSION",
    "AnalysisParameters",
    "Exit",
    "ForceProfile",
    "NormalPath",
    "Path",
    "Segment",
    "Source",
    "StreamDelay",
    "TaskProgram",
    "schema",
]

Array = NDArray[np.float64]

#: The ``"format"`` of a program file.
FORMAT: str = _core.PROGRAM_FORMAT
#: The program version this segreplay writes and reads.
VERSION: int = _core.PROGRAM_VERSION


def schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a program file, generated from the core's definition."""
    out: dict[str, Any] = json.loads(_core.program_schema())
    return out


def _array(x: Any, *shape: int) -> Array:
    a = np.array(x, dtype=np.float64).reshape(*shape)
    a.flags.writeable = False
    return a


def _triple(x: Any) -> tuple[float, float, float]:
    return (float(x[0]), float(x[1]), float(x[2]))


def _known(cls: type, d: dict[str, Any]) -> dict[str, Any]:
    """The members of ``d`` that are fields of the view ``cls`` (a field the core's format gains
    later is in the JSON form, ``to_dict``, before a view has an attribute for it)."""
    names = {f.name for f in dataclasses.fields(cls)}
    return {k: v for k, v in d.items() if k in names}


@dataclass(frozen=True, eq=False)
class Path:
    """A sampled path: ``t`` (M,) s, strictly increasing; ``p`` (M, 3) m, base frame."""

    t: Array
    p: Array

    @classmethod
    def _view(cls, d: dict[str, Any]) -> Path:
        return cls(_array(d["t"], -1), _array(d["p"], -1, 3))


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

    @classmethod
    def _view(cls, d: dict[str, Any]) -> ForceProfile:
        t = _array(d["t"], -1)
        return cls(t, _array(d["force"], -1), _array(d["directions"], -1, len(t)))


@dataclass(frozen=True, eq=False)
class NormalPath:
    """A contact segment's normal along its path on a curved part: ``t`` (M,)
    s, strictly increasing, inside the segment; ``n`` (M, 3) unit normals out
    of the surface, base frame (the replay interpolates between them)."""

    t: Array
    n: Array

    @classmethod
    def _view(cls, d: dict[str, Any]) -> NormalPath:
        return cls(_array(d["t"], -1), _array(d["n"], -1, 3))

    def at(self, t: Any) -> Array:
        """The unit normals at times ``t`` (s; any shape, ``(..., 3)`` out),
        interpolated linearly and renormalised, held at the ends (as the replay
        follows them)."""
        tt = np.asarray(t, dtype=np.float64)
        v = np.stack([np.interp(tt, self.t, self.n[:, i]) for i in range(3)], axis=-1)
        out: Array = v / np.linalg.norm(v, axis=-1, keepdims=True)
        return out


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

    @classmethod
    def _view(cls, d: dict[str, Any]) -> Exit:
        direction = _triple(d["direction"]) if "direction" in d else None
        return cls(d["type"], d.get("threshold"), direction, d.get("dwell"), d.get("duration"))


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
        The data pin the normal (within the analysis's ``normal_tolerance_deg``
        at ``significance_sigmas`` standard errors). False: the normal is the
        fallback (the push with the sliding friction removed) and
        ``unidentified_reason`` says why.
    unidentified_reason : str or None
    normal_std_err_deg : float or None
        Standard error of the normal's direction, degrees.
    stiffness_interval : (low, high) or None
        95 % confidence interval of ``stiffness_estimate``, N/m.
    force_profile : ForceProfile
    tangential_path : Path
        ``path`` with its components along the constrained directions fixed at their mean.
    normal_path : NormalPath or None
        On a curved part, the normal along the path (``normal`` is its mean);
        ``None`` when the normal does not turn (a plane, an edge).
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
    unidentified_reason: str | None = None
    normal_std_err_deg: float | None = None
    stiffness_interval: tuple[float, float] | None = None
    normal_path: NormalPath | None = None

    @classmethod
    def _view(cls, d: dict[str, Any]) -> Segment:
        head = (d["kind"], d["t_start"], d["t_end"], Path._view(d["path"]), Exit._view(d["exit"]))
        if d["kind"] == "free":
            return cls(*head)
        return cls(
            *head,
            normal=_array(d["normal"], 3),
            constrained_directions=_array(d["constrained_directions"], -1, 3),
            stiffness_estimate=d["stiffness_estimate"],
            direction_stiffness=_array(d["direction_stiffness"], -1),
            identified=d["identified"],
            force_profile=ForceProfile._view(d["force_profile"]),
            tangential_path=Path._view(d["tangential_path"]),
            unidentified_reason=d.get("unidentified_reason"),
            normal_std_err_deg=d.get("normal_std_err_deg"),
            stiffness_interval=(
                None if d.get("stiffness_interval") is None else _pair(d["stiffness_interval"])
            ),
            normal_path=None if d.get("normal_path") is None else NormalPath._view(d["normal_path"]),
        )

    def normal_at(self, t: Any) -> Array:
        """A contact segment's unit normal at demonstration times ``t`` (s):
        ``normal_path`` where it has one, else ``normal`` (``(..., 3)``)."""
        if self.normal is None:
            raise DataError("normal: a free segment has no normal", "normal")
        if self.normal_path is not None:
            return self.normal_path.at(t)
        shape = np.shape(np.asarray(t, dtype=np.float64))
        out: Array = np.broadcast_to(self.normal, (*shape, 3)).copy()
        return out


def _pair(v: Any) -> tuple[float, float]:
    return (float(v[0]), float(v[1]))


@dataclass(frozen=True)
class StreamDelay:
    """The delay of the force stream behind the pose stream, s (positive: the force is late).

    ``std_err`` is its standard error, s (``None``: given, or not identified by the
    recording); ``corrected`` whether the force was moved by it before the analysis;
    ``given`` whether it was given (the ``force_delay`` setting) rather than estimated.
    """

    delay: float
    std_err: float | None
    corrected: bool
    given: bool


@dataclass(frozen=True)
class AnalysisParameters:
    """The parameters the segmentation used, as resolved from the data (thresholds in N, times in s).

    The units and meaning of each field: :func:`schema` (``analysis``).
    """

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
    bias_source: str | None = None
    bias_drift: tuple[float, float, float] | None = None
    settings: dict[str, Any] | None = None
    stream_delay: StreamDelay | None = None

    @classmethod
    def _view(cls, d: dict[str, Any]) -> AnalysisParameters:
        drift = None if d.get("bias_drift") is None else _triple(d["bias_drift"])
        sd = d.get("stream_delay")
        delay = None if sd is None else StreamDelay(**_known(StreamDelay, sd))
        return cls(
            **{
                **_known(cls, d),
                "force_bias": _triple(d["force_bias"]),
                "bias_drift": drift,
                "stream_delay": delay,
            }
        )


@dataclass(frozen=True)
class Source:
    """The demonstration a program was made from: its file's SHA-256 (hex) and path, when known."""

    sha256: str | None = None
    path: str | None = None


@dataclass(frozen=True, eq=False)
class TaskProgram:
    """A demonstration cut into segments: what the executor replays.

    A read-only view of the program the core parsed and validated; make one
    with :func:`segreplay.segment`, :meth:`load`, :meth:`from_json` or
    :meth:`from_dict`. Two programs compare equal when their JSON forms are
    equal.
    """

    segments: tuple[Segment, ...]
    analysis: AnalysisParameters
    source: Source
    start_pose: Array
    _program: _core.Program = field(repr=False)

    @classmethod
    def _of(cls, core: _core.Program) -> TaskProgram:
        """The view of a program the core holds."""
        d = json.loads(core.to_json())
        return cls(
            segments=tuple(Segment._view(s) for s in d["segments"]),
            analysis=AnalysisParameters._view(d["analysis"]),
            source=Source(**_known(Source, d["source"])),
            start_pose=_array(d["start_pose"], 3),
            _program=core,
        )

    @property
    def contact_segments(self) -> list[Segment]:
        """The contact segments, in time order."""
        return [s for s in self.segments if s.kind == "contact"]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, TaskProgram) and self.to_json() == other.to_json()

    __hash__ = None  # type: ignore[assignment]

    def with_source(self, sha256: str | None, path: str | None) -> TaskProgram:
        """The same program with ``source`` replaced."""
        return TaskProgram._of(self._program.with_source(sha256, path))

    def to_json(self) -> str:
        """The JSON text the core writes (objects indented, numeric arrays on one line)."""
        return self._program.to_json()

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (plain dicts, lists, floats), as the core writes it."""
        out: dict[str, Any] = json.loads(self.to_json())
        return out

    @classmethod
    def from_json(cls, text: str) -> TaskProgram:
        """Parse and validate program JSON text (raises :class:`DataError` naming the field)."""
        return cls._of(_core.Program.from_json(text))

    @classmethod
    def from_dict(cls, x: Any) -> TaskProgram:
        """Validate and build a program from its JSON form (raises :class:`DataError`)."""
        try:
            text = json.dumps(x, allow_nan=False)
        except ValueError as e:
            raise DataError(f"program: non-finite number ({e})", "program") from None
        except TypeError as e:
            raise DataError(f"program: not a JSON document ({e})", "program") from None
        return cls.from_json(text)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the program as JSON, atomically (floats exactly, in their shortest form)."""
        text = self.to_json()
        with atomic_path(path) as tmp:
            tmp.write_text(text, encoding="utf-8")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> TaskProgram:
        """Read and validate a program JSON file.

        Raises
        ------
        DataError
            Not JSON, NaN/Infinity, unknown format or version, a missing,
            unknown or mistyped field, invalid values, no segments; the
            message starts with the file's path.
        OSError
            The file cannot be read.
        """
        src = FsPath(path)
        try:
            text = src.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise DataError(f"{src}: not a UTF-8 text file", "program") from None
        try:
            return cls.from_json(text)
        except DataError as e:
            raise DataError(f"{src}: {e}", e.field, e.index) from None
