"""Which column of a demonstration table is which.

A table's header names its columns; :func:`resolve_columns` finds the
demonstration's *roles* among them: ``t``, ``x y z`` (tool-tip position),
``fx fy fz`` (force) and the optional joint columns ``q1..qn``, ``tau1..taun``
(DESIGN.md). Recognised spellings (case, ``_``, ``.``, ``-`` and spaces do
not matter):

============  =====================================================================
role          header names
============  =====================================================================
``t``         ``t``, ``time``, ``timestamp``, ``stamp``
``x``         ``x``, ``px``, ``pos_x``, ``position_x``, ``tcp_x``, ``tip_x``, ``ee_x``, ...
``fx``        ``fx``, ``force_x``, ``wrench.force.x``
``q1``        ``q1``, ``joint1``, ``j1``, ``joint_position_1``
``tau1``      ``tau1``, ``torque1``, ``effort1``, ``joint_torque_1``
============  =====================================================================

A unit in the name (``t_ms``, ``time [us]``, ``x_mm``, ``fx (N)``,
``q1_deg``, ``tau1_Nmm``) is converted to SI. Columns that match no role
are ignored (and listed). A role that two columns could fill is an error
that lists both; name the one to use, ``columns={"x": "px"}`` (CLI
``--columns x=px``), and give a unit the header lacks as ``NAME:UNIT``
(``x=px:mm``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .errors import DataError

__all__ = ["BASE_ROLES", "ColumnLayout", "describe_layout", "parse_columns_option", "resolve_columns"]

BASE_ROLES = ("t", "x", "y", "z", "fx", "fy", "fz")
"""The roles every demonstration table fills, in DESIGN.md's header order."""

_UNITS: dict[str, dict[str, float]] = {
    "time": {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "μs": 1e-6, "ns": 1e-9},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6},
    "force": {"n": 1.0, "kn": 1e3, "mn": 1e-3},
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
    "torque": {"nm": 1.0, "n·m": 1.0, "n.m": 1.0, "nmm": 1e-3, "mnm": 1e-3},
}
"""Units recognised per quantity (lower case) and their factor to SI."""

_AXES = ("x", "y", "z")
_POSITION_STEMS = ("", "p", "pos", "position", "tcp", "tip", "ee", "tool", "poseposition")
_FORCE_STEMS = ("f", "force", "wrenchforce")
_JOINT_STEMS = {
    "q": ("q", "joint", "j", "jointposition", "jointpos"),
    "tau": ("tau", "torque", "effort", "jointtorque", "jointeffort"),
}

_NAMES: dict[str, str] = {name: "t" for name in ("t", "time", "timestamp", "stamp")}
_NAMES.update({stem + a: a for stem in _POSITION_STEMS for a in _AXES})
_NAMES.update({stem + a: "f" + a for stem in _FORCE_STEMS for a in _AXES})
"""Normalised header name → role, for the fixed roles."""

_JOINT = re.compile(r"^(?P<stem>[a-z]+?)(?P<n>[0-9]+)$")
_BRACKET = re.compile(r"^(?P<base>.*?)\s*[\[({](?P<unit>[^\])}]*)[\])}]\s*$")
_SEPARATORS = re.compile(r"[\s_.\-/:]+")


def _quantity(role: str) -> str:
    if role == "t":
        return "time"
    if role in _AXES:
        return "length"
    if role.startswith("tau"):
        return "torque"
    if role.startswith("q"):
        return "angle"
    return "force"


def _role_of(base: str) -> str | None:
    """The role a normalised name (no unit) stands for, or ``None``."""
    if base in _NAMES:
        return _NAMES[base]
    m = _JOINT.match(base)
    if m and int(m["n"]) >= 1:
        for role, stems in _JOINT_STEMS.items():
            if m["stem"] in stems:
                return f"{role}{int(m['n'])}"
    return None


def _normalise(text: str) -> str:
    return _SEPARATORS.sub("", text.strip().lower())


def _unit_factor(role: str, unit: str) -> float | None:
    return _UNITS[_quantity(role)].get(unit.strip().lower().replace(" ", ""))


@dataclass(frozen=True)
class _Match:
    role: str
    unit: str | None
    scale: float


def _match(name: str) -> _Match | None:
    """The role a header name fills, with the unit its name gives, or ``None``."""
    text = name.strip()
    bracket = _BRACKET.match(text)
    if bracket:
        role = _role_of(_normalise(bracket["base"]))
        if role is None:
            return None
        factor = _unit_factor(role, bracket["unit"])
        return None if factor is None else _Match(role, bracket["unit"].strip(), factor)
    role = _role_of(_normalise(text))
    if role is not None:
        return _Match(role, None, 1.0)
    tokens = [tok for tok in _SEPARATORS.split(text) if tok]
    if len(tokens) > 1:
        role = _role_of("".join(tokens[:-1]).lower())
        if role is not None:
            factor = _unit_factor(role, tokens[-1])
            if factor is not None:
                return _Match(role, tokens[-1], factor)
    return None


@dataclass(frozen=True)
class ColumnLayout:
    """Where each role of a demonstration is in a table.

    Attributes
    ----------
    index : dict
        Role (``t``, ``x``, ..., ``q1``, ``tau1``) → column index.
    names : dict
        Role → the header name used.
    units : dict
        Role → the unit converted from (only roles with a unit).
    scale : dict
        Role → the factor to SI applied (only factors other than 1).
    ignored : list of str
        Header names that fill no role.
    joints : int
        Number of ``q`` columns; ``torques`` the number of ``tau`` columns.
    default : bool
        The header is DESIGN.md's ``t,x,y,z,fx,fy,fz[,q1..qn][,tau1..taun]``.
    """

    index: dict[str, int]
    names: dict[str, str]
    units: dict[str, str] = field(default_factory=dict)
    scale: dict[str, float] = field(default_factory=dict)
    ignored: list[str] = field(default_factory=list)
    joints: int = 0
    torques: int = 0
    default: bool = False

    def describe(self) -> str:
        """One line: ``t=time_ms (ms, ×0.001), x=px, ...; ignored a, b`` (:func:`describe_layout`)."""
        return describe_layout(self.to_dict())

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able record of the layout (for a demonstration's ``meta``)."""
        return {
            "columns": dict(self.names),
            "units": dict(self.units),
            "scale": dict(self.scale),
            "ignored": list(self.ignored),
        }


def describe_layout(record: Mapping[str, Any]) -> str:
    """One line naming the column of each role, its unit and scale, the
    delimiter and decimal comma when given and not ``,`` / ``.``, and the
    ignored columns, from a :meth:`ColumnLayout.to_dict` record (or a CSV's
    ``meta["source"]``, which holds one)."""
    units, scale = record.get("units", {}), record.get("scale", {})
    parts = []
    for role, name in record.get("columns", {}).items():
        text = role if name == role else f"{role}={name}"
        if role in units:
            factor = scale.get(role, 1.0)
            text += f" ({units[role]}" + (f", ×{factor:g})" if factor != 1.0 else ")")
        parts.append(text)
    line = ", ".join(parts)
    if record.get("delimiter", ",") != ",":
        line += f"; delimiter {record['delimiter']!r}"
    if record.get("decimal", ".") == ",":
        line += ", decimal comma"
    if record.get("ignored"):
        line += "; ignored " + ", ".join(record["ignored"])
    return line


def parse_columns_option(text: str) -> dict[str, str]:
    """``"t=time,x=px:mm"`` → ``{"t": "time", "x": "px:mm"}`` (the CLI's ``--columns``)."""
    out: dict[str, str] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        role, sep, name = item.partition("=")
        if not sep or not role.strip() or not name.strip():
            raise DataError(f"columns: expected ROLE=NAME[,ROLE=NAME...], got {item.strip()!r}", "columns")
        out[role.strip()] = name.strip()
    return out


def _is_role(role: str) -> bool:
    return role in BASE_ROLES or bool(re.fullmatch(r"(q|tau)[1-9][0-9]*", role))


def _user_column(role: str, spec: str, header: list[str]) -> tuple[int, _Match]:
    """The column and unit a user named for ``role`` (``NAME`` or ``NAME:UNIT``)."""
    stripped = [h.strip() for h in header]
    name, unit = spec, None
    if spec not in stripped and ":" in spec:
        head, _, tail = spec.rpartition(":")
        if _unit_factor(role, tail) is not None:
            name, unit = head.strip(), tail.strip()
    if name not in stripped:
        folded = [h.lower() for h in stripped]
        if folded.count(name.lower()) != 1:
            shown = ", ".join(stripped[:12]) + (", ..." if len(stripped) > 12 else "")
            raise DataError(f"columns: {role}={spec}: no column {name!r} in the header ({shown})", "columns")
        col = folded.index(name.lower())
    else:
        col = stripped.index(name)
    if unit is not None:
        return col, _Match(role, unit, _unit_factor(role, unit) or 1.0)
    found = _match(header[col])
    if found is not None and found.unit is not None and _quantity(found.role) == _quantity(role):
        return col, _Match(role, found.unit, found.scale)
    return col, _Match(role, None, 1.0)


def resolve_columns(header: list[str], columns: Mapping[str, str] | str | None = None) -> ColumnLayout:
    """The :class:`ColumnLayout` of a table with ``header``.

    Parameters
    ----------
    header : list of str
        The column names, in order.
    columns : mapping or str, optional
        Roles named by the user (``{"t": "time", "x": "px:mm"}`` or
        ``"t=time,x=px:mm"``); the other roles are recognised from the header.

    Raises
    ------
    DataError
        An unknown role or a column not in the header (``field`` ``"columns"``),
        a role that no column or more than one column fills (``field`` the
        role), joint columns that are not numbered ``1..n``.
    """
    given = parse_columns_option(columns) if isinstance(columns, str) else dict(columns or {})
    chosen: dict[str, tuple[int, _Match]] = {}
    for role, spec in given.items():
        if not isinstance(role, str) or not _is_role(role):
            raise DataError(
                f"columns: unknown role {role!r} (expected t, x, y, z, fx, fy, fz, q1.., tau1..)", "columns"
            )
        if not isinstance(spec, str) or not spec.strip():
            raise DataError(f"columns: {role}: expected a column name, got {spec!r}", "columns")
        chosen[role] = _user_column(role, spec.strip(), header)
    by_column: dict[int, str] = {}
    for role, (col, _) in chosen.items():
        if col in by_column:
            raise DataError(
                f"columns: {header[col].strip()!r} given for both {by_column[col]} and {role}", "columns"
            )
        by_column[col] = role
    candidates: dict[str, list[tuple[int, _Match]]] = {}
    for col, name in enumerate(header):
        found = None if col in by_column else _match(name)
        if found is not None and found.role not in chosen:
            candidates.setdefault(found.role, []).append((col, found))
    for role, cands in candidates.items():
        if len(cands) > 1:
            listed = ", ".join(repr(header[c].strip()) for c, _ in cands)
            raise DataError(
                f"{role}: ambiguous header, candidates {listed} (name one: --columns {role}=NAME, "
                f"or columns={{{role!r}: NAME}})",
                role,
            )
        chosen[role] = cands[0]
    for role in BASE_ROLES:
        if role not in chosen:
            shown = ", ".join(h.strip() for h in header[:12]) + (", ..." if len(header) > 12 else "")
            raise DataError(
                f"{role}: no column for {role} in the header ({shown}); name it with --columns {role}=NAME "
                f"or columns={{{role!r}: NAME}}",
                role,
            )
    joints = _numbered(chosen, "q")
    torques = _numbered(chosen, "tau")
    order = [
        *BASE_ROLES,
        *(f"q{i}" for i in range(1, joints + 1)),
        *(f"tau{i}" for i in range(1, torques + 1)),
    ]
    used = {col for col, _ in chosen.values()}
    names = {role: header[chosen[role][0]].strip() for role in order}
    layout = ColumnLayout(
        index={role: chosen[role][0] for role in order},
        names=names,
        units={r: m.unit for r in order if (m := chosen[r][1]).unit is not None},
        scale={r: m.scale for r in order if (m := chosen[r][1]).scale != 1.0},
        ignored=[h.strip() for c, h in enumerate(header) if c not in used],
        joints=joints,
        torques=torques,
        default=[h.strip() for h in header] == order,
    )
    return layout


def _numbered(chosen: dict[str, tuple[int, _Match]], stem: str) -> int:
    """How many ``stem1..stemN`` roles there are; a gap in the numbering is an error."""
    numbers = sorted(int(r[len(stem) :]) for r in chosen if re.fullmatch(stem + r"[0-9]+", r))
    if numbers != list(range(1, len(numbers) + 1)):
        shown = ", ".join(f"{stem}{n}" for n in numbers)
        raise DataError(f"{stem}: joint columns {shown}: expected {stem}1..{stem}{len(numbers)}", stem)
    return len(numbers)
