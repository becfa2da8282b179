"""segreplay.sim: the closed loop from Python, against independent references
(the contact law's static penetration F/K, a two-link kinetic energy written
here from the documented masses, the ground truth beside the sensors)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import segreplay as sr
from segreplay import sim

Q0 = (0.3, -1.6)


def press(env: sim.Environment, newtons: float, seconds: float = 2.5, **kw: object) -> sim.SimResult:
    """Force control along z (no normal stiffness, 200 N·s/m), pushing ``newtons`` down from 8 cm above."""
    arm = sim.Arm()
    tip = sim.tip_position(arm, Q0)
    n = int(seconds / 1e-3)
    ctrl = sim.Controller(stiffness=(1000.0, 0.0, 0.0), damping=(60.0, 0.0, 200.0))
    force = np.tile([0.0, 0.0, -newtons], (n, 1))
    return sim.run(arm, env, ctrl, np.tile(tip, (n, 1)), force=force, q0=Q0, **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize("stiffness", [2e4, 5e3])
def test_static_press_penetration_is_f_over_k(stiffness: float) -> None:
    env = sim.Environment((sim.Plane(stiffness=stiffness),))
    res = press(env, 10.0)
    f_n = -res.force_true[-200:, 2]
    assert abs(f_n.mean() - 10.0) < 0.05
    expected = f_n.mean() / stiffness
    assert abs(res.penetration[-1] - expected) <= 0.05 * expected


M1, C1, I1 = 2.0, 0.20, 0.027117  # planar2's links as documented in presets.rs
M2, C2, I2, L1 = 1.5, 0.21, 0.0197875, 0.40
G = 9.81


def two_link_gravity(q: np.ndarray) -> np.ndarray:
    """g(q) = ∂V/∂q with V = G (m1 c1 sin q1 + m2 (l1 sin q1 + c2 sin(q1 + q2)))."""
    c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
    return np.array([G * (M1 * C1 * c1 + M2 * (L1 * c1 + C2 * c12)), G * M2 * C2 * c12])


def two_link_acceleration(q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """The textbook two-link equations of motion (Siciliano et al. 2009, § 7.3.2)."""
    cos2, sin2 = math.cos(q[1]), math.sin(q[1])
    m11 = I1 + M1 * C1**2 + I2 + M2 * (L1**2 + C2**2 + 2 * L1 * C2 * cos2)
    m12 = I2 + M2 * (C2**2 + L1 * C2 * cos2)
    m22 = I2 + M2 * C2**2
    h = M2 * L1 * C2 * sin2
    bias = np.array([-h * (2 * qd[0] * qd[1] + qd[1] ** 2), h * qd[0] ** 2]) + two_link_gravity(q)
    return np.asarray(np.linalg.solve([[m11, m12], [m12, m22]], tau - bias))


def test_gravity_compensated_rigid_arm_matches_independent_rk4() -> None:
    # Zero impedance: u = g(q_k) held over each 1 ms tick, so a rigid,
    # frictionless arm coasts. Reference: the same zero-order-hold loop on the
    # textbook equations, RK4 at 0.1 ms.
    arm = sim.Arm(rigid=True, motors=sim.Motor(rotor_inertia=0.0, damping=0.0))
    ctrl = sim.Controller(stiffness=(0.0, 0.0, 0.0), damping=(0.0, 0.0, 0.0))
    n, sub = 1000, 10
    qd0 = (0.8, -1.2)
    res = sim.run(arm, sim.Environment.free_space(), ctrl, np.zeros((n, 3)), q0=Q0, qd0=qd0)
    q, qd = np.array(Q0), np.array(qd0)
    ref = np.empty((n, 2))
    h = 1e-3 / sub
    for k in range(n):
        ref[k] = q
        u = two_link_gravity(q)
        for _ in range(sub):
            k1q, k1v = qd, two_link_acceleration(q, qd, u)
            k2q, k2v = qd + h / 2 * k1v, two_link_acceleration(q + h / 2 * k1q, qd + h / 2 * k1v, u)
            k3q, k3v = qd + h / 2 * k2v, two_link_acceleration(q + h / 2 * k2q, qd + h / 2 * k2v, u)
            k4q, k4v = qd + h * k3v, two_link_acceleration(q + h * k3q, qd + h * k3v, u)
            q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            qd = qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    err = np.abs(res.q - ref).max()
    print(f"max |q - q_ref| over 1 s: {err:.2e} rad")
    assert err <= 2e-2


def test_sensors_are_truth_plus_noise_and_bias() -> None:
    sensors = sim.Sensors(force_noise=0.05, force_bias=(0.1, 0.0, -0.2))
    res = press(sim.Environment(), 8.0, sensors=sensors, seed=3)
    err = res.force - res.force_true
    assert np.allclose(err.mean(axis=0), [0.1, 0.0, -0.2], atol=0.01)
    assert np.allclose(err.std(axis=0), 0.05, rtol=0.1)


def test_runs_are_deterministic_per_seed() -> None:
    sensors = sim.Sensors(force_noise=0.05)
    a = press(sim.Environment(), 5.0, seconds=0.5, sensors=sensors, seed=1)
    b = press(sim.Environment(), 5.0, seconds=0.5, sensors=sensors, seed=1)
    c = press(sim.Environment(), 5.0, seconds=0.5, sensors=sensors, seed=2)
    assert np.array_equal(a.force, b.force) and np.array_equal(a.q, b.q)
    assert not np.array_equal(a.force, c.force)


def test_result_shapes_and_setpoints_recorded() -> None:
    arm = sim.Arm("spatial3")
    q0 = (0.2, 0.3, -1.6)
    tip = sim.tip_position(arm, q0)
    n = 300
    pos = np.tile(tip, (n, 1))
    res = sim.run(arm, sim.Environment.free_space(), sim.Controller(), pos, q0=q0)
    assert res.q.shape == (n, 3) and res.tip.shape == (n, 3) and res.mode.dtype == np.uint32
    assert np.array_equal(res.setpoint_position, pos)
    assert np.allclose(res.t, np.arange(n) * 1e-3)
    assert np.abs(res.tip - tip).max() < 1e-3
    assert res.end == "horizon reached"


def test_safety_stop_ends_the_run_with_its_reason() -> None:
    res = press(sim.Environment(), 10.0, seconds=3.0)
    assert res.end == "horizon reached"
    arm = sim.Arm()
    tip = sim.tip_position(arm, Q0)
    n = 3000
    ctrl = sim.Controller(stiffness=(1000.0, 0.0, 0.0), damping=(60.0, 0.0, 200.0), force_limit=6.0)
    stopped = sim.run(
        arm, sim.Environment(), ctrl, np.tile(tip, (n, 1)), force=np.tile([0, 0, -10.0], (n, 1))
    )
    assert stopped.end.startswith("safety stop: tip force")
    assert len(stopped.t) < n


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"position": np.zeros((10, 2))}, "position"),
        ({"position": np.full((10, 3), np.nan)}, "position"),
        ({"force": np.zeros((9, 3))}, "force"),
        ({"q0": (0.1, 0.2, 0.3)}, "q0"),
        ({"arm": sim.Arm(motors=sim.Motor(stiffness=-1.0))}, "motors[0].stiffness"),
        ({"arm": sim.Arm(motors=sim.Motor(coulomb=1.0, stiction=0.5))}, "motors[0].stiction"),
        ({"controller": sim.Controller(b0_ratio=1.5)}, "b0_ratio"),
        ({"controller": sim.Controller(stiffness=(-1.0, 0.0, 0.0))}, "stiffness"),
        ({"controller": sim.Controller(frame=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0)))}, "frame"),
        ({"arm": sim.Arm(rigid=True), "controller": sim.Controller(b0_ratio=0.2)}, "b0_ratio"),
        ({"dt": 0.0}, "dt"),
        ({"link_substeps": 0}, "link_substeps"),
        ({"solver_substeps": 0}, "solver_substeps"),
        ({"solver_substeps": 17}, "solver_substeps"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_input_raises_data_error_naming_the_field(kwargs: dict[str, object], field: str) -> None:
    args: dict[str, object] = {
        "arm": sim.Arm(),
        "env": sim.Environment(),
        "controller": sim.Controller(),
        "position": np.zeros((10, 3)),
    }
    args.update(kwargs)
    with pytest.raises(sr.DataError) as info:
        sim.run(**args)  # type: ignore[arg-type]
    assert info.value.field.endswith(field), (info.value.field, str(info.value))


@pytest.mark.parametrize(
    ("plane", "field"),
    [
        ({"normal": (0.0, 0.0, 2.0)}, "surfaces[0].normal"),
        ({"stiffness": 0.0}, "surfaces[0].stiffness"),
        ({"damping": -1.0}, "surfaces[0].damping"),
        ({"friction": float("nan")}, "environment"),
    ],
)
def test_a_bad_surface_is_refused_when_the_environment_is_made(plane: dict[str, float], field: str) -> None:
    with pytest.raises(sr.DataError) as info:
        sim.Environment((sim.Plane(**plane),))  # type: ignore[arg-type]
    assert info.value.field == field, str(info.value)


def test_bad_arm_name() -> None:
    with pytest.raises(sr.DataError, match="planar2"):
        sim.Arm("scara")  # type: ignore[arg-type]


def test_environment_json_round_trip(tmp_path: Path) -> None:
    table = sim.Environment()
    assert table.surfaces[0] == sim.Plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 2e4, 50.0, 0.3)
    wall = sim.Plane(
        point=(0.6, 0.0, 0.0), normal=(-1.0, 0.0, 0.0), stiffness=1e4, damping=20.0, friction=0.5
    )
    env = sim.Environment((table.surfaces[0], wall))
    assert sim.Environment.from_json(env.to_json()) == env
    path = tmp_path / "env.json"
    env.save(path)
    assert sim.Environment.load(path) == env
    doc = '{"surfaces": [{"point": [0, 0, 0.02], "normal": [0, 0, 1], "stiffness": 1e4}]}'
    parsed = sim.Environment.from_json(doc)
    assert parsed.surfaces[0].point == (0.0, 0.0, 0.02)
    assert parsed.surfaces[0].damping == sim.DEFAULTS["table"]["damping"] == 50.0
    assert parsed.surfaces[0].shape == "plane"
    plane = '"point": [0, 0, 0], "normal": [0, 0, 1]'
    for bad, field in [
        ("{", "environment"),
        ('{"surfaces": 3}', "surfaces"),
        ('{"surfaces": [{"shape": "box"}]}', "surfaces[0].shape"),
        ('{"surfaces": [{' + plane + ', "stiffness": "hard"}]}', "surfaces[0]"),
        ('{"surfaces": [{' + plane + ', "colour": 1}]}', "surfaces[0].colour"),
        ('{"surfaces": [{"point": [0, 0, 0]}]}', "surfaces[0].normal"),
    ]:
        with pytest.raises(sr.DataError) as info:
            sim.Environment.from_json(bad)
        assert info.value.field == field


def test_default_q0_is_above_the_table() -> None:
    tip = sim.tip_position(sim.Arm(), Q0)
    assert math.isclose(tip[2], 0.081, abs_tol=1e-3) and tip[1] == 0.0
