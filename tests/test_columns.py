"""Column layouts: which header name fills which role, with which unit (a
table of spellings written out by hand), and the errors for what cannot be
resolved."""

from __future__ import annotations

import math

import pytest

import segreplay as sr
from segreplay.columns import describe_layout, parse_columns_option, resolve_columns

BASE = ["t", "x", "y", "z", "fx", "fy", "fz"]


@pytest.mark.parametrize(
    ("name", "role", "scale"),
    [
        ("t", "t", 1.0),
        ("Time", "t", 1.0),
        ("timestamp", "t", 1.0),
        ("time_stamp", "t", 1.0),
        ("stamp", "t", 1.0),
        ("t_s", "t", 1.0),
        ("t_ms", "t", 1e-3),
        ("time_us", "t", 1e-6),
        ("time [µs]", "t", 1e-6),
        ("time (ns)", "t", 1e-9),
        ("x", "x", 1.0),
        ("px", "x", 1.0),
        ("p_x", "x", 1.0),
        ("pos_x", "x", 1.0),
        ("Position X", "x", 1.0),
        ("position_x_mm", "x", 1e-3),
        ("x_mm", "x", 1e-3),
        ("X [cm]", "x", 1e-2),
        ("tcp.y", "y", 1.0),
        ("ee_z_um", "z", 1e-6),
        ("pose.position.z", "z", 1.0),
        ("fx", "fx", 1.0),
        ("Fx", "fx", 1.0),
        ("F_x", "fx", 1.0),
        ("force_x", "fx", 1.0),
        ("fx_N", "fx", 1.0),
        ("Fy (kN)", "fy", 1e3),
        ("force.z [mN]", "fz", 1e-3),
        ("wrench.force.z", "fz", 1.0),
        ("q1", "q1", 1.0),
        ("joint_3", "q3", 1.0),
        ("q2_deg", "q2", math.pi / 180),
        ("j12", "q12", 1.0),
        ("tau1", "tau1", 1.0),
        ("torque_2", "tau2", 1.0),
        ("effort1 [Nmm]", "tau1", 1e-3),
        ("joint_torque_4_Nm", "tau4", 1.0),
    ],
)
def test_spellings(name: str, role: str, scale: float) -> None:
    header = [name if r == role else r for r in BASE]
    if role not in BASE:  # q3 needs q1, q2 beside it
        stem = role.rstrip("0123456789")
        header += [f"{stem}{i}" for i in range(1, int(role[len(stem) :]))] + [name]
    layout = resolve_columns(header)
    assert layout.names[role] == name
    assert layout.index[role] == header.index(name)
    assert math.isclose(layout.scale.get(role, 1.0), scale, rel_tol=1e-15)


@pytest.mark.parametrize(
    "name", ["tx", "qx", "qw", "torque_x", "x_feet", "fx_lbf", "q0", "velocity_x", "", "t2"]
)
def test_names_that_fill_no_role_are_ignored(name: str) -> None:
    layout = resolve_columns([*BASE, name])
    assert layout.ignored == [name] and not layout.default


def test_the_default_layout() -> None:
    layout = resolve_columns([*BASE, "q1", "q2", "tau1", "tau2"])
    assert layout.default and layout.joints == 2 and layout.torques == 2
    assert list(layout.index.values()) == list(range(11))
    assert not resolve_columns(["T", "X", "Y", "Z", "FX", "FY", "FZ"]).default  # recognised, not verbatim


def test_missing_and_ambiguous_roles() -> None:
    with pytest.raises(sr.DataError, match="fz: no column for fz") as e:
        resolve_columns(BASE[:-1])
    assert e.value.field == "fz"
    with pytest.raises(sr.DataError, match="t: ambiguous header, candidates 't', 'timestamp'"):
        resolve_columns([*BASE, "timestamp"])
    layout = resolve_columns([*BASE, "timestamp"], {"t": "timestamp"})
    assert layout.index["t"] == 7 and layout.ignored == ["t"]
    with pytest.raises(sr.DataError, match="tau: joint columns tau2"):
        resolve_columns([*BASE, "tau2"])


def test_user_units_and_descriptions() -> None:
    layout = resolve_columns(
        ["a", "b", "c", "d", "e", "f", "g"], "t=a:ms,x=b:mm,y=c:mm,z=d:mm,fx=e,fy=f,fz=g"
    )
    assert layout.scale == {"t": 1e-3, "x": 1e-3, "y": 1e-3, "z": 1e-3}
    assert describe_layout(layout.to_dict()).startswith("t=a (ms, ×0.001), x=b (mm, ×0.001)")
    # A header with its own unit keeps it when named without one.
    assert resolve_columns([*BASE[:1], "pos_x_mm", *BASE[2:]], {"x": "pos_x_mm"}).scale == {"x": 1e-3}
    # A colon that is not a unit belongs to the name.
    assert resolve_columns([*BASE[:1], "a:b", *BASE[2:]], {"x": "a:b"}).names["x"] == "a:b"
    assert parse_columns_option(" t = time , x=px:mm ,") == {"t": "time", "x": "px:mm"}
    with pytest.raises(sr.DataError, match="columns: x: expected a column name"):
        resolve_columns(BASE, {"x": ""})
