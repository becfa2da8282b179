"""Curved surfaces end to end (issue 11, part 4): spheres and cylinders in the
environment format, the ``curved`` teacher scenario's per-sample truth
normals, the program's ``normal_path`` on a curved contact, and its replay
scored along the surface normal at the contact point. Every check is against
the analytic geometry or the simulated scene's ground truth."""

from __future__ import annotations

import copy
import dataclasses
import math
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay.program import TaskProgram
from segreplay.segmentation import default_settings
from segreplay.surface_geometry import distance_normal

#: The ``curved`` scenario's cylinder (DESIGN: the outside of a rod along y, its top at (0.40, 0, 0)).
RADIUS = 0.15
CENTER = (0.40, 0.0, -RADIUS)


def _cylinder(radius: float = RADIUS) -> dict[str, Any]:
    """The scenario's cylinder with ``radius`` about the same axis."""
    return {"shape": "cylinder", "center": list(CENTER), "axis": [0.0, 1.0, 0.0], "radius": radius}


@pytest.fixture(scope="module")
def curved() -> tuple[sr.Demonstration, TaskProgram]:
    demo = sr.simulate_demonstration("curved", seed=4)
    return demo, sr.segment(demo)


def test_sphere_and_cylinder_round_trip_with_defaults() -> None:
    env = sr.sim.Environment.from_json(
        '{"surfaces": [{"shape": "sphere", "center": [0, 0, 0.2], "radius": 0.2, "side": "inside"},'
        ' {"shape": "cylinder", "center": [0.4, 0, -0.15], "axis": [0, 2e-7, 1.0000001], "radius": 0.15},'
        ' {"point": [0, 0, 0], "normal": [0, 0, 1]}]}'
    )
    bowl, rod, table = env.surfaces
    assert isinstance(bowl, sr.sim.Sphere) and bowl.side == "inside" and bowl.radius == 0.2
    assert isinstance(rod, sr.sim.Cylinder) and rod.side == "outside"
    assert math.isclose(float(np.linalg.norm(rod.axis)), 1.0, rel_tol=0, abs_tol=1e-15)
    assert isinstance(table, sr.sim.Plane)
    assert rod.stiffness == table.stiffness == sr.sim.DEFAULTS["table"]["stiffness"]
    assert sr.sim.Environment.from_json(env.to_json()) == env
    assert sr.sim.Environment(env.surfaces) == env


@pytest.mark.parametrize(
    ("surface", "field"),
    [
        ({"shape": "sphere", "center": [0, 0, 0], "radius": -0.1}, "surfaces[0].radius"),
        ({"shape": "sphere", "center": [0, 0, 0], "radius": 0.0}, "surfaces[0].radius"),
        ({"shape": "cylinder", "center": [0, 0, 0], "axis": [0, 0, 0], "radius": 0.1}, "surfaces[0].axis"),
        ({"shape": "cylinder", "center": [0, 0, 0], "axis": [0, 1, 0]}, "surfaces[0]"),
        ({"shape": "sphere", "center": [0, 0, 0], "radius": 0.1, "side": "up"}, "surfaces[0].side"),
        ({"shape": "sphere", "center": [0, 0, 0], "radius": 0.1, "normal": [0, 0, 1]}, "surfaces[0]"),
        ({"shape": "sphere", "center": [0, 0], "radius": 0.1}, "surfaces[0]"),
        ({"shape": "torus", "center": [0, 0, 0], "radius": 0.1}, "surfaces[0]"),
        (
            {"shape": "cylinder", "center": [0, 0, 0], "axis": [0, 1, 0], "radius": 0.1, "friction": -1},
            "surfaces[0].friction",
        ),
    ],
)
def test_bad_curved_surfaces_are_named(surface: dict[str, Any], field: str) -> None:
    import json

    with pytest.raises(sr.DataError) as e:
        sr.sim.Environment.from_json(json.dumps({"surfaces": [surface]}))
    assert e.value.field.startswith(field), (e.value.field, str(e.value))
    assert "\n" not in str(e.value)


def test_schema_names_the_shapes() -> None:
    import json

    schema = json.loads(sr._core.environment_schema())
    shapes = {v["properties"]["shape"]["const"] for v in schema["$defs"]["Surface"]["oneOf"]}
    assert shapes == {"plane", "sphere", "cylinder"}


def test_distance_and_normal_are_the_analytic_ones() -> None:
    # 30° round the rod, 1 cm out; and the bottom of a bowl, 1 mm in.
    s, c = math.sin(math.radians(30)), math.cos(math.radians(30))
    x = np.array([[0.40 + 0.16 * s, 7.0, -0.15 + 0.16 * c]])
    d, n = distance_normal(_cylinder(), x)
    assert d[0] == pytest.approx(0.01, abs=1e-15) and n[0] == pytest.approx([s, 0.0, c], abs=1e-15)
    d, n = distance_normal({**_cylinder(), "side": "inside"}, x)
    assert d[0] == pytest.approx(-0.01, abs=1e-15) and n[0] == pytest.approx([-s, 0.0, -c], abs=1e-15)
    bowl = {"shape": "sphere", "center": [0.4, 0.0, 0.2], "radius": 0.2, "side": "inside"}
    d, n = distance_normal(bowl, [[0.4, 0.0, -0.001]])
    assert d[0] == pytest.approx(-0.001, abs=1e-15) and n[0] == pytest.approx([0, 0, 1], abs=1e-15)


def test_truth_records_the_radial_normal_per_sample(curved: tuple[sr.Demonstration, TaskProgram]) -> None:
    demo, _ = curved
    normals = np.asarray(demo.truth["surface_normals"])
    assert normals.shape == demo.p.shape
    # The radial direction from the axis at the recorded tip (noise 2 µm on 0.15 m).
    r = demo.p - np.asarray(CENTER)
    r[:, 1] = 0.0
    radial = r / np.linalg.norm(r, axis=1, keepdims=True)
    angle = np.degrees(np.arccos(np.clip(np.sum(normals * radial, axis=1), -1, 1)))
    assert angle.max() < 0.01
    # In contact the normal turns with the wipe (the strokes cross the top).
    (t0, t1), *_ = demo.truth["contact_intervals"]
    inside = (demo.t >= t0) & (demo.t <= t1)
    turn = np.degrees(np.ptp(np.arctan2(normals[inside, 0], normals[inside, 2])))
    assert turn > 20.0, turn
    mean = normals[inside].sum(axis=0)
    assert np.asarray(demo.truth["surface_normal"]) == pytest.approx(mean / np.linalg.norm(mean), abs=1e-9)


def _program_normals(program: TaskProgram, t: np.ndarray) -> np.ndarray:
    """The program's normal at each demonstration time (of the contact segment holding it)."""
    out = np.full((t.size, 3), np.nan)
    for s in program.contact_segments:
        inside = (t >= s.t_start) & (t <= s.t_end)
        out[inside] = s.normal_at(t[inside])
    return out


def test_normal_path_follows_the_true_normal(curved: tuple[sr.Demonstration, TaskProgram]) -> None:
    demo, program = curved
    assert any(s.normal_path is not None for s in program.contact_segments)
    normals = np.asarray(demo.truth["surface_normals"])
    worst = 0.0
    for t0, t1 in demo.truth["contact_intervals"]:
        rows = (demo.t >= t0 + 0.05) & (demo.t <= t1 - 0.05)
        got = _program_normals(program, demo.t[rows])
        assert np.isfinite(got).all(), "a contact sample outside every contact segment"
        cos = np.clip(np.sum(got * normals[rows], axis=1), -1.0, 1.0)
        worst = max(worst, float(np.degrees(np.arccos(cos)).max()))
    assert worst <= 2.0, worst


def test_normal_path_round_trips_and_is_validated(curved: tuple[sr.Demonstration, TaskProgram]) -> None:
    _, program = curved
    again = TaskProgram.from_json(program.to_json())
    k = next(i for i, s in enumerate(program.segments) if s.normal_path is not None)
    np_a, np_b = program.segments[k].normal_path, again.segments[k].normal_path
    assert np_a is not None and np_b is not None
    assert np.array_equal(np_a.t, np_b.t) and np.array_equal(np_a.n, np_b.n)
    d = program.to_dict()
    bad = copy.deepcopy(d)
    bad["segments"][k]["normal_path"]["n"][3] = [0.0, 0.0, 2.0]
    with pytest.raises(sr.DataError) as e:
        TaskProgram.from_dict(bad)
    assert e.value.field == f"segments[{k}].normal_path.n" and e.value.index == 3
    bad = copy.deepcopy(d)
    bad["segments"][k]["normal_path"]["t"] = bad["segments"][k]["normal_path"]["t"][:-1]
    with pytest.raises(sr.DataError, match=r"normal_path\.n"):
        TaskProgram.from_dict(bad)
    bad = copy.deepcopy(d)
    n = bad["segments"][k]["normal"]
    bad["segments"][k]["normal_path"]["n"][0] = [-x for x in n]
    with pytest.raises(sr.DataError, match="points into the surface"):
        TaskProgram.from_dict(bad)
    bad = copy.deepcopy(d)
    bad["segments"][k]["normal_path"]["m"] = []
    with pytest.raises(sr.DataError, match="unknown field"):
        TaskProgram.from_dict(bad)


def test_flat_programs_have_no_normal_path() -> None:
    for scenario in ("wipe", "tilted"):
        program = sr.segment(sr.simulate_demonstration(scenario, seed=5))
        assert all(s.normal_path is None for s in program.contact_segments)
        assert all("normal_path" not in s for s in program.to_dict()["segments"])


@pytest.mark.parametrize("scale", [1.0, 0.8, 1.2])
def test_replay_follows_the_cylinder(curved: tuple[sr.Demonstration, TaskProgram], scale: float) -> None:
    """The demonstrated cylinder: completed, force error ≤ 10 %, no loss. Its
    radius ±20 % about the same axis (the surface 3 cm higher or lower under
    the wipe): completed, no loss (the force error there is not a target:
    measured 7-14 % on seeds 4, 21, 41 and 101)."""
    _, program = curved
    env = {"surfaces": [_cylinder(RADIUS * scale)]}
    trace = sr.replay(program, env=env)
    m = sr.evaluate(trace, program)
    assert m["completed"], m
    assert m["contact_losses"] == 0, m
    if scale == 1.0:
        assert m["force_rms_error_rel"] <= 0.10, m


def test_evaluate_scores_along_the_normal_at_the_contact_point(
    curved: tuple[sr.Demonstration, TaskProgram],
) -> None:
    """On the cylinder the true force lies in the friction cone about the
    radial normal at the tip (the normal the contact law used, from the
    analytic geometry), and ``evaluate`` scores the force along it."""
    _, program = curved
    env = {"surfaces": [_cylinder()]}
    trace = sr.replay(program, env=env)
    k = next(i for i, s in enumerate(program.segments) if s.normal_path is not None)
    rows = np.flatnonzero(trace.segment == k)
    _, n = distance_normal(_cylinder(), trace.p[rows])
    radial = -np.sum(trace.f_true[rows] * n, axis=1)
    total = np.linalg.norm(trace.f_true[rows], axis=1)
    # Coulomb friction is tangential: the radial push is the force less its friction.
    mu = sr.sim.DEFAULTS["table"]["friction"]
    touching = radial > 1.0
    # Slipping samples sit on the cone; 1e-4 allows for the tip moving ~0.1 mm
    # within a tick (the normal there turns by < 0.05°).
    assert np.all(total[touching] <= radial[touching] * math.sqrt(1 + mu * mu) * (1 + 1e-4))
    assert np.mean(total[touching] >= radial[touching] * math.sqrt(1 + mu * mu) * (1 - 1e-3)) > 0.1
    m = sr.evaluate(trace, program, env=env)
    assert m["force_rms_error_rel"] <= 0.10, m


def test_demonstrated_environment_is_the_cylinder(curved: tuple[sr.Demonstration, TaskProgram]) -> None:
    """Without ``env`` the replay runs on the demonstrated environment as the program knows it: on
    a curved contact, the cylinder fitted to its path and ``normal_path`` (the scene's: outside,
    axis y, radius 0.15 m; measured 0.1497-0.1499 m and 0.2-0.4 mm from the axis on four seeds).
    Replayed there it completes without a loss, its force error (scored on the true cylinder)
    within 10 %."""
    _, program = curved
    (surface,) = sr.replay_environment.demonstrated_environment(program)["surfaces"]
    assert surface["shape"] == "cylinder" and surface["side"] == "outside"
    axis = np.asarray(surface["axis"])
    assert abs(axis @ np.array([0.0, 1.0, 0.0])) >= math.cos(math.radians(2.0))
    assert abs(surface["radius"] - RADIUS) <= 0.01 * RADIUS
    off = np.asarray(surface["center"]) - np.asarray(CENTER)
    assert np.linalg.norm(off - (off @ axis) * axis) <= 2e-3
    k = program.contact_segments[0].stiffness_interval
    assert k is not None and k[0] <= surface["stiffness"] <= k[1]
    trace = sr.replay(program)
    m = sr.evaluate(trace, program, env={"surfaces": [_cylinder()]})
    assert m["completed"] and m["contact_losses"] == 0 and m["force_rms_error_rel"] <= 0.10, m


def _sphere_segment(template: sr.program.Segment, side: str) -> tuple[sr.program.Segment, np.ndarray]:
    """A contact wiping a figure eight over a sphere of radius 0.2 m centred at (0.4, 0, 0.3)
    (the bottom of a bowl inside, the top of a ball outside): its path on the surface and its
    analytic normals, out of the surface into the free space."""
    centre = np.array([0.4, 0.0, 0.3])
    t = np.linspace(0.0, 4.0, 201)
    a, b = 0.4 * np.sin(np.pi * t / 2.0), 0.25 * np.sin(np.pi * t)
    d = np.stack([np.sin(a), np.sin(b), np.cos(a) * np.cos(b)], axis=1)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    if side == "inside":
        d = d * np.array([1.0, 1.0, -1.0])
    x = centre + 0.2 * d
    n = d if side == "outside" else -d
    mean = n.mean(axis=0) / np.linalg.norm(n.mean(axis=0))
    seg = dataclasses.replace(
        template,
        path=sr.program.Path(t, x),
        normal=mean,
        normal_path=sr.program.NormalPath(t, n),
    )
    return seg, centre


@pytest.mark.parametrize("side", ["inside", "outside"])
def test_a_sphere_is_fitted_from_its_path_and_normals(
    curved: tuple[sr.Demonstration, TaskProgram], side: str
) -> None:
    """A path spreading in two directions over a sphere, with the sphere's own normals: the fit is
    that sphere (shape, side, centre and radius), against the analytic geometry."""
    from segreplay.curved_fit import fit_curved_surface

    seg, centre = _sphere_segment(curved[1].contact_segments[0], side)
    fit = fit_curved_surface(seg, default_settings()["normal_path"]["min_place_spread"])
    assert fit is not None and fit["shape"] == "sphere" and fit["side"] == side, fit
    assert abs(fit["radius"] - 0.2) <= 1e-9 and np.linalg.norm(np.asarray(fit["center"]) - centre) <= 1e-9


def test_normal_path_settings_are_settable_recorded_and_checked(
    curved: tuple[sr.Demonstration, TaskProgram],
) -> None:
    """The normal path's settings are one group of the analysis settings: settable (a turn
    threshold above the cylinder's ±22° leaves the contact without a ``normal_path``), recorded in
    the program's ``analysis`` block, and a bad or unknown one is refused naming it."""
    demo, program = curved
    assert program.analysis.settings is not None
    assert program.analysis.settings["normal_path"] == default_settings()["normal_path"]
    strict = sr.segment(demo, settings={"normal_path": {"min_turn_deg": 60.0}})
    assert all(s.normal_path is None for s in strict.contact_segments)
    assert strict.analysis.settings is not None
    assert strict.analysis.settings["normal_path"]["min_turn_deg"] == 60.0
    with pytest.raises(sr.DataError, match=r"normal_path\.min_explained"):
        sr.segment(demo, settings={"normal_path": {"min_explained": 1.5}})
    with pytest.raises(sr.DataError, match="min_turn"):
        sr.segment(demo, settings={"normal_path": {"min_turn": 3.0}})
