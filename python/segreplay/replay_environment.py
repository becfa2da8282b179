"""The environment a replay runs in: the ``env`` argument of
:func:`segreplay.replay` and :func:`segreplay.evaluate` resolved into a
validated :class:`segreplay.sim.Environment`, and, when none is given, the
environment the program was demonstrated in as far as the program knows it.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .curved_fit import fit_curved_surface
from .errors import DataError
from .linalg import unit
from .program import TaskProgram
from .segmentation import default_settings
from .sim import DEFAULTS, Environment

__all__ = [
    "DEFAULT_DAMPING",
    "DEFAULT_FRICTION",
    "DEFAULT_STIFFNESS",
    "default_environment",
    "demonstrated_environment",
    "resolve_environment",
]

#: Contact parameters a program does not estimate, for :func:`demonstrated_environment`
#: (the default table's, from the core).
DEFAULT_DAMPING: float = DEFAULTS["table"]["damping"]
DEFAULT_FRICTION: float = DEFAULTS["table"]["friction"]
DEFAULT_STIFFNESS: float = DEFAULTS["table"]["stiffness"]


def default_environment() -> dict[str, Any]:
    """The default table in DESIGN.md's environment JSON form (the plane z = 0
    with the default contact parameters, :data:`segreplay.sim.DEFAULTS`)."""
    return Environment().to_dict()


def demonstrated_environment(program: TaskProgram) -> dict[str, Any]:
    """The environment the program was demonstrated in, as far as it knows it.

    A contact segment on a curved part (one with a ``normal_path``) gives the
    sphere or cylinder it slid on (:func:`segreplay.curved_fit.fit_curved_surface`:
    shape, side, centre, axis and radius from its path and normals). Every
    other gives one plane per constrained direction, through the tool's
    position at the segment's force onset. Each surface has the estimated
    stiffness along its direction (``DEFAULT_STIFFNESS`` when the constraint
    was not identified). Damping and friction are not estimated:
    ``DEFAULT_DAMPING`` and ``DEFAULT_FRICTION``. Planes within 5° and 5 mm
    of one already found are the same surface, as are curved ones of the same
    shape and side whose radii and axes (or centres) agree within 5 mm and 5°.
    """
    planes: list[dict[str, Any]] = []
    settings = program.analysis.settings or default_settings()
    spread = float(settings.get("normal_path", default_settings()["normal_path"])["min_place_spread"])
    for s in program.contact_segments:
        assert s.constrained_directions is not None and s.direction_stiffness is not None
        stiffness0 = float(s.direction_stiffness[0])
        curved = fit_curved_surface(s, spread)
        if curved is not None:
            if not any(_same_curved(curved, q) for q in planes):
                planes.append(
                    curved
                    | {
                        "stiffness": stiffness0 if s.identified and stiffness0 > 0 else DEFAULT_STIFFNESS,
                        "damping": DEFAULT_DAMPING,
                        "friction": DEFAULT_FRICTION,
                    }
                )
            continue
        point = s.path.p[0]
        for d, k in zip(s.constrained_directions, s.direction_stiffness, strict=True):
            n = unit(d)
            same = [
                q
                for q in planes
                if float(np.asarray(q["normal"]) @ n) > np.cos(np.radians(5.0))
                and abs(float((point - np.asarray(q["point"])) @ n)) < 5e-3
            ]
            if same:
                continue
            stiffness = float(k) if s.identified and k > 0 else DEFAULT_STIFFNESS
            planes.append(
                {
                    "shape": "plane",
                    "point": [float(x) for x in point],
                    "normal": [float(x) for x in n],
                    "stiffness": stiffness,
                    "damping": DEFAULT_DAMPING,
                    "friction": DEFAULT_FRICTION,
                }
            )
    return Environment.from_dict({"surfaces": planes}).to_dict() if planes else default_environment()


def _same_curved(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Two fitted spheres or cylinders are one surface (see :func:`demonstrated_environment`)."""
    if a["shape"] != b.get("shape") or a["side"] != b.get("side") or abs(a["radius"] - b["radius"]) > 5e-3:
        return False
    d = np.asarray(a["center"]) - np.asarray(b["center"])
    if a["shape"] == "sphere":
        return float(np.linalg.norm(d)) <= 5e-3
    axis_a, axis_b = unit(np.asarray(a["axis"])), unit(np.asarray(b["axis"]))
    if abs(float(axis_a @ axis_b)) < np.cos(np.radians(5.0)):
        return False
    return float(np.linalg.norm(d - (d @ axis_a) * axis_a)) <= 5e-3


def resolve_environment(env: Any, program: TaskProgram | None = None) -> Environment:
    """``env`` parsed and validated by the core: ``None`` (the program's
    demonstrated environment, or the default table without a program), an
    ``Environment``, a dict in DESIGN.md's JSON form, or the path of such a
    JSON file.

    Raises
    ------
    DataError
        An unreadable file, a malformed environment, or another type.
    """
    if env is None:
        return Environment.from_dict(
            demonstrated_environment(program) if program is not None else default_environment()
        )
    if isinstance(env, Environment):
        return env
    if isinstance(env, (str, os.PathLike)):
        try:
            text = Path(env).read_text(encoding="utf-8")
        except OSError as e:
            raise DataError(f"env: cannot read {os.fspath(env)!r}: {e.strerror}", "env") from None
        return Environment.from_json(text)
    if isinstance(env, Mapping):
        return Environment.from_dict(dict(env))
    raise DataError(f"env: expected a dict, a JSON path or an Environment, got {type(env).__name__}", "env")
