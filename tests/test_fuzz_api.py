"""Fuzz targets of the public entry points that run Rust: svd3, rolling WLS,
impedance estimation, segmentation, preprocessing, the datasets, the
teacher, replay, the closed-loop simulation and the replay metrics. Hostile
arrays (NaN, inf, huge, subnormal, wrong shapes and dtypes) and parameters
(negative, zero, NaN, huge, wrong types) either succeed or raise inside the
error tree (tests/fuzz_budget.py): no panic, no crash, no OverflowError."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes, arrays

import segreplay as sr
from fuzz_budget import budget, tolerated

SPECIAL = [0.0, -0.0, 1.0, -1.0, 1e-320, 1e300, -1e300, float("nan"), float("inf"), -float("inf")]
reals = st.one_of(st.floats(), st.sampled_from(SPECIAL), st.integers(-(10**6), 10**6))
ints = st.one_of(
    st.integers(-5, 50), st.sampled_from([-(2**63), 2**64, 10**9, 0]), st.floats(-2, 2), st.none()
)
elements = st.one_of(st.floats(width=64), st.sampled_from(SPECIAL))


def matrix(rows: st.SearchStrategy[int], cols: st.SearchStrategy[int] | int) -> st.SearchStrategy[np.ndarray]:
    shape = st.tuples(rows, cols if isinstance(cols, st.SearchStrategy) else st.just(cols))
    return arrays(np.float64, shape, elements=elements)


def odd_arrays() -> st.SearchStrategy[Any]:
    """Arrays of any shape and of dtypes a user might pass, plus lists and None."""
    return st.one_of(
        arrays(
            st.sampled_from([np.float64, np.float32, np.int64, np.bool_, np.complex128]),
            array_shapes(max_dims=3, max_side=5),
        ),
        st.lists(reals, max_size=6),
        st.none(),
    )


@st.composite
def demos(draw: st.DrawFn, max_n: int = 60) -> sr.Demonstration:
    """A valid Demonstration with hostile values (huge, subnormal, steps, constant parts)."""
    n = draw(st.integers(1, max_n))
    steps = draw(arrays(np.float64, n, elements=st.floats(1e-4, 1.0)))
    t = draw(st.sampled_from([0.0, -5.0, 1e6])) + np.cumsum(steps)
    finite = st.floats(-1e12, 1e12) | st.sampled_from([0.0, 1e-300, 1.0])
    p = draw(arrays(np.float64, (n, 3), elements=finite))
    f = draw(arrays(np.float64, (n, 3), elements=finite))
    return sr.Demonstration(t, p, f)


@pytest.fixture(scope="module")
def task() -> dict[str, Any]:
    demo = sr.datasets.synthetic_contact_task(0, strokes=1)
    program = sr.segment(demo)
    return {"demo": demo, "program": program, "trace": sr.replay(program)}


@budget(ci=200)
@given(
    st.one_of(
        arrays(np.float64, array_shapes(min_dims=1, max_dims=4, max_side=4), elements=elements), odd_arrays()
    )
)
def test_svd3(a: Any) -> None:
    tolerated("svd3", lambda: sr.svd3(a))


@budget(ci=200)
@given(
    phi=st.one_of(matrix(st.integers(0, 30), st.integers(0, 5)), odd_arrays()),
    y=st.one_of(matrix(st.integers(0, 30), st.integers(0, 3)), odd_arrays()),
    window=ints,
    weights=st.one_of(st.none(), arrays(np.float64, st.integers(0, 30), elements=elements)),
    ridge=st.one_of(reals, arrays(np.float64, st.integers(0, 6), elements=elements)),
    diagnostics=st.booleans(),
)
def test_rolling_wls(phi: Any, y: Any, window: Any, weights: Any, ridge: Any, diagnostics: bool) -> None:
    fn = sr.rolling_wls_diagnostics if diagnostics else sr.rolling_wls
    tolerated("rolling_wls", lambda: fn(phi, y, window, weights=weights, ridge=ridge))


@budget(ci=150)
@given(
    demo=demos(),
    window=reals,
    model=st.sampled_from(["K", "KB", "KBM", "X"]),
    ridge=reals,
    derivative_window=reals,
    derivative_order=ints,
    position_noise=st.none() | reals,
)
def test_estimate_impedance(
    demo: sr.Demonstration,
    window: Any,
    model: str,
    ridge: Any,
    derivative_window: Any,
    derivative_order: Any,
    position_noise: Any,
) -> None:
    tolerated(
        "estimate_impedance",
        lambda: sr.estimate_impedance(
            demo,
            window=window,
            model=model,  # type: ignore[arg-type]
            ridge=ridge,
            derivative_window=derivative_window,
            derivative_order=derivative_order,
            position_noise=position_noise,
        ),
    )


@budget(ci=100)
@given(
    demo=st.one_of(
        demos(), st.builds(lambda s: sr.datasets.synthetic_contact_task(s, strokes=1), st.integers(0, 3))
    ),
    window=st.sampled_from([0.3, 0.05]) | reals,
    f_on=st.none() | reals,
    f_off=st.none() | reals,
    dwell=st.sampled_from([0.02]) | reals,
    constrained_ratio=st.sampled_from([0.1]) | reals,
    min_segment=st.sampled_from([0.05]) | reals,
    onset_sigmas=st.sampled_from([4.0]) | reals,
    force_bias=st.none() | st.lists(reals, min_size=3, max_size=3),
    path_rate=st.sampled_from([100.0]) | reals,
)
def test_segment(demo: sr.Demonstration, **kw: Any) -> None:
    tolerated("segment", lambda: sr.segment(demo, **kw))


@budget(ci=150)
@given(
    demo=demos(max_n=120),
    force_on=st.sampled_from(["environment", "tool", "robot"]),
    rate=st.none() | reals,
    remove_bias=st.booleans(),
    drift=st.booleans(),
    bias_interval=st.none() | st.tuples(reals, reals),
    min_quiet=st.sampled_from([0.1]) | reals,
    quiet_window=st.sampled_from([0.05]) | reals,
    max_speed=st.none() | reals,
)
def test_preprocess(demo: sr.Demonstration, **kw: Any) -> None:
    tolerated("preprocess", lambda: sr.preprocess(demo, **kw))


@budget(ci=60, weight=0.3)
@given(
    seed=ints,
    duration=st.sampled_from([0.2, 1.0]) | reals,
    rate=st.sampled_from([1000.0, 200.0]) | reals,
    K=st.none() | odd_arrays(),
    offset=st.sampled_from([(0.45, 0.0, 0.25)]) | odd_arrays(),
    stiff_rms=reals,
    soft_rms=reals | st.tuples(reals, reals),
    band=st.tuples(reals, reals),
    force_noise=reals,
    axes=st.none() | odd_arrays(),
)
def test_synthetic_impedance(seed: Any, **kw: Any) -> None:
    tolerated("synthetic_impedance", lambda: sr.datasets.synthetic_impedance(seed, **kw))


@budget(ci=60, weight=0.3)
@given(
    seed=ints,
    scenario=st.sampled_from(["table", "tilted", "wall", "edge", "table_to_edge", "moon"]),
    tilt_deg=reals,
    rate=st.sampled_from([1000.0, 100.0]) | reals,
    force_noise=st.sampled_from([0.05]) | reals,
    force_range=st.tuples(reals, reals),
    strokes=ints,
    stroke_length=st.sampled_from([0.1]) | reals,
    stroke_time=st.sampled_from([0.5]) | reals,
    lateral_amplitude=st.none() | reals,
    stick_velocity=st.sampled_from([1e-3]) | reals,
    approach_height=st.sampled_from([0.08]) | reals,
    contacts=ints,
    slide_into_second=st.none() | st.booleans(),
)
def test_synthetic_contact_task(seed: Any, **kw: Any) -> None:
    tolerated("synthetic_contact_task", lambda: sr.datasets.synthetic_contact_task(seed, **kw))


surface = st.fixed_dictionaries(
    {},
    optional={
        "shape": st.sampled_from(["plane", "sphere", "cylinder", "cone"]),
        "point": st.lists(reals, min_size=3, max_size=3) | st.lists(reals, max_size=4),
        "normal": st.lists(reals, min_size=3, max_size=3),
        "center": st.lists(reals, min_size=3, max_size=3),
        "radius": reals,
        "stiffness": reals,
        "damping": reals,
        "friction": reals,
    },
)
environments = (
    st.none() | st.builds(lambda s: {"surfaces": s}, st.lists(surface, max_size=3)) | st.just({"x": 1})
)


@budget(ci=6, weight=0.002)
@given(
    scenario=st.sampled_from(["wipe", "tilted", "wall", "edge", "none"]),
    seed=ints,
    env=environments,
    noise=st.none()
    | st.dictionaries(
        st.sampled_from(["force_std", "position_std", "force_bias", "other"]), reals, max_size=2
    ),
    inertia_ratio=st.sampled_from([0.2]) | reals,
)
def test_simulate_demonstration(scenario: str, seed: Any, env: Any, noise: Any, inertia_ratio: Any) -> None:
    tolerated(
        "simulate_demonstration", lambda: sr.simulate_demonstration(scenario, seed, env, noise, inertia_ratio)
    )


@budget(ci=8, weight=0.005)
@given(
    env=environments,
    arm=st.sampled_from(["auto", "planar2", "spatial3", "scara"]),
    baseline=st.sampled_from([None, "playback", "other"]),
    feedback_ratio=st.sampled_from([5.0]) | reals,
    force_noise=st.sampled_from([0.05]) | reals,
    seed=ints,
    config=st.dictionaries(
        st.sampled_from(["search_distance", "approach_speed_min", "lift_timeout", "blend_time", "nonsense"]),
        st.none() | reals,
        max_size=2,
    ),
)
def test_replay(
    task: dict[str, Any],
    env: Any,
    arm: Any,
    baseline: Any,
    feedback_ratio: Any,
    force_noise: Any,
    seed: Any,
    config: dict[str, Any],
) -> None:
    program = task["program"]
    tolerated(
        "replay",
        lambda: sr.replay(
            program,
            env,
            arm,
            baseline=baseline,
            feedback_ratio=feedback_ratio,
            force_noise=force_noise,
            seed=seed,
            **config,
        ),
    )


@budget(ci=40, weight=0.05)
@given(
    name=st.sampled_from(["planar2", "spatial3", "arm"]),
    rigid=st.booleans(),
    motor=st.lists(reals, min_size=6, max_size=6),
    plane=st.lists(reals, min_size=9, max_size=9),
    stiffness=st.lists(reals, min_size=3, max_size=3),
    b0_ratio=st.sampled_from([1.0, 0.2]) | reals,
    limits=st.lists(reals, min_size=4, max_size=4),
    position=st.one_of(matrix(st.integers(0, 12), 3), odd_arrays()),
    q0=st.none() | odd_arrays(),
    sensors=st.lists(reals, min_size=3, max_size=3),
    seed=ints,
    dt=st.sampled_from([1e-3]) | reals,
    substeps=st.tuples(ints, ints, ints),
)
def test_sim_run(
    name: Any,
    rigid: bool,
    motor: list[Any],
    plane: list[Any],
    stiffness: list[Any],
    b0_ratio: Any,
    limits: list[Any],
    position: Any,
    q0: Any,
    sensors: list[Any],
    seed: Any,
    dt: Any,
    substeps: tuple[Any, Any, Any],
) -> None:
    def call() -> object:
        arm = sr.sim.Arm(name, rigid, sr.sim.Motor(*motor))
        env = sr.sim.Environment((sr.sim.Plane(tuple(plane[:3]), tuple(plane[3:6]), *plane[6:]),))
        ctrl = sr.sim.Controller(
            stiffness=tuple(stiffness),
            b0_ratio=b0_ratio,
            torque_limit=limits[0],
            force_limit=limits[1],
            tip_speed_limit=limits[2],
            joint_speed_limit=limits[3],
        )
        sens = sr.sim.Sensors(force_noise=sensors[0], angle_noise=sensors[1], torque_noise=sensors[2])
        link, motor_sub, solver = substeps
        return sr.sim.run(
            arm,
            env,
            ctrl,
            position,
            q0=q0,
            sensors=sens,
            seed=seed,
            dt=dt,
            link_substeps=link,
            motor_substeps=motor_sub,
            solver_substeps=solver,
        )

    tolerated("sim.run", call)


@budget(ci=100, weight=0.3)
@given(
    cut=st.integers(0, 3000),
    scale=st.floats(-1e6, 1e6),  # a simulated trace: finite, plausible forces
    loss_threshold=reals,
    loss_duration=reals,
    grace=reals,
    impact_window=reals,
)
def test_evaluate(task: dict[str, Any], cut: int, scale: Any, **kw: Any) -> None:
    tr = task["trace"]
    fields = {k: getattr(tr, k) for k in tr.__dataclass_fields__}
    for k in ("t", "p", "f", "q", "tau", "f_true", "penetration", "segment", "mode", "p_set", "f_set"):
        fields[k] = fields[k][:cut]
    fields["f_true"] = fields["f_true"] * scale

    def call() -> object:
        return sr.evaluate(type(tr)(**fields), task["program"], **kw)

    tolerated("evaluate", call)
