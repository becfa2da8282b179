"""Malformed programs never crash: a program dict with any one value replaced
or key removed is either refused with a DataError (naming the field) or
accepted as a valid program, by the loader (the core's parser) and, once
accepted, by the replay (a Rust panic would surface as a BaseException)."""

from __future__ import annotations

import copy
import json
from collections.abc import Iterator
from functools import cache
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

import segreplay as sr
from segreplay import _core, datasets, sim


@cache
def _base() -> dict[str, Any]:
    # Not a fixture: hypothesis would repr it (77 kB) for every example.
    plane = {
        "point": [0.45, 0.0, 0.0],
        "normal": [0.0, 0.0, 1.0],
        "stiffness": 2e4,
        "damping": 50.0,
        "friction": 0.3,
    }
    demo = datasets.synthetic_contact_task(3, surfaces=[plane], lateral_amplitude=0.0, strokes=1)
    return sr.segment(demo).to_dict()


def _paths(d: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    if isinstance(d, dict):
        for k, v in d.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(d, list) and d:
        for i in sorted({0, len(d) - 1}):
            yield (*prefix, i)
            yield from _paths(d[i], (*prefix, i))


BAD = [float("nan"), float("inf"), None, "x", [], {}, -1.0, 0.0, 1e300, [1.0], True, [[1.0, 2.0]]]


def _mutate(
    base: dict[str, Any], which: int, value: Any, delete: bool
) -> tuple[dict[str, Any], tuple[Any, ...]]:
    paths = list(_paths(base))
    path = paths[which % len(paths)]
    d = copy.deepcopy(base)
    node = d
    for k in path[:-1]:
        node = node[k]
    if delete and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d, path


@settings(max_examples=300, deadline=None)
@given(which=st.integers(0, 10_000), value=st.sampled_from(BAD), delete=st.booleans())
def test_the_loader_refuses_or_accepts(which: int, value: Any, delete: bool) -> None:
    d, path = _mutate(_base(), which, value, delete)
    try:
        sr.TaskProgram.from_dict(d)
    except sr.DataError as e:
        assert "\n" not in str(e), path


@settings(max_examples=60, deadline=None)
@given(which=st.integers(0, 10_000), value=st.sampled_from(BAD), delete=st.booleans())
def test_the_binding_refuses_or_runs(which: int, value: Any, delete: bool) -> None:
    d, path = _mutate(_base(), which, value, delete)
    try:
        program = _core.Program.from_json(json.dumps(d))
        env = sim.Environment()._env
        _core.replay_program(program, "planar2", env, False, 5.0, 0.05, 3e-6, 0.0, 0, None, {})
    except sr.DataError as e:
        assert "\n" not in str(e), path
