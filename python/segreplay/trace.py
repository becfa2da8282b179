"""The trace of one replay and its file: :class:`ReplayTrace` (the 1 kHz
arrays of a run, why it ended, the arm and environment it ran with) and
``trace.npz`` (:meth:`ReplayTrace.save` / :meth:`ReplayTrace.load`, the
metadata as JSON inside)."""

from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import DataError
from .fileio import atomic_path
from .placement import IDENTITY, Place
from .replay_environment import default_environment

__all__ = ["MODES", "ReplayTrace"]

Array = NDArray[np.float64]

#: Names of the executor's phases, indexed by the trace's ``mode`` codes.
MODES: tuple[str, ...] = ("free", "approach", "contact", "lift", "retract")

#: Trace keys saved in ``trace.npz``.
_ARRAYS = ("t", "p", "f", "q", "tau", "f_true", "penetration", "segment", "mode", "p_set", "f_set")


@dataclass(frozen=True, eq=False)
class ReplayTrace:
    """One replay on the simulated arm, at 1 kHz.

    Attributes
    ----------
    t : (N,) array
        Time, s, from the start of the replay.
    p, f : (N, 3) arrays
        Tool tip (from the measured joint angles), m, and the measured force on
        the environment, N.
    q, tau : (N, n) arrays
        Measured joint angles (rad) and joint torques (N·m).
    f_true : (N, 3) array
        The true contact force on the environment (simulation ground truth), N.
    penetration : (N,) array
        The true largest penetration into any surface, m (≤ 0: no contact).
    segment, mode : (N,) int arrays
        The program segment being executed and the executor's phase
        (an index into :data:`MODES`).
    p_set, f_set : (N, 3) arrays
        The set-point position and feed-forward force.
    end : str
        Why the run ended; ``completed`` says whether it was the program's end.
    place : (x, y, z, yaw_deg)
        The placement the replay ran at (:mod:`segreplay.placement`): the
        program's origin in the arm's base frame, m, and the yaw, degrees.
        Every array above is in the program's frame.
    """

    t: Array
    p: Array
    f: Array
    q: Array
    tau: Array
    f_true: Array
    penetration: Array
    segment: NDArray[np.int64]
    mode: NDArray[np.int64]
    p_set: Array
    f_set: Array
    end: str
    completed: bool
    arm: str = "planar2"
    env: dict[str, Any] = field(default_factory=default_environment)
    baseline: str | None = None
    place: Place = IDENTITY

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the trace as ``.npz`` (atomically); metadata as JSON inside."""
        meta = {
            "end": self.end,
            "completed": self.completed,
            "arm": self.arm,
            "env": self.env,
            "baseline": self.baseline,
            "modes": list(MODES),
            "place": {"offset": list(self.place[:3]), "yaw_deg": self.place[3]},
        }
        arrays = {k: getattr(self, k) for k in _ARRAYS}
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, meta=np.array(json.dumps(meta)), **arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ReplayTrace:
        """Read a trace written by :meth:`save`."""
        try:
            with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as z:
                missing = [k for k in (*_ARRAYS, "meta") if k not in z.files]
                if missing:
                    raise DataError(
                        f"{os.fspath(path)}: not a segreplay trace (missing {missing[0]!r})", missing[0]
                    )
                data = {k: z[k] for k in _ARRAYS}
                meta = json.loads(str(z["meta"]))
        except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
            if isinstance(e, DataError):
                raise
            raise DataError(f"{os.fspath(path)}: cannot read trace ({e})", "trace") from None
        return cls(
            **data,
            end=str(meta["end"]),
            completed=bool(meta["completed"]),
            arm=str(meta["arm"]),
            env=dict(meta["env"]),
            baseline=meta.get("baseline"),
            place=_place_of(meta.get("place")),
        )

    def as_dict(self) -> dict[str, Array]:
        """The arrays ``t, p, f`` (and the rest) as a mapping, for plotting."""
        return {k: getattr(self, k) for k in _ARRAYS}


def _place_of(meta: Any) -> Place:
    """The placement stored in a trace's metadata (the identity in a trace
    written before placements were recorded)."""
    if meta is None:
        return IDENTITY
    try:
        x, y, z = (float(v) for v in meta["offset"])
        return (x, y, z, float(meta["yaw_deg"]))
    except (TypeError, KeyError, ValueError):
        raise DataError(f"trace: malformed placement {meta!r:.60}", "place") from None
