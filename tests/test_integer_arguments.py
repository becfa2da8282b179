"""Every integer argument of the public API (windows, orders, counts, seeds,
substeps), given something that is not an integer in its range, raises a
one-line DataError naming it: never OverflowError or TypeError from a
conversion, never a silent truncation of 1.5 to 1. Also the binding's own
conversions, called directly."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay import _core
from segreplay.validate import integer

BAD = [-1, -(2**63) - 1, 2**64, 2**200, 1.5, float("nan"), "3", None, True, np.int64(-1), np.float64(2.0)]


@pytest.fixture(scope="module")
def small() -> dict[str, Any]:
    demo = sr.datasets.synthetic_contact_task(0, strokes=1)
    return {"demo": demo, "program": sr.segment(demo)}


def entry_points(small: dict[str, Any]) -> dict[str, Callable[[Any], object]]:
    phi = np.column_stack([np.ones(50), np.arange(50.0)])
    y = np.arange(50.0)[:, None]
    demo, program = small["demo"], small["program"]
    arm, env = sr.sim.Arm("planar2"), sr.sim.Environment.free_space()
    pos = np.tile(sr.sim.tip_position(arm, [0.3, -1.6]), (5, 1))
    return {
        "window": lambda v: sr.rolling_wls(phi, y, v),
        "window ": lambda v: sr.rolling_wls_diagnostics(phi, y, v),
        "derivative_order": lambda v: sr.estimate_impedance(demo, derivative_order=v),
        "derivative_order ": lambda v: sr.segment(demo, derivative_order=v),
        "seed": lambda v: sr.datasets.synthetic_impedance(v, duration=0.2),
        "seed ": lambda v: sr.datasets.synthetic_contact_task(v, strokes=1),
        "strokes": lambda v: sr.datasets.synthetic_contact_task(0, strokes=v),
        "contacts": lambda v: sr.datasets.synthetic_contact_task(0, strokes=1, contacts=v),
        "seed  ": lambda v: sr.simulate_demonstration("wipe", v),
        "seed   ": lambda v: sr.replay(program, seed=v),
        "seed    ": lambda v: sr.sim.run(arm, env, sr.sim.Controller(), pos, seed=v),
        "solver_substeps": lambda v: sr.sim.run(arm, env, sr.sim.Controller(), pos, solver_substeps=v),
        "motor_substeps": lambda v: sr.sim.run(arm, env, sr.sim.Controller(), pos, motor_substeps=v),
        "link_substeps": lambda v: sr.sim.run(arm, env, sr.sim.Controller(), pos, link_substeps=v),
    }


def test_public_integer_arguments(small: dict[str, Any]) -> None:
    for key, call in entry_points(small).items():
        name = key.strip()
        for bad in BAD:
            if (
                name == "seed"
                and isinstance(bad, int)
                and not isinstance(bad, bool)
                and bad >= 2**64
                and key == "seed"
            ):
                continue  # numpy's generator (synthetic_impedance) takes any non-negative seed
            if key == "derivative_order " and bad is None:
                continue  # sr.segment's impedance overrides: None means the settings' own value
            with pytest.raises(sr.DataError) as e:
                call(bad)
            assert e.value.field == name, (key, bad, str(e.value))
            assert "\n" not in str(e.value) and name in str(e.value)


@pytest.mark.parametrize("bad", BAD)
def test_binding_conversions(bad: Any) -> None:
    phi, y = np.ones((10, 1)), np.ones((10, 1))
    with pytest.raises(sr.DataError, match=r"window: expected an integer in \[0, 2\*\*64\)"):
        _core.rolling_wls(phi, y, bad, None, np.zeros(1))


def test_integer_accepts_numpy_and_states_the_range() -> None:
    assert integer(np.int32(7), "n", lo=0) == 7 and type(integer(np.uint64(3), "n")) is int
    with pytest.raises(sr.DataError, match=r"n: expected an integer in \[1, 16\], got 17"):
        integer(17, "n", lo=1, hi=16)
    with pytest.raises(sr.DataError, match=r"n: expected an integer <= 3, got float 1\.5"):
        integer(1.5, "n", hi=3)


def test_sizes_too_large_for_memory_are_data_errors(small: dict[str, Any]) -> None:
    # Each used to ask for terabytes (an abort or MemoryError, not an error of the tree).
    with pytest.raises(sr.DataError, match=r"more than 1e\+?0?7") as e:
        sr.datasets.synthetic_contact_task(0, strokes=10**9)
    assert e.value.field == "rate"
    with pytest.raises(sr.DataError, match=r"more than 1e\+?0?7") as e:
        sr.datasets.synthetic_impedance(0, duration=1e9)
    assert e.value.field == "duration"
    with pytest.raises(sr.DataError, match="more than 100 times as many") as e:
        sr.preprocess(small["demo"], rate=1e12)
    assert e.value.field == "rate"
    # A replay's trace is allocated up front: an hours-long horizon is refused.
    with pytest.raises(sr.DataError, match=r"the replay could take .* s, more than 3600 s") as e:
        sr.replay(small["program"], lift_timeout=1e300)
    assert e.value.field == "horizon"
